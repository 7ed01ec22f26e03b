"""Compiled kinematics and validity kernels (numba), shared by every planner.

A robot reaches the kernels as a *model* tuple of arrays, an environment as an *env*
tuple (built by :mod:`maintplan_cli.robots.pack`); the planners' inner loops call
:func:`realize` (make a planning state concrete: a configuration, IK included),
:func:`valid_q` (two-stage collision check of one configuration) and
:func:`edge_valid` (a straight motion at half-voxel spacing).

Model tuple ``M`` (index: content)::

    0 A      (n, 4, 4) fixed transform before joint i        (T_i = A_i J(q_i) B_i)
    1 B      (n, 4, 4) fixed transform after joint i
    2 axis   (n, 3)    unit joint axis in the frame after A_i
    3 jtype  (n,)      0 revolute, 1 prismatic
    4 base   (4, 4)    robot base in the world
    5 tool   (4, 4)    TCP in the flange frame (tool + held part)
    6 lim    (n, 2)    joint limits
    7 sph    (m, 7)    [kind, frame, t, x, y, z, link]; kind 0 point in frame, 1 at t on
                       the segment origin(frame-1) -> origin(frame)
    8 srad   (m,)      sphere radii, m
    9 pairs  (p, 2)    sphere pairs checked for self-collision
    10 boxes (b, 4, 4) oriented box pose in its frame (rotation + centre)
    11 bhalf (b, 3)    box half extents, m
    12 bframe (b,)     frame of each box
    13 link_box (L,)   box index of a link or -1 (a link's spheres must enclose its box)
    14 info  (8,)      [mode, ik_iters, ik_tol, ik_lambda, orient, all A_i = I, ...]; mode 0 point robot,
                       1 arm joint space, 2 arm Cartesian (TCP planning with IK)
    15 w     (n,)      lever arm of joint j: a bound of |dp| / |dq_j| for any robot point, m
    16 target (4, 4)   TCP orientation held in Cartesian arm planning
    17 W     (m, n)    per-sphere lever arms: a bound of |dc_k| / |dq_j| (0 if joint j does
                       not move sphere k)

Env tuple ``E``: ``(clear (nx,ny,nz) f4, occ (nx,ny,nz) u1, origin (3,), res (1,),
step (nx,ny,nz) f4, counters (4,) i8)`` where ``clear = edt_m - 0.5 res`` (the validity rule of
../shared/data/scenes/README.md) and ``step`` is the local ASD stepsize per voxel. Counters:
``[0]`` checks, ``[1]`` cycles spent inside :func:`valid_q` and :func:`edge_ok` (t_c, see
:func:`checker_seconds`; the point robot's inlined distance-field reads in the planners are
counted in ``[0]`` but not timed: a timer pair costs as much as the read).
"""

from __future__ import annotations

import time

import numpy as np
from llvmlite import ir
from numba import njit, types
from numba.core import cgutils
from numba.extending import intrinsic


@intrinsic
def _cycles(typingctx):
    """The CPU's cycle counter (LLVM ``readcyclecounter``: rdtsc on x86, about 40 ns a pair on
    this kind of VM), for t_c: the time spent inside the collision checker, measured."""

    def codegen(context, builder, sig, args):
        fn = cgutils.get_or_insert_function(builder.module, ir.FunctionType(ir.IntType(64), []),
                                            "llvm.readcyclecounter")
        return builder.call(fn, [])

    return types.int64(), codegen


@njit(cache=True)
def cycles_now():
    return _cycles()


_CYCLES_PER_S: list[float] = []


def cycles_per_second() -> float:
    """Cycle-counter rate, measured once per process against ``time.perf_counter`` (50 ms)."""
    if not _CYCLES_PER_S:
        cycles_now()
        c0, t0 = cycles_now(), time.perf_counter()
        while time.perf_counter() - t0 < 0.05:
            pass
        c1, t1 = cycles_now(), time.perf_counter()
        _CYCLES_PER_S.append((c1 - c0) / (t1 - t0))
    return _CYCLES_PER_S[0]


def checker_seconds(E) -> float:
    """Seconds spent inside the collision checker (``valid_q`` and ``edge_ok``, both stages)
    since ``E``'s counters were zeroed: ``E[5][1]`` cycles over the counter's rate."""
    return float(E[5][1]) / cycles_per_second()


@njit(cache=True)
def _mul44(a, b, out):
    for i in range(4):
        for j in range(4):
            out[i, j] = a[i, 0] * b[0, j] + a[i, 1] * b[1, j] + a[i, 2] * b[2, j] + a[i, 3] * b[3, j]


@njit(cache=True)
def _mul3(a, ia, b, ib, out, io):
    """out[io] = a[ia] @ b[ib] for stacks of 4x4 matrices (no views: views cost refcounts)."""
    for i in range(4):
        a0, a1, a2, a3 = a[ia, i, 0], a[ia, i, 1], a[ia, i, 2], a[ia, i, 3]
        for j in range(4):
            out[io, i, j] = a0 * b[ib, 0, j] + a1 * b[ib, 1, j] + a2 * b[ib, 2, j] + a3 * b[ib, 3, j]


@njit(cache=True)
def fk_frames(q, M, F, P):
    """Frames of one configuration: F[0] base, F[i] after joint i, F[n+1] TCP.

    ``P[i]`` (i < n) is the frame in which joint i rotates (F[i-1] A_i), used by the
    Jacobian; ``P[n]`` and ``P[n+1]`` are scratch (P has n + 2 entries, no allocation).
    """
    A, B, axis, jtype, base, tool = M[0], M[1], M[2], M[3], M[4], M[5]
    n = A.shape[0]
    for r in range(4):
        for c in range(4):
            F[0, r, c] = base[r, c]
    J, T = n, n + 1  # scratch slots of P
    info = M[14]
    for i in range(n):
        if info[5] != 0.0:  # every A_i is the identity (standard DH): P_i = F_i
            for r in range(4):
                for c in range(4):
                    P[i, r, c] = F[i, r, c]
        else:
            _mul3(F, i, A, i, P, i)
        x, y, z = axis[i, 0], axis[i, 1], axis[i, 2]
        if jtype[i] == 0 and x == 0.0 and y == 0.0 and z == 1.0:
            # P_i Rz(q): only the first two columns change (16 flops instead of 64)
            c_, s_ = np.cos(q[i]), np.sin(q[i])
            for r in range(4):
                p0, p1 = P[i, r, 0], P[i, r, 1]
                P[T, r, 0] = c_ * p0 + s_ * p1
                P[T, r, 1] = -s_ * p0 + c_ * p1
                P[T, r, 2] = P[i, r, 2]
                P[T, r, 3] = P[i, r, 3]
            _mul3(P, T, B, i, F, i + 1)
            continue
        for r in range(4):
            for c in range(4):
                P[J, r, c] = 1.0 if r == c else 0.0
        if jtype[i] == 0:
            c_, s_ = np.cos(q[i]), np.sin(q[i])
            v = 1.0 - c_
            P[J, 0, 0] = c_ + x * x * v
            P[J, 0, 1] = x * y * v - z * s_
            P[J, 0, 2] = x * z * v + y * s_
            P[J, 1, 0] = y * x * v + z * s_
            P[J, 1, 1] = c_ + y * y * v
            P[J, 1, 2] = y * z * v - x * s_
            P[J, 2, 0] = z * x * v - y * s_
            P[J, 2, 1] = z * y * v + x * s_
            P[J, 2, 2] = c_ + z * z * v
        else:
            P[J, 0, 3] = x * q[i]
            P[J, 1, 3] = y * q[i]
            P[J, 2, 3] = z * q[i]
        _mul3(P, i, P, J, P, T)
        _mul3(P, T, B, i, F, i + 1)
    for r in range(4):
        a0, a1, a2, a3 = F[n, r, 0], F[n, r, 1], F[n, r, 2], F[n, r, 3]
        for c in range(4):
            F[n + 1, r, c] = a0 * tool[0, c] + a1 * tool[1, c] + a2 * tool[2, c] + a3 * tool[3, c]


@njit(cache=True)
def sphere_centres(M, F, C):
    sph = M[7]
    for k in range(sph.shape[0]):
        f = int(sph[k, 1])
        if sph[k, 0] == 0.0:
            for r in range(3):
                C[k, r] = F[f, r, 0] * sph[k, 3] + F[f, r, 1] * sph[k, 4] + F[f, r, 2] * sph[k, 5] + F[f, r, 3]
        else:
            t = sph[k, 2]
            for r in range(3):
                C[k, r] = (1.0 - t) * F[f - 1, r, 3] + t * F[f, r, 3]


@njit(cache=True)
def clearance_at(x, y, z, E):
    """clear[voxel(p)] (m), or -1 outside the map."""
    clear, origin, res = E[0], E[2], E[3][0]
    i = int(np.floor((x - origin[0]) / res))
    j = int(np.floor((y - origin[1]) / res))
    k = int(np.floor((z - origin[2]) / res))
    if i < 0 or j < 0 or k < 0 or i >= clear.shape[0] or j >= clear.shape[1] or k >= clear.shape[2]:
        return -1.0
    return clear[i, j, k]


@njit(cache=True)
def step_at(x, y, z, E):
    """Local ASD stepsize at p (m); the step of the nearest border voxel outside the map."""
    st, origin, res = E[4], E[2], E[3][0]
    i = min(max(int(np.floor((x - origin[0]) / res)), 0), st.shape[0] - 1)
    j = min(max(int(np.floor((y - origin[1]) / res)), 0), st.shape[1] - 1)
    k = min(max(int(np.floor((z - origin[2]) / res)), 0), st.shape[2] - 1)
    return st[i, j, k]


@njit(cache=True)
def box_hits_voxels(T, half, E, cx, cy, cz, rad):
    """Stage 2: does the oriented box (pose T, half extents) overlap an occupied voxel
    inside the cube of the sphere (cx, cy, cz, rad)?

    The link's spheres cover its box, and spheres that passed stage 1 cover only free
    space, so a collision of the box can only lie inside a failed sphere: the exact
    separating-axis test (15 axes) runs on the occupied voxels of that sphere's cube
    that also lie in the box's axis-aligned bounds.
    """
    occ, origin, res = E[1], E[2], E[3][0]
    lo0 = lo1 = lo2 = 0
    hi0 = hi1 = hi2 = 0
    cc = (cx, cy, cz)
    for r in range(3):
        ext = abs(T[r, 0]) * half[0] + abs(T[r, 1]) * half[1] + abs(T[r, 2]) * half[2]
        a = max(T[r, 3] - ext, cc[r] - rad)
        b = min(T[r, 3] + ext, cc[r] + rad)
        if a > b:
            return False
        la = int(np.floor((a - origin[r]) / res))
        hb = int(np.floor((b - origin[r]) / res))
        if la < 0 or hb >= occ.shape[r]:
            return True  # leaves the map: the workspace bound is an obstacle
        if r == 0:
            lo0, hi0 = la, hb
        elif r == 1:
            lo1, hi1 = la, hb
        else:
            lo2, hi2 = la, hb
    h = 0.5 * res
    absR = np.empty((3, 3))
    for r in range(3):
        for c in range(3):
            absR[r, c] = abs(T[r, c]) + 1e-12
    d = np.empty(3)
    for i in range(lo0, hi0 + 1):
        for j in range(lo1, hi1 + 1):
            for k in range(lo2, hi2 + 1):
                if occ[i, j, k] == 0:
                    continue
                d[0] = T[0, 3] - (origin[0] + (i + 0.5) * res)
                d[1] = T[1, 3] - (origin[1] + (j + 0.5) * res)
                d[2] = T[2, 3] - (origin[2] + (k + 0.5) * res)
                sep = False
                for a in range(3):  # world axes (the voxel's)
                    if abs(d[a]) > h + absR[a, 0] * half[0] + absR[a, 1] * half[1] + absR[a, 2] * half[2]:
                        sep = True
                        break
                if not sep:
                    for b in range(3):  # box axes
                        proj = abs(d[0] * T[0, b] + d[1] * T[1, b] + d[2] * T[2, b])
                        if proj > h * (absR[0, b] + absR[1, b] + absR[2, b]) + half[b]:
                            sep = True
                            break
                if not sep:
                    for a in range(3):  # cross products e_a x u_b
                        a1, a2 = (a + 1) % 3, (a + 2) % 3
                        for b in range(3):
                            b1, b2 = (b + 1) % 3, (b + 2) % 3
                            proj = abs(d[a2] * T[a1, b] - d[a1] * T[a2, b])
                            ra = h * (absR[a2, b] + absR[a1, b])
                            rb = half[b1] * absR[a, b2] + half[b2] * absR[a, b1]
                            if proj > ra + rb:
                                sep = True
                                break
                        if sep:
                            break
                if not sep:
                    return True
    return False


@njit(cache=True)
def valid_q(q, M, E, F, P, C):
    """Two-stage validity of one configuration (point robot: q is the centre).

    The point robot's test is inlined into the planners (one distance-field read);
    arms go through :func:`valid_arm`. ``E[5][0]`` counts the checks, ``E[5][1]`` the cycles
    spent here (t_c).
    """
    t0 = _cycles()
    ok = _valid_q(q, M, E, F, P, C)
    E[5][1] += _cycles() - t0
    return ok


@njit(cache=True)
def _valid_q(q, M, E, F, P, C):
    """:func:`valid_q` untimed (inside a timed edge check)."""
    E[5][0] += 1
    if M[14][0] == 0.0:
        return clearance_at(q[0], q[1], q[2], E) > M[8][0]
    return valid_arm(q, M, E, F, P, C)


@njit(cache=True)
def valid_arm(q, M, E, F, P, C):
    """Two-stage validity of an arm configuration.

    Stage 1: every sphere's clearance in the distance field; a sphere clearly free
    passes. Stage 2: a link whose sphere failed is checked with its oriented box
    against the occupied voxels (links without a box collide). Then joint limits and
    self-collision between the sphere pairs in ``M[9]``.
    """
    srad = M[8]
    lim = M[6]
    n = lim.shape[0]
    for i in range(n):
        if q[i] < lim[i, 0] or q[i] > lim[i, 1]:
            return False
    fk_frames(q, M, F, P)
    sphere_centres(M, F, C)
    sph, link_box = M[7], M[13]
    boxes, bhalf, bframe = M[10], M[11], M[12]
    T = P[n]  # scratch once FK is done
    for k in range(sph.shape[0]):
        c = clearance_at(C[k, 0], C[k, 1], C[k, 2], E)
        if c <= srad[k]:
            b = link_box[int(sph[k, 6])]
            if c < 0.0 or b < 0:
                return False
            _mul44(F[int(bframe[b])], boxes[b], T)
            if box_hits_voxels(T, bhalf[b], E, C[k, 0], C[k, 1], C[k, 2], srad[k]):
                return False
    pairs = M[9]
    for p in range(pairs.shape[0]):
        a, b = pairs[p, 0], pairs[p, 1]
        dx = C[a, 0] - C[b, 0]
        dy = C[a, 1] - C[b, 1]
        dz = C[a, 2] - C[b, 2]
        rr = srad[a] + srad[b]
        if dx * dx + dy * dy + dz * dz < rr * rr:
            return False
    return True


@njit(cache=True)
def margin(q, M, E, F, P, C):
    """min over spheres of (clearance - radius) at q, m (negative: stage 1 fails)."""
    srad = M[8]
    if M[14][0] == 0.0:
        return clearance_at(q[0], q[1], q[2], E) - srad[0]
    fk_frames(q, M, F, P)
    sphere_centres(M, F, C)
    m = 1e300
    for k in range(C.shape[0]):
        c = clearance_at(C[k, 0], C[k, 1], C[k, 2], E) - srad[k]
        if c < m:
            m = c
    return m


@njit(cache=True)
def motion_bound(qa, qb, M):
    """Upper bound (m) of how far any point of the robot moves from qa to qb.

    Point robot: the Euclidean distance. Arm: sum_j w_j |dq_j| with w_j = ``M[15][j]``
    the lever arm of joint j.
    """
    info = M[14]
    if info[0] == 0.0:
        s = 0.0
        for r in range(3):
            s += (qb[r] - qa[r]) ** 2
        return np.sqrt(s)
    w = M[15]
    s = 0.0
    for i in range(qa.shape[0]):
        s += w[i] * abs(qb[i] - qa[i])
    return s


@njit(cache=True)
def advance_dt(q, Lk, M, E, F, P, C):
    """Largest fraction dt of the edge that is certainly valid from q (0: none).

    Sphere k keeps ``m_k = clearance - r_k - sqrt(3) res`` of free space and moves at
    most ``Lk[k] * dt`` (its own lever-arm bound, ``M[17]``), so dt = min_k m_k / Lk[k];
    a self-collision pair's gap g shrinks at most by (Lk[a] + Lk[b]) dt.
    """
    fk_frames(q, M, F, P)
    sphere_centres(M, F, C)
    srad = M[8]
    res = E[3][0]
    dt = 1e300
    for k in range(C.shape[0]):
        m = clearance_at(C[k, 0], C[k, 1], C[k, 2], E) - srad[k] - 1.7321 * res
        if m <= 0.0:
            return 0.0
        if Lk[k] > 0.0 and m < dt * Lk[k]:
            dt = m / Lk[k]
    pairs = M[9]
    for p in range(pairs.shape[0]):
        a, b = pairs[p, 0], pairs[p, 1]
        g = np.sqrt((C[a, 0] - C[b, 0]) ** 2 + (C[a, 1] - C[b, 1]) ** 2 + (C[a, 2] - C[b, 2]) ** 2)
        g -= srad[a] + srad[b]
        if g <= 0.0:
            return 0.0
        sl = Lk[a] + Lk[b]
        if sl > 0.0 and g < dt * sl:
            dt = g / sl
    return dt


@njit(cache=True)
def edge_valid(qa, qb, M, E, F, P, C, spacing):
    """Straight motion qa -> qb (qa valid): conservative advancement.

    From each configuration the motion advances by its certificate
    (:func:`advance_dt`, per-sphere lever arms) without checks; where the certificate
    is shorter than ``spacing`` of robot motion it advances by ``spacing`` and checks
    that configuration with the full two-stage test. So every configuration at most
    ``spacing`` apart along the motion is valid, at a fraction of the checks of uniform
    sampling in free space.
    """
    if M[14][0] == 0.0:
        return _edge_point(qa, qb, E, M[8][0], spacing)
    L = motion_bound(qa, qb, M)
    if L <= 0.0:
        return True
    dof = qa.shape[0]
    W = M[17]
    Lk = np.zeros(W.shape[0])
    for k in range(W.shape[0]):
        for j in range(dof):
            Lk[k] += W[k, j] * abs(qb[j] - qa[j])
    q = np.empty(dof)
    for r in range(dof):
        q[r] = qa[r]
    t = 0.0
    ds = spacing / L
    while True:
        E[5][0] += 1
        dt = advance_dt(q, Lk, M, E, F, P, C)
        if dt >= 1.0 - t:
            return True  # the rest of the motion, qb included, is certified
        if dt > ds:
            t += 0.999999 * dt
            for r in range(dof):
                q[r] = qa[r] + t * (qb[r] - qa[r])
            continue
        t += ds
        if t >= 1.0:
            return _valid_q(qb, M, E, F, P, C)
        for r in range(dof):
            q[r] = qa[r] + t * (qb[r] - qa[r])
        if not _valid_q(q, M, E, F, P, C):
            return False


@njit(cache=True, inline="always")
def _edge_point(qa, qb, E, rad, spacing):
    """edge_valid for the point robot (qa valid), inlined into the planners (numba inline=always).

    Exact, not sampled: validity is per voxel (``clear[voxel(p)] > rad``), so the edge is
    valid iff every voxel it passes through is. A voxel of clearance c certifies every
    point within c - rad - sqrt(3) voxels of any of its points (the distance field is
    1-Lipschitz between voxel centres), so the walk jumps by that radius through free
    space (sphere tracing) and, where the radius is below ``spacing``, visits the voxels
    the segment crosses one by one (3D DDA). Any sampling of the edge, e.g. the
    independent half-voxel check, then finds only valid voxels, with far fewer reads
    than uniform samples on long coarse-lattice and RRT edges.
    """
    clear, origin, res = E[0], E[2], E[3][0]
    dx, dy, dz = qb[0] - qa[0], qb[1] - qa[1], qb[2] - qa[2]
    L = np.sqrt(dx * dx + dy * dy + dz * dz)
    if L <= 0.0:
        return True
    u = (dx / L, dy / L, dz / L)
    marg = 1.7321 * res
    n0, n1, n2 = clear.shape[0], clear.shape[1], clear.shape[2]
    t = 0.0
    first = True
    while True:
        # (re)start the voxel walk at distance t along the edge
        p0, p1, p2 = qa[0] + t * u[0], qa[1] + t * u[1], qa[2] + t * u[2]
        i = int(np.floor((p0 - origin[0]) / res))
        j = int(np.floor((p1 - origin[1]) / res))
        k = int(np.floor((p2 - origin[2]) / res))
        tm0, td0, s0 = _dda_axis(p0, u[0], origin[0], res, i, t)
        tm1, td1, s1 = _dda_axis(p1, u[1], origin[1], res, j, t)
        tm2, td2, s2 = _dda_axis(p2, u[2], origin[2], res, k, t)
        while True:
            E[5][0] += 1
            if i < 0 or j < 0 or k < 0 or i >= n0 or j >= n1 or k >= n2:
                c = -1.0
            else:
                c = clear[i, j, k]
            if c <= rad and not first:
                return False
            first = False
            adv = c - rad - marg
            if t + adv >= L:
                return True  # the rest of the edge, qb included, is certified
            if adv > spacing:
                t += 0.999999 * adv
                break
            # next voxel along the segment
            if tm0 <= tm1 and tm0 <= tm2:
                t, i, tm0 = tm0, i + s0, tm0 + td0
            elif tm1 <= tm2:
                t, j, tm1 = tm1, j + s1, tm1 + td1
            else:
                t, k, tm2 = tm2, k + s2, tm2 + td2
            if t > L:
                return True  # qb's voxel was the last one visited


@njit(cache=True)
def _dda_axis(p, ur, o, res, idx, t):
    """(distance along the edge to the next voxel border on this axis, distance between borders, index step)."""
    if ur > 0.0:
        return t + (o + (idx + 1) * res - p) / ur, res / ur, 1
    if ur < 0.0:
        return t + (o + idx * res - p) / ur, -res / ur, -1
    return 1e300, 1e300, 0


@njit(cache=True)
def edge_ok(qa, qb, M, E, F, P, C, spacing):
    """The planners' edge test: inlined point-robot path, else :func:`edge_valid` (timed in ``E[5][1]``)."""
    t0 = _cycles()
    if M[14][0] == 0.0:
        ok = _edge_point(qa, qb, E, M[8][0], spacing)
    else:
        ok = edge_valid(qa, qb, M, E, F, P, C, spacing)
    E[5][1] += _cycles() - t0
    return ok


@njit(cache=True)
def valid_batch(Q, M, E):
    """(k, dof) configurations -> (k,) bool."""
    n = M[0].shape[0]
    F = np.empty((n + 2, 4, 4))
    P = np.empty((n + 2, 4, 4))
    C = np.empty((M[7].shape[0], 3))
    out = np.empty(Q.shape[0], np.bool_)
    q = np.empty(Q.shape[1])
    for i in range(Q.shape[0]):
        q[:] = Q[i]
        out[i] = valid_q(q, M, E, F, P, C)
    return out


@njit(cache=True)
def fk_batch(Q, M):
    """(k, n) -> (k, n+2, 4, 4): every frame (base, joints, TCP) of every configuration."""
    n = M[0].shape[0]
    out = np.empty((Q.shape[0], n + 2, 4, 4))
    P = np.empty((n + 2, 4, 4))
    for i in range(Q.shape[0]):
        fk_frames(Q[i], M, out[i], P)
    return out
