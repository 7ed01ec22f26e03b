"""Compiled joint-space RRT-Connect against exact obstacles (numba).

The same algorithm as OMPL's RRTConnect (Kuffner and LaValle, 2000): grow the tree from one end
one ``range`` step toward a uniform sample, then pull the other tree toward the new node step
after step until it reaches it or is trapped, and swap. Distances are Euclidean in joint space
(rad), as OMPL's and VAMP's. Validity is :func:`kernels_primitives.valid_prim`, motions
:func:`kernels_primitives.edge_prim` (continuous: conservative advancement on exact clearances).
The direct motion start -> goal is tried first. The driver (:mod:`maintplan_cli.pathplan.connect`)
owns the arrays, the random numbers and the time limit; a kernel call runs a chunk of iterations.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from maintplan_cli.robots.kernels_primitives import edge_prim, valid_prim

TRAPPED, ADVANCED, REACHED = 0, 1, 2


@njit(cache=True)
def _nearest(X, n, x):
    best, bi = 1e300, 0
    D = X.shape[1]
    for i in range(n):
        s = 0.0
        for r in range(D):
            d = X[i, r] - x[r]
            s += d * d
            if s >= best:
                break
        if s < best:
            best, bi = s, i
    return bi, np.sqrt(best)


@njit(cache=True)
def _extend(X, Par, cnt, k, x, rng_, M, Ob, E, F, P, C, Lk, spacing, qn):
    """One step of tree k toward x: TRAPPED, ADVANCED or REACHED; the new node is X[cnt[k] - 1]."""
    n = cnt[k]
    i, d = _nearest(X, n, x)
    D = X.shape[1]
    if d <= rng_:
        for r in range(D):
            qn[r] = x[r]
        out = REACHED
    else:
        f = rng_ / d
        for r in range(D):
            qn[r] = X[i, r] + f * (x[r] - X[i, r])
        out = ADVANCED
    if d <= 0.0:
        return REACHED
    if not valid_prim(qn, M, Ob, E, F, P, C):
        return TRAPPED
    if not edge_prim(X[i], qn, M, Ob, E, F, P, C, Lk, spacing):
        return TRAPPED
    for r in range(D):
        X[n, r] = qn[r]
    Par[n] = i
    cnt[k] = n + 1
    return out


@njit(cache=True)
def connect_chunk(XA, PA, XB, PB, cnt, U, lo, hi, rng_, M, Ob, E, spacing, PX):
    """Up to ``len(U)`` iterations. ``cnt`` = [nodes of A, nodes of B, which tree holds the start
    (0: A), path length]; the trees swap roles by index each iteration. Returns 1 (path in
    ``PX[:cnt[3]]``, start first), 2 (a tree is full: grow and call again) or 0 (chunk done)."""
    n_j = M.A.shape[0]
    F = np.empty((n_j + 2, 4, 4))
    P = np.empty((n_j + 2, 4, 4))
    C = np.empty((M.sph.shape[0], 3))
    Lk = np.empty(M.sph.shape[0])
    D = XA.shape[1]
    x = np.empty(D)
    qn = np.empty(D)
    cap = XA.shape[0]
    for it in range(U.shape[0]):
        if cnt[0] >= cap - 1 or cnt[1] >= cap - 1:
            return 2
        for r in range(D):
            x[r] = lo[r] + U[it, r] * (hi[r] - lo[r])
        a_is_a = (it + cnt[2]) % 2 == 0  # alternate which tree grows toward the sample
        if a_is_a:
            X1, P1, X2, P2, k1, k2 = XA, PA, XB, PB, 0, 1
        else:
            X1, P1, X2, P2, k1, k2 = XB, PB, XA, PA, 1, 0
        s = _extend(X1, P1, cnt, k1, x, rng_, M, Ob, E, F, P, C, Lk, spacing, qn)
        if s == TRAPPED:
            continue
        tgt = X1[cnt[k1] - 1].copy()
        while True:
            if cnt[k2] >= cap - 1:
                return 2
            s2 = _extend(X2, P2, cnt, k2, tgt, rng_, M, Ob, E, F, P, C, Lk, spacing, qn)
            if s2 != ADVANCED:
                break
        if s2 == REACHED:
            # X1's new node and X2's node at the same configuration (X2's nearest to it)
            j2, _ = _nearest(X2, cnt[k2], tgt)
            if k1 == 0:
                ia, ib = cnt[0] - 1, j2
            else:
                ia, ib = j2, cnt[1] - 1
            cnt[3] = _join(PX, XA, PA, ia, XB, PB, ib)
            return 1
    return 0


@njit(cache=True)
def _join(PX, XA, PA, ia, XB, PB, ib):
    """Path into PX: the start tree A's branch root -> ia, then B's from ib to its root (the
    meeting configuration once)."""
    na = 0
    j = ia
    while j >= 0:
        na += 1
        j = PA[j]
    j = ia
    for t in range(na - 1, -1, -1):
        PX[t] = XA[j]
        j = PA[j]
    k = na
    same = True
    for r in range(XA.shape[1]):
        if abs(XA[ia, r] - XB[ib, r]) > 1e-12:
            same = False
    j = PB[ib] if same else ib
    while j >= 0:
        PX[k] = XB[j]
        k += 1
        j = PB[j]
    return k


@njit(cache=True)
def path_edges_free(Q, M, Ob, E, spacing):
    """Is the polyline through Q free (every vertex and every motion)?"""
    n_j = M.A.shape[0]
    F = np.empty((n_j + 2, 4, 4))
    P = np.empty((n_j + 2, 4, 4))
    C = np.empty((M.sph.shape[0], 3))
    Lk = np.empty(M.sph.shape[0])
    if not valid_prim(Q[0], M, Ob, E, F, P, C):
        return False
    for i in range(Q.shape[0] - 1):
        if not edge_prim(Q[i], Q[i + 1], M, Ob, E, F, P, C, Lk, spacing):
            return False
    return True


@njit(cache=True)
def shortcut(Q, M, Ob, E, spacing, U):
    """Path simplification (OMPL's reduceVertices then shortcutPath in spirit): drop every
    vertex whose neighbours see each other, then for each row of U try joining two random
    points on the path (fractions of its vertex index range). Returns the new path."""
    n_j = M.A.shape[0]
    F = np.empty((n_j + 2, 4, 4))
    P = np.empty((n_j + 2, 4, 4))
    C = np.empty((M.sph.shape[0], 3))
    Lk = np.empty(M.sph.shape[0])
    D = Q.shape[1]
    cur = Q.copy()
    n = cur.shape[0]
    # greedy: from each kept vertex, the farthest later vertex it sees directly
    out = np.empty_like(cur)
    out[0] = cur[0]
    k = 1
    i = 0
    while i < n - 1:
        j = n - 1
        while j > i + 1:
            if edge_prim(cur[i], cur[j], M, Ob, E, F, P, C, Lk, spacing):
                break
            j -= 1
        out[k] = cur[j]
        k += 1
        i = j
    cur = out[:k].copy()
    a = np.empty(D)
    b = np.empty(D)
    for it in range(U.shape[0]):
        n = cur.shape[0]
        if n < 3:
            break
        s1 = U[it, 0] * (n - 1)
        s2 = U[it, 1] * (n - 1)
        if s1 > s2:
            s1, s2 = s2, s1
        i1, i2 = int(s1), int(s2)
        if i1 == i2 or i2 >= n - 1 and i1 >= n - 2:
            continue
        if i2 >= n - 1:
            i2 = n - 2
        f1, f2 = s1 - i1, s2 - i2
        for r in range(D):
            a[r] = cur[i1, r] + f1 * (cur[i1 + 1, r] - cur[i1, r])
            b[r] = cur[i2, r] + f2 * (cur[i2 + 1, r] - cur[i2, r])
        # the detour a -> cur[i1+1..i2] -> b against the shortcut a -> b
        old = 0.0
        prev = a
        for t in range(i1 + 1, i2 + 1):
            d = 0.0
            for r in range(D):
                d += (cur[t, r] - prev[r]) ** 2
            old += np.sqrt(d)
            prev = cur[t]
        d = 0.0
        for r in range(D):
            d += (b[r] - prev[r]) ** 2
        old += np.sqrt(d)
        new = 0.0
        for r in range(D):
            new += (b[r] - a[r]) ** 2
        if np.sqrt(new) >= old - 1e-9:
            continue
        if not edge_prim(a, b, M, Ob, E, F, P, C, Lk, spacing):
            continue
        # the pieces of the two cut segments pass the same test (the check is conservative, so
        # a piece of a free motion could, within eps of an obstacle, be refused by it)
        if not edge_prim(cur[i1], a, M, Ob, E, F, P, C, Lk, spacing) or \
                not edge_prim(b, cur[i2 + 1], M, Ob, E, F, P, C, Lk, spacing):
            continue
        nxt = np.empty((i1 + 1 + 2 + (n - i2 - 1), D))
        nxt[:i1 + 1] = cur[:i1 + 1]
        nxt[i1 + 1] = a
        nxt[i1 + 2] = b
        nxt[i1 + 3:] = cur[i2 + 1:]
        cur = nxt
    return cur
