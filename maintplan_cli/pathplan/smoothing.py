"""Shortcutting, then a Bernstein-Bezier curve sampled at half-voxel spacing, every piece checked.

1. Shortcut: from each vertex jump to the farthest later vertex reachable by a
   collision-free straight motion (then a few seeded random shortcuts).
2. Bezier: the shortened vertices are the control points of one Bernstein-Bezier
   curve ``B(t) = sum_i C(n,i) t^i (1-t)^(n-i) P_i``; its ends are the path's ends.
   The curve is sampled so no robot point moves more than half a voxel between
   samples; the path is the polyline through the samples, and every sample-to-sample
   motion is checked continuously (exact for the point robot, conservative advancement
   for arms). Where it collides it is
   refined: the control polygon is split at its interior vertex nearest the collision
   and each half gets its own curve (C0 at the split), down to straight segments,
   which are known to be free; so smoothing never returns a colliding path.
Arms are smoothed in joint space (the TCP path follows by FK).
"""

from __future__ import annotations

import numpy as np
from scipy.special import comb


def _scratch(M):
    n = M.A.shape[0]
    return np.empty((n + 2, 4, 4)), np.empty((n + 2, 4, 4)), np.empty((M.sph.shape[0], 3))


def shortcut(Q, M, E, res, rng, tries: int = 20) -> np.ndarray:
    from maintplan_cli.geometry.tol import DEFAULT
    from maintplan_cli.robots.kernels_robot import edge_ok

    F, P, C = _scratch(M)
    sp = DEFAULT.motion
    Q = np.ascontiguousarray(Q)
    out, i = [0], 0
    while i < len(Q) - 1:
        j = len(Q) - 1
        while j > i + 1 and not edge_ok(Q[i], Q[j], M, E, F, P, C, sp):
            j -= 1
        out.append(j)
        i = j
    Q = Q[out]
    for _ in range(tries if len(Q) > 3 else 0):
        a, b = sorted(rng.integers(0, len(Q), 2))
        if b - a < 2:
            continue
        if edge_ok(Q[a], Q[b], M, E, F, P, C, sp):
            Q = np.concatenate((Q[: a + 1], Q[b:]))
    return np.ascontiguousarray(Q)


def _samples(CP, M, res) -> int:
    from maintplan_cli.robots.kernels_robot import motion_bound

    L = sum(motion_bound(CP[i], CP[i + 1], M) for i in range(len(CP) - 1))
    return max(int(np.ceil(L / (0.5 * res))) + 1, 2)


def bezier(CP, k) -> np.ndarray:
    """(k, dof) samples of the Bernstein-Bezier curve of control points CP (n+1, dof)."""
    n = len(CP) - 1
    t = np.linspace(0.0, 1.0, k)[:, None]
    i = np.arange(n + 1)[None, :]
    Bn = comb(n, i) * t**i * (1 - t) ** (n - i)
    S = Bn @ CP
    S[0], S[-1] = CP[0], CP[-1]
    return S


def _first_collision(S, M, E, res):
    from maintplan_cli.geometry.tol import DEFAULT
    from maintplan_cli.robots.kernels_robot import edge_ok

    F, P, C = _scratch(M)
    for i in range(len(S) - 1):
        if not edge_ok(S[i], S[i + 1], M, E, F, P, C, DEFAULT.motion):
            return i
    return -1


def _smooth_span(CP, M, E, res):
    if len(CP) <= 2:
        return densify(CP, M, res)
    k = _samples(CP, M, res)
    S = np.ascontiguousarray(bezier(CP, k))
    bad = _first_collision(S, M, E, res)
    if bad < 0:
        return S
    # split at the interior control point nearest (in parameter) to the collision
    t = bad / max(k - 1, 1)
    m = int(np.clip(round(t * (len(CP) - 1)), 1, len(CP) - 2))
    left = _smooth_span(CP[: m + 1], M, E, res)
    right = _smooth_span(CP[m:], M, E, res)
    return np.concatenate((left, right[1:]))


def densify(Q, M, res) -> np.ndarray:
    """The polyline through Q sampled at half-voxel motion spacing."""
    from maintplan_cli.robots.kernels_robot import motion_bound

    out = [Q[:1]]
    for i in range(len(Q) - 1):
        k = max(int(np.ceil(motion_bound(Q[i], Q[i + 1], M) / (0.5 * res))), 1)
        t = np.linspace(0, 1, k + 1)[1:, None]
        out.append(Q[i] + t * (Q[i + 1] - Q[i]))
    return np.ascontiguousarray(np.concatenate(out))


def smooth(Q, M, E, res, rng) -> np.ndarray:
    """Shortcut then Bezier-smooth a path of configurations; (k, dof) dense samples."""
    S = shortcut(np.asarray(Q, float), M, E, res, rng)
    return _smooth_span(S, M, E, res)
