"""RRT and RRT-Connect drivers: time limit, seeded random numbers, growing trees.

The iterations run in the compiled :mod:`kernels_rrt` in chunks (256 iterations first,
doubling to 4096), so the time limit is checked a few times per millisecond at most and
the uniform samples come from the one ``numpy.random.Generator`` of ``--seed``. A chunk
during which numba compiled the kernel for new argument types restarts the clock: the
time limit is for planning, not for a first run's compilation.
"""

from __future__ import annotations

import time

import numpy as np

from maintplan_cli.geometry.tol import DEFAULT
from maintplan_cli.pathplan.kernels_rrt import GRID_MIN, birrt_chunk, branch_indices, rrt_chunk
from maintplan_cli.robots.pack import JOINT


def _trees(cap, D, dof, point: bool):
    """States, configurations, TCP positions and parent links; the kernels write a node's
    slots when they add it, so only the root's parent link needs a value (-1). A point
    robot's state, configuration and TCP are one position: one array serves all three (the
    kernels write the same values to each)."""
    Par = np.empty(cap, np.int64)
    Par[0] = -1
    if point:
        X = np.empty((cap, 3))
        return [X, X, X, Par]
    return [np.empty((cap, D)), np.empty((cap, dof)), np.empty((cap, 3)), Par]


def _grow(tree):
    """The tree's arrays at twice the capacity (a point robot's one position array once)."""
    X, Q, T, Par = tree
    nX = np.concatenate((X, np.empty_like(X)))
    return [nX, *(nX if a is X else np.concatenate((a, np.empty_like(a))) for a in (Q, T)),
            np.concatenate((Par, np.empty_like(Par)))]


# trees of the initial capacity, kept between queries: the kernels read only nodes below the
# count, so a tree is reused as it is (its root rewritten): a short query then spends nothing
# on allocating its trees.
_POOL: dict = {}


def _take_trees(cap, D, dof, point: bool, bidirectional: bool):
    got = _POOL.pop((cap, D, dof, point, bidirectional), None)
    if got is not None:
        return got
    return _trees(cap, D, dof, point), (_trees(cap, D, dof, point) if bidirectional else None)


# no grid (yet): a point-robot tree gets one when it reaches GRID_MIN nodes (building one
# costs ~20 us, a large share of a short point-robot query); arms never do
_NO_GRID = np.zeros(4, np.int64)
_NO_GF = np.zeros(11)
_ONES3 = np.ones(3)  # Cartesian distance weights (the kernels only read them)


def _grid(pm, cap: int):
    """A point-robot tree's nearest-neighbour grid (kernels_rrt._nearest_ix): cells of s_max / 2
    over the map, at most 48 per axis; its nodes are indexed at the next query."""
    GF = np.zeros(11)
    lo, hi = pm.bounds_cached()
    ext = float(np.max(hi - lo))
    h = max(0.5 * float(pm.s_max), ext / 48.0, float(pm.resolution))
    dims = np.maximum(np.ceil((hi - lo) / h).astype(np.int64), 1)
    GI = np.full(4 + int(np.prod(dims)) + cap, -1, np.int64)
    GI[0], GI[1:4] = 0, dims
    GF[:3], GF[3], GF[4] = lo, 1.0 / h, h
    GF[5:8], GF[8:11] = np.inf, -np.inf  # the indexed nodes' bounding box
    return GI, GF


def _grow_grid(GI, cap_new: int):
    if GI is _NO_GRID:
        return GI
    ncell = int(np.prod(GI[1:4]))
    return np.concatenate((GI, np.full(4 + ncell + cap_new - len(GI), -1, np.int64)))


def _branch(tree, i):
    X, Q, _, Par = tree
    idx = branch_indices(Par, i)
    return X[idx], Q[idx]


# iterations per kernel call, doubling from the first to the last size: the clock is read
# between calls, so a call's length bounds the overrun of a time limit. The sizes do not depend
# on the clock (the random stream, drawn per call, and so the paths stay the same for a seed).
# A point robot's iteration takes ~1 us (a call's argument checks tens of us); an arm's solves
# IK, 30-100 us: thousands per call would overrun a 0.01 s limit many times over, 64 take a few ms.
CHUNKS_POINT = (256, 1024)
CHUNKS_ARM = (16, 64)


def search(pm, M, E, mode, robot, xs, qs, xg, qg, *, bidirectional: bool, time_limit: float, goal_bias: float, rng):
    """Returns (planning states (k, D), configurations (k, dof), stats)."""
    dof = len(qs)
    if mode == JOINT:
        lo, hi = robot.limits[:, 0].copy(), robot.limits[:, 1].copy()
        wx = robot.lever_arms()
        x_s, x_g = qs, qg
    else:
        lo, hi = pm.bounds_cached()
        wx = _ONES3
        x_s, x_g = xs, xg
    # C-contiguous float64 everywhere: a strided view (a pose's translation column) is a
    # different numba signature and would compile the kernel a second time
    x_s, x_g, qs, qg = (np.ascontiguousarray(a, float) for a in (x_s, x_g, qs, qg))
    xs, xg = (np.ascontiguousarray(a, float) for a in (xs, xg))
    D = len(x_s)
    fixed = float(pm.fixed_step)
    tol = DEFAULT.motion
    cap = 1024
    point = bool(robot.is_point)
    A, B = _take_trees(cap, D, dof, point, bidirectional)
    A[0][0] = x_s
    if not point:
        A[1][0], A[2][0] = qs, xs
    GA = GB = _NO_GRID
    GFA = GFB = _NO_GF
    if bidirectional:
        B[0][0] = x_g
        if not point:
            B[1][0], B[2][0] = qg, xg
        cnt = np.array([1, 1, 0, -1, -1, 0], np.int64)
    else:
        cnt = np.array([1, -1], np.int64)
    # each kernel call costs tens of us of argument checking: start with 256 iterations
    kernel = birrt_chunk if bidirectional else rrt_chunk
    if bidirectional:  # the kernel writes the path here when the trees meet
        PX, PQ = np.empty((2 * cap, D)), np.empty((2 * cap, dof))
    chunk, chunk_max = CHUNKS_POINT if point else CHUNKS_ARM
    t0 = time.perf_counter()
    status = 0
    while True:
        U = rng.random((chunk, D + (0 if bidirectional else 1)))
        n_sig = len(kernel.overloads)  # (.signatures builds a list: 19 us a call)
        if bidirectional:
            status = birrt_chunk(*A, *B, cnt, U, lo, hi, wx, fixed, M, E, tol, GA, GB, GFA, GFB, PX, PQ)
        else:
            status = rrt_chunk(*A, cnt, U, lo, hi, wx, fixed, x_g, goal_bias, M, E, tol, qg, GA, GFA)
        if len(kernel.overloads) != n_sig:
            t0 = time.perf_counter()
        if status == 1:
            break
        if point and GA is _NO_GRID and cnt[0] >= GRID_MIN:
            GA, GFA = _grid(pm, len(A[0]))
        if point and bidirectional and GB is _NO_GRID and cnt[1] >= GRID_MIN:
            GB, GFB = _grid(pm, len(B[0]))
        if status == 2:
            A = _grow(A)
            GA = _grow_grid(GA, len(A[0]))
            if bidirectional:
                B = _grow(B)
                GB = _grow_grid(GB, len(B[0]))
                PX, PQ = np.empty((len(A[0]) + len(B[0]), D)), np.empty((len(A[0]) + len(B[0]), dof))
            continue
        if time.perf_counter() - t0 > time_limit:
            break
        chunk = min(chunk * 2, chunk_max)
    n_a = int(cnt[0])
    verts = n_a + (int(cnt[1]) if bidirectional else 0)
    if status != 1:
        T = A[2][:n_a]
        closest = float(np.min(np.linalg.norm(T - np.asarray(xg), axis=1)))
        return np.empty((0, D)), np.empty((0, dof)), {"vertices": verts, "closest": closest}
    if bidirectional:
        k = int(cnt[5])
        X, Q = PX[:k], PQ[:k]  # (this query's own arrays)
    else:
        X, Q = _branch(A, int(cnt[1]))  # (fancy indexing: copies, the trees go back to the pool)
    if len(A[0]) == cap and (B is None or len(B[0]) == cap):
        _POOL[(cap, D, dof, point, bidirectional)] = (A, B)
    return X, Q, {"vertices": verts, "closest": 0.0}
