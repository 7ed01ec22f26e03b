"""Compiled RRT and RRT-Connect (numba) whose range is the local ASD stepsize.

The kernels run a *chunk* of iterations on trees held in caller-owned arrays, so the
Python driver (:mod:`maintplan_cli.pathplan.rrt`) can enforce the time limit between
chunks, grow the arrays and draw the random numbers from the one seeded generator.
A planning state x lives in the planning space (TCP position, or the joint vector in
joint space); each node also stores its configuration q and TCP position.
Distances are weighted (``wx``): in joint space by the joints' lever arms, so the
range, like the ASD stepsize, is in metres of robot motion.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from maintplan_cli.robots.kernels_ik import realize, tcp_of
from maintplan_cli.robots.kernels_robot import _edge_point, edge_ok, fk_frames, point_free, step_at

TRAPPED, ADVANCED, REACHED = 0, 1, 2


@njit(cache=True)
def branch_indices(Par, i):
    """Node indices from the root to node i along the parent links (a Python loop over the
    links cost 10-30 us per query, as much as the search on small problems)."""
    k = 0
    j = i
    while j >= 0:
        k += 1
        j = Par[j]
    out = np.empty(k, np.int64)
    j = i
    for t in range(k - 1, -1, -1):
        out[t] = j
        j = Par[j]
    return out


@njit(cache=True)
def join_into(PX, PQ, XA, QA, PA, ia, XB, QB, PB, ib):
    """RRT-Connect's path into PX, PQ (rows for both trees' nodes); returns its length: the
    start tree's branch to ia, then the goal tree's from ib back to its root. The meeting
    state appears once when both nodes hold the same configuration (np.allclose with atol
    1e-9); in Cartesian space position-only IK may have reached it in two configurations, and
    both are kept (the kernel checked the motion between them). Written by the kernel when the
    trees meet: a separate call returning new arrays cost 10 % of a bin query."""
    cut = 1
    for r in range(QA.shape[1]):
        if abs(QA[ia, r] - QB[ib, r]) > 1e-9 + 1e-5 * abs(QB[ib, r]):
            cut = 0
    na = 0
    j = ia
    while j >= 0:
        na += 1
        j = PA[j]
    j = ia
    for t in range(na - 1, -1, -1):
        for r in range(XA.shape[1]):
            PX[t, r] = XA[j, r]
        for r in range(QA.shape[1]):
            PQ[t, r] = QA[j, r]
        j = PA[j]
    k = na
    j = ib if cut == 0 else PB[ib]
    while j >= 0:
        for r in range(XB.shape[1]):
            PX[k, r] = XB[j, r]
        for r in range(QB.shape[1]):
            PQ[k, r] = QB[j, r]
        k += 1
        j = PB[j]
    return k


@njit(cache=True)
def _nearest(X, n, xt, wx):
    best, bi = 1e300, 0
    D = X.shape[1]
    if D == 3:  # Cartesian: a branch-free body (the early exit below costs 2.6x on 3 coordinates)
        a0, a1, a2 = xt[0], xt[1], xt[2]
        w0, w1, w2 = wx[0], wx[1], wx[2]
        for i in range(n):
            d0 = (X[i, 0] - a0) * w0
            d1 = (X[i, 1] - a1) * w1
            d2 = (X[i, 2] - a2) * w2
            s = d0 * d0 + d1 * d1 + d2 * d2
            if s < best:
                best, bi = s, i
        return bi, np.sqrt(best)
    for i in range(n):
        s = 0.0
        for r in range(D):
            d = (X[i, r] - xt[r]) * wx[r]
            s += d * d
            if s >= best:
                break
        if s < best:
            best, bi = s, i
    return bi, np.sqrt(best)


# A point-robot tree's nearest-neighbour grid: GI int64 = [indexed, d0, d1, d2, head (d0*d1*d2
# cells, -1 = empty), next (one per node slot)], GF = [lo0, lo1, lo2, 1/h, h, the indexed
# nodes' bounding box min (3), max (3)]. Nodes are indexed lazily at the next query. The plain
# scan serves trees below GRID_MIN nodes, trees without a grid (d0 = 0: arms, joint space) and
# queries so far outside the tree's bounding box that the cells to search would outnumber the
# nodes (many RRT samples). The grid returns the scan's node, ties included; it turns the
# O(n) scan of large trees (8,000 nodes: 29 us per query) into a search of nearby cells.
GRID_MIN = 1024


@njit(cache=True)
def _cell_axis(v, lo, inv, d):
    c = int((v - lo) * inv)
    return 0 if c < 0 else (d - 1 if c >= d else c)


@njit(cache=True)
def _nearest_ix(X, n, xt, wx, GI, GF):
    d0, d1, d2 = GI[1], GI[2], GI[3]
    if d0 == 0:
        return _nearest(X, n, xt, wx)
    base = 4 + d0 * d1 * d2
    lo0, lo1, lo2, inv, h = GF[0], GF[1], GF[2], GF[3], GF[4]
    for k in range(GI[0], n):  # index the nodes added since the last query
        c = (_cell_axis(X[k, 0], lo0, inv, d0) * d1 + _cell_axis(X[k, 1], lo1, inv, d1)) * d2 \
            + _cell_axis(X[k, 2], lo2, inv, d2)
        GI[base + k] = GI[4 + c]
        GI[4 + c] = k
        for r in range(3):
            if X[k, r] < GF[5 + r]:
                GF[5 + r] = X[k, r]
            if X[k, r] > GF[8 + r]:
                GF[8 + r] = X[k, r]
    GI[0] = n
    a0, a1, a2 = xt[0], xt[1], xt[2]
    # the nearest node is at least as far as the tree's bounding box: so many rings of cells
    # that they outnumber the nodes make the scan the cheaper search
    gap = 0.0
    for r in range(3):
        g = max(GF[5 + r] - xt[r], xt[r] - GF[8 + r])
        if g > gap:
            gap = g
    rr = int(gap * inv) + 1
    if (2 * rr + 1) ** 3 > n:
        return _nearest(X, n, xt, wx)
    c0, c1, c2 = _cell_axis(a0, lo0, inv, d0), _cell_axis(a1, lo1, inv, d1), _cell_axis(a2, lo2, inv, d2)
    rmax = max(d0, max(d1, d2))
    best, bi = 1e300, -1
    r = 0
    while True:
        # the shell of cells at Chebyshev distance r from the query's cell
        for dx in range(-r, r + 1):
            x = c0 + dx
            if x < 0 or x >= d0:
                continue
            for dy in range(-r, r + 1):
                y = c1 + dy
                if y < 0 or y >= d1:
                    continue
                full = dx == -r or dx == r or dy == -r or dy == r
                dz = -r
                while dz <= r:
                    z = c2 + dz
                    if 0 <= z < d2:
                        j = GI[4 + (x * d1 + y) * d2 + z]
                        while j >= 0:
                            e0, e1, e2 = X[j, 0] - a0, X[j, 1] - a1, X[j, 2] - a2
                            sq = e0 * e0 + e1 * e1 + e2 * e2
                            if sq < best or (sq == best and j < bi):
                                best, bi = sq, j
                            j = GI[base + j]
                    dz += 1 if full else max(2 * r, 1)
        # every node not yet seen lies in a cell at least r + 1 away: farther than r * h
        if bi >= 0 and best <= (r * h) ** 2:
            break
        r += 1
        if r > rmax:
            break
        if (2 * r + 1) ** 3 > n:  # a far query: scanning the nodes is cheaper than the cells
            return _nearest(X, n, xt, wx)
    return bi, np.sqrt(best)


@njit(cache=True)
def _jumped(qa, qb, ta, xb, M, F, P, res):
    """Did Cartesian IK jump to another branch between a parent (qa, TCP ta) and its
    child (qb, TCP xb)? The joint-space midpoint's TCP must lie near the chord's
    midpoint (within a quarter of the chord plus a voxel). A bound on joint motion
    (sum of lever arms x |dq|) is no test: it exceeds the TCP's motion many times over
    for ordinary wrist and elbow motions, so it trapped whole trees near the part."""
    dof = qa.shape[0]
    qm = np.empty(dof)
    for r in range(dof):
        qm[r] = 0.5 * (qa[r] + qb[r])
    fk_frames(qm, M, F, P)
    n = M.A.shape[0]
    dev = 0.0
    seg = 0.0
    for r in range(3):
        dev += (F[n + 1, r, 3] - 0.5 * (ta[r] + xb[r])) ** 2
        seg += (xb[r] - ta[r]) ** 2
    return np.sqrt(dev) > 0.25 * np.sqrt(seg) + res


@njit(cache=True)
def _extend(X, Q, T, Par, n, xt, wx, fixed_step, M, E, tol, F, P, C, xn, qn, tn):
    """One RRT extension of a tree of n nodes toward xt; returns (status, new index).

    Arms search with the plain scan: their trees are small next to the IK and FK of every
    step, and passing the grid's two arrays through this call slowed joint-space UR5 queries
    (0.86 -> 0.95 ms in one back-to-back run)."""
    i, d = _nearest(X, n, xt, wx)
    step = fixed_step if fixed_step > 0.0 else step_at(T[i, 0], T[i, 1], T[i, 2], E)
    D = X.shape[1]
    if fixed_step <= 0.0 and d > step and M.info[0] == 2.0:  # Cartesian: the step at both ends (_extend_point)
        f = step / d
        s_end = step_at(X[i, 0] + f * (xt[0] - X[i, 0]), X[i, 1] + f * (xt[1] - X[i, 1]),
                        X[i, 2] + f * (xt[2] - X[i, 2]), E)
        if s_end < step:
            step = s_end
    if d <= step:
        for r in range(D):
            xn[r] = xt[r]
        status = REACHED
    else:
        f = step / d
        for r in range(D):
            xn[r] = X[i, r] + f * (xt[r] - X[i, r])
        status = ADVANCED
    if d < 1e-12:
        return REACHED, i
    if not realize(xn, Q[i], qn, M, E, F, P, C):
        return TRAPPED, -1
    if M.info[0] == 2.0 and _jumped(Q[i], qn, T[i], xn, M, F, P, E.res[0]):
        return TRAPPED, -1  # IK jumped to another branch: not a short motion
    if not edge_ok(Q[i], qn, M, E, F, P, C, tol):
        return TRAPPED, -1
    tcp_of(qn, xn, M, F, P, tn)
    X[n, :] = xn
    Q[n, :] = qn
    T[n, :] = tn
    Par[n] = i
    return status, n


@njit(cache=True)
def _dist(X, i, xt, wx):
    s = 0.0
    for r in range(X.shape[1]):
        d = (X[i, r] - xt[r]) * wx[r]
        s += d * d
    return np.sqrt(s)


@njit(cache=True, inline="always")
def _extend_point(X, Q, T, Par, n, i, d, xt, fixed_step, E, rad, tol, xn):
    """:func:`_extend` from node i (at distance d of xt) for the point robot (state = centre = TCP).

    One distance-field read and the exact edge walk, without the calls that take the
    robot tuple: each such call costs ~0.6 us of reference counting on its 18 arrays,
    more than the checks themselves (clutter bi-RRT 7 -> 3 ms).
    """
    step = fixed_step if fixed_step > 0.0 else step_at(X[i, 0], X[i, 1], X[i, 2], E)
    if fixed_step <= 0.0 and d > step:
        # the range is the local stepsize at both ends: a step out of a coarse region that
        # would land in a finer one is cut to the finer region's step
        f = step / d
        s_end = step_at(X[i, 0] + f * (xt[0] - X[i, 0]), X[i, 1] + f * (xt[1] - X[i, 1]),
                        X[i, 2] + f * (xt[2] - X[i, 2]), E)
        if s_end < step:
            step = s_end
    if d <= step:
        xn[0], xn[1], xn[2] = xt[0], xt[1], xt[2]
        status = REACHED
    else:
        f = step / d
        for r in range(3):
            xn[r] = X[i, r] + f * (xt[r] - X[i, r])
        status = ADVANCED
    if d < 1e-12:
        return REACHED, i
    if not point_free(xn[0], xn[1], xn[2], rad, E):
        return TRAPPED, -1
    if not _edge_point(X[i], xn, E, rad, tol):
        return TRAPPED, -1
    X[n, :] = xn
    Q[n, :] = xn
    T[n, :] = xn
    Par[n] = i
    return status, n


@njit(cache=True)
def birrt_chunk(XA, QA, TA, PA, XB, QB, TB, PB, cnt, U, lo, hi, wx, fixed_step, M, E, tol, GA, GB, GFA, GFB, PX, PQ):
    """RRT-Connect (Kuffner & LaValle): extend one tree, connect the other, swap.

    cnt : int64 [n_start_tree, n_goal_tree, a_is_goal_tree, i_start_conn, i_goal_conn, path length];
    once solved the path is in PX[:cnt[5]], PQ[:cnt[5]] (:func:`join_into`).
    U : (k, D) uniforms for k iterations. GA, GFA, GB, GFB: the trees' nearest-neighbour grids
    (see :func:`_nearest_ix`). Returns 1 solved, 0 not yet, 2 arrays full.
    """
    D = XA.shape[1]
    dof = QA.shape[1]
    n = M.A.shape[0]
    F = np.empty((n + 2, 4, 4))
    P = np.empty((n + 2, 4, 4))
    C = np.empty((M.sph.shape[0], 3))
    xr = np.empty(D)
    xn = np.empty(D)
    xt = np.empty(D)
    qn = np.empty(dof)
    tn = np.empty(3)
    cap = XA.shape[0]
    point = M.info[0] == 0.0
    rad = M.srad[0]
    for it in range(U.shape[0]):
        if cnt[0] >= cap - 2 or cnt[1] >= cap - 2:
            return 2
        for r in range(D):
            xr[r] = lo[r] + U[it, r] * (hi[r] - lo[r])
        a_goal = cnt[2] == 1
        # this iteration extends tree e (the goal tree when a_goal) and connects tree o; one
        # call site per step for both trees (each site costs the cold compile seconds)
        ke, ko = (1, 0) if a_goal else (0, 1)
        if a_goal:
            Xe, Qe, Te, Pe, Ge, GFe, Xo, Qo, To, Po, Go, GFo = XB, QB, TB, PB, GB, GFB, XA, QA, TA, PA, GA, GFA
        else:
            Xe, Qe, Te, Pe, Ge, GFe, Xo, Qo, To, Po, Go, GFo = XA, QA, TA, PA, GA, GFA, XB, QB, TB, PB, GB, GFB
        if point:  # the point robot's own extension (no calls taking the robot tuple)
            if cnt[ke] < GRID_MIN:  # small trees: the scan (no call with the grid's arrays)
                i0, d0 = _nearest(Xe, cnt[ke], xr, wx)
            else:
                i0, d0 = _nearest_ix(Xe, cnt[ke], xr, wx, Ge, GFe)
            st, ia = _extend_point(Xe, Qe, Te, Pe, cnt[ke], i0, d0, xr, fixed_step, E, rad, tol, xn)
        else:
            st, ia = _extend(Xe, Qe, Te, Pe, cnt[ke], xr, wx, fixed_step, M, E, tol, F, P, C, xn, qn, tn)
        if st != TRAPPED and ia >= 0:
            if ia == cnt[ke]:
                cnt[ke] += 1
            for r in range(D):  # (into a buffer: a copy per extension allocated)
                xt[r] = Xe[ia, r]
            # connect the other tree toward xt. After an advance the new node is the tree's
            # nearest to xt (it lies on the segment from the previous nearest toward xt,
            # strictly closer than every other node), so the point robot's connect searches
            # only at its first step (arms keep the plain call: one copy of their IK/FK code)
            ib = -1
            while True:
                if cnt[0] >= cap - 2 or cnt[1] >= cap - 2:
                    return 2
                if point:
                    if ib < 0:
                        if cnt[ko] < GRID_MIN:
                            ib, dd = _nearest(Xo, cnt[ko], xt, wx)
                        else:
                            ib, dd = _nearest_ix(Xo, cnt[ko], xt, wx, Go, GFo)
                    else:
                        dd = _dist(Xo, ib, xt, wx)
                    s2, ib = _extend_point(Xo, Qo, To, Po, cnt[ko], ib, dd, xt, fixed_step, E, rad, tol, xn)
                else:
                    s2, ib = _extend(Xo, Qo, To, Po, cnt[ko], xt, wx, fixed_step, M, E, tol, F, P, C, xn, qn, tn)
                if ib == cnt[ko]:
                    cnt[ko] += 1
                if s2 != ADVANCED:
                    break
            if s2 == REACHED and ib >= 0 and M.info[0] == 2.0:
                # Cartesian: the trees meet at one TCP position, but position-only IK may
                # reach it with another configuration than the other tree's node there
                if a_goal:
                    ok = edge_ok(QA[ib], QB[ia], M, E, F, P, C, tol)
                else:
                    ok = edge_ok(QA[ia], QB[ib], M, E, F, P, C, tol)
                if not ok:
                    ib = -1
            if s2 == REACHED and ib >= 0:
                if a_goal:
                    cnt[3], cnt[4] = ib, ia
                else:
                    cnt[3], cnt[4] = ia, ib
                cnt[5] = join_into(PX, PQ, XA, QA, PA, cnt[3], XB, QB, PB, cnt[4])
                return 1
        cnt[2] = 1 - cnt[2]
    return 0


@njit(cache=True)
def rrt_chunk(X, Q, T, Par, cnt, U, lo, hi, wx, fixed_step, goal, goal_bias, M, E, tol, qgoal, G, GF):
    """RRT with goal bias; solved when a new node connects to the goal state.

    cnt : int64 [n_nodes, goal_parent]; U : (k, D + 1) uniforms (the last one decides
    the goal bias). ``qgoal`` is the goal configuration (arms: the last motion ends there) or ignored.
    Returns 1 solved (the goal is appended as node cnt[0]-1), 0 not yet, 2 full.
    """
    D = X.shape[1]
    dof = Q.shape[1]
    n = M.A.shape[0]
    F = np.empty((n + 2, 4, 4))
    P = np.empty((n + 2, 4, 4))
    C = np.empty((M.sph.shape[0], 3))
    xr = np.empty(D)
    xn = np.empty(D)
    qn = np.empty(dof)
    tn = np.empty(3)
    cap = X.shape[0]
    point = M.info[0] == 0.0
    rad = M.srad[0]
    for it in range(U.shape[0]):
        if cnt[0] >= cap - 2:
            return 2
        if U[it, D] < goal_bias:
            for r in range(D):
                xr[r] = goal[r]
        else:
            for r in range(D):
                xr[r] = lo[r] + U[it, r] * (hi[r] - lo[r])
        if point:
            if cnt[0] < GRID_MIN:  # small trees: the scan (no call with the grid's arrays)
                i0, d0 = _nearest(X, cnt[0], xr, wx)
            else:
                i0, d0 = _nearest_ix(X, cnt[0], xr, wx, G, GF)
            st, i = _extend_point(X, Q, T, Par, cnt[0], i0, d0, xr, fixed_step, E, rad, tol, xn)
        else:
            st, i = _extend(X, Q, T, Par, cnt[0], xr, wx, fixed_step, M, E, tol, F, P, C, xn, qn, tn)
        if st == TRAPPED or i < 0:
            continue
        if i == cnt[0]:
            cnt[0] += 1
        step = fixed_step if fixed_step > 0.0 else step_at(T[i, 0], T[i, 1], T[i, 2], E)
        d = 0.0
        for r in range(D):
            d += ((X[i, r] - goal[r]) * wx[r]) ** 2
        d = np.sqrt(d)
        if d <= step:
            if d < 1e-12 and M.info[0] != 2.0:
                cnt[1] = i
                return 1
            if d < 1e-12:  # a Cartesian node at the goal position: only the oriented goal can follow it
                for r in range(dof):
                    qn[r] = qgoal[r]
                if not edge_ok(Q[i], qn, M, E, F, P, C, tol):
                    cnt[1] = i
                    return 1
            ok = False
            if M.info[0] != 0.0:
                # arms end in the goal configuration itself where they can: in Cartesian space a
                # node's IK is position-only, so the last motion goes to the goal's oriented solution
                for r in range(dof):
                    qn[r] = qgoal[r]
                ok = edge_ok(Q[i], qn, M, E, F, P, C, tol)
            if not ok and M.info[0] != 1.0:  # else (Cartesian) the position-only solution at the goal
                ok = realize(goal, Q[i], qn, M, E, F, P, C) and edge_ok(Q[i], qn, M, E, F, P, C, tol)
            if ok:
                j = cnt[0]
                X[j, :] = goal
                Q[j, :] = qn
                tcp_of(qn, goal, M, F, P, tn)
                T[j, :] = tn
                Par[j] = i
                cnt[0] += 1
                cnt[1] = j
                return 1
    return 0
