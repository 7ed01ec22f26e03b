"""Compiled damped-least-squares IK and the planners' state realisation (numba).

``realize`` turns a planning state into a configuration: the point robot and joint
space planning use it as is; Cartesian arm planning (mode 2) solves IK for the new TCP
position warm-started from the parent's configuration, holding the TCP orientation
``M.target`` when ``info[4]`` is set, so neighbouring nodes get neighbouring
configurations (the paper's Cartesian planning with the whole arm checked).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from maintplan_cli.robots.kernels_robot import fk_frames, valid_q


@njit(cache=True)
def _solve_spd(A, b, x, m):
    """x = A^-1 b for a small symmetric positive definite A (Cholesky, in place on A).

    Hand-written so the kernel needs no LAPACK bindings (they dominate compile time)."""
    for j in range(m):
        d = A[j, j]
        for k in range(j):
            d -= A[j, k] * A[j, k]
        d = np.sqrt(max(d, 1e-300))
        A[j, j] = d
        for i in range(j + 1, m):
            v = A[i, j]
            for k in range(j):
                v -= A[i, k] * A[j, k]
            A[i, j] = v / d
    for i in range(m):  # L z = b
        v = b[i]
        for k in range(i):
            v -= A[i, k] * x[k]
        x[i] = v / A[i, i]
    for i in range(m - 1, -1, -1):  # L^T x = z
        v = x[i]
        for k in range(i + 1, m):
            v -= A[k, i] * x[k]
        x[i] = v / A[i, i]


@njit(cache=True)
def ik_dls(target, q0, M, F, P, qout, iters, tol, lam, orient):
    """Damped least squares: dq = J^T (J J^T + lam^2 I)^-1 e, warm-started at q0.

    Parameters
    ----------
    target : (4, 4) float, wanted TCP pose in the world (only the position when
        ``orient`` is False).
    q0 : (n,) float, start configuration (the parent's, for continuity).
    qout : (n,) float, the solution (written).
    iters, tol, lam : iteration cap, position tolerance (m; 10x it in rad for the
        orientation), damping.

    Returns
    -------
    bool, True when converged within the joint limits.
    """
    A, axis, jtype, lim = M.A, M.axis, M.jtype, M.lim
    n = A.shape[0]
    m = 6 if orient else 3
    for i in range(n):
        qout[i] = q0[i]
    J = np.zeros((m, n))
    e = np.zeros(m)
    JJ = np.empty((m, m))
    y = np.empty(m)
    dq = np.empty(n)
    for _ in range(iters):
        fk_frames(qout, M, F, P)
        T = F[n + 1]
        err_p = 0.0
        for r in range(3):
            e[r] = target[r, 3] - T[r, 3]
            err_p += e[r] * e[r]
        err_o = 0.0
        if orient:
            for r in range(3):
                e[3 + r] = 0.0
            for c in range(3):  # 0.5 * sum_c R[:, c] x Rt[:, c]
                ax, ay, az = T[0, c], T[1, c], T[2, c]
                bx, by, bz = target[0, c], target[1, c], target[2, c]
                e[3] += 0.5 * (ay * bz - az * by)
                e[4] += 0.5 * (az * bx - ax * bz)
                e[5] += 0.5 * (ax * by - ay * bx)
            err_o = e[3] * e[3] + e[4] * e[4] + e[5] * e[5]
        if err_p < tol * tol and err_o < 100.0 * tol * tol:
            return True
        for i in range(n):
            Pi = P[i]
            zx = Pi[0, 0] * axis[i, 0] + Pi[0, 1] * axis[i, 1] + Pi[0, 2] * axis[i, 2]
            zy = Pi[1, 0] * axis[i, 0] + Pi[1, 1] * axis[i, 1] + Pi[1, 2] * axis[i, 2]
            zz = Pi[2, 0] * axis[i, 0] + Pi[2, 1] * axis[i, 1] + Pi[2, 2] * axis[i, 2]
            if jtype[i] == 0:
                dx, dy, dz = T[0, 3] - Pi[0, 3], T[1, 3] - Pi[1, 3], T[2, 3] - Pi[2, 3]
                J[0, i] = zy * dz - zz * dy
                J[1, i] = zz * dx - zx * dz
                J[2, i] = zx * dy - zy * dx
                if orient:
                    J[3, i], J[4, i], J[5, i] = zx, zy, zz
            else:
                J[0, i], J[1, i], J[2, i] = zx, zy, zz
                if orient:
                    J[3, i], J[4, i], J[5, i] = 0.0, 0.0, 0.0
        for r in range(m):
            for c in range(m):
                acc = 0.0
                for k in range(n):
                    acc += J[r, k] * J[c, k]
                JJ[r, c] = acc + (lam * lam if r == c else 0.0)
        _solve_spd(JJ, e, y, m)
        nrm = 0.0
        for k in range(n):
            acc = 0.0
            for r in range(m):
                acc += J[r, k] * y[r]
            dq[k] = acc
            nrm += acc * acc
        nrm = np.sqrt(nrm)
        if nrm > 0.5:  # a trust region: large DLS steps overshoot near singularities
            dq *= 0.5 / nrm
        for i in range(n):
            qout[i] = min(max(qout[i] + dq[i], lim[i, 0]), lim[i, 1])
    fk_frames(qout, M, F, P)
    T = F[n + 1]
    err_p = (target[0, 3] - T[0, 3]) ** 2 + (target[1, 3] - T[1, 3]) ** 2 + (target[2, 3] - T[2, 3]) ** 2
    return err_p < tol * tol


@njit(cache=True)
def realize(x, q_parent, qout, M, E, F, P, C):
    """Planning state x -> configuration qout; False when IK fails or it collides."""
    if M.info[0] != 2.0:
        for r in range(x.shape[0]):
            qout[r] = x[r]
        return valid_q(qout, M, E, F, P, C)
    return _realize_ik(x, q_parent, qout, M, E, F, P, C)


@njit(cache=True)
def _realize_ik(x, q_parent, qout, M, E, F, P, C):
    info = M.info
    target = M.target.copy()
    target[0, 3], target[1, 3], target[2, 3] = x[0], x[1], x[2]
    ok = ik_dls(target, q_parent, M, F, P, qout, int(info[1]), info[2], info[3], info[4] != 0.0)
    if not ok:
        return False
    return valid_q(qout, M, E, F, P, C)


@njit(cache=True)
def tcp_of(q, x, M, F, P, out):
    """The TCP position of a node (for the local stepsize): x itself unless joint space."""
    mode = int(M.info[0])
    if mode == 1:
        fk_frames(q, M, F, P)
        n = M.A.shape[0]
        out[0], out[1], out[2] = F[n + 1, 0, 3], F[n + 1, 1, 3], F[n + 1, 2, 3]
    else:
        out[0], out[1], out[2] = x[0], x[1], x[2]


@njit(cache=True)
def ik_batch(targets, q0, M, iters, tol, lam, orient):
    """A chain of IK solves, each warm-started from the previous solution.

    targets : (k, 4, 4) TCP poses; returns ((k, n) configurations, (k,) converged).
    """
    n = M.A.shape[0]
    F = np.empty((n + 2, 4, 4))
    P = np.empty((n + 2, 4, 4))
    Q = np.empty((targets.shape[0], n))
    ok = np.empty(targets.shape[0], np.bool_)
    q = q0.copy()
    for i in range(targets.shape[0]):
        ok[i] = ik_dls(targets[i], q, M, F, P, Q[i], iters, tol, lam, orient)
        q = Q[i].copy()
    return Q, ok
