"""Assignment (AP) relaxation of the SOP and its dual potentials, for additive bounding.

A path 0 -> ... -> n-1 plus the closing arc (n-1 -> 0) is an assignment: every node but the
end has one successor, every node but the start one predecessor. With dual potentials u, v of
the assignment problem (``c[i, j] - u[i] - v[j] >= 0`` on every allowed arc), the cost of the
arcs still to come from a state ``(S, last)`` is

    sum_{i in R + last} u[i] + sum_{j in R + end} v[j] + (their reduced costs, all >= 0),

so the dual sums plus any bound on the reduced costs is a lower bound (Carpaneto and Toth's
additive bounding). At the root it is the AP bound, usually far above a sum of cheapest arcs.
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import linear_sum_assignment  # at import time: its first import takes ~0.5 s

from maintplan_cli.sequence.problem import Problem


def hungarian(a: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Minimum-cost assignment of a square matrix with dual potentials (O(n^3), numpy rows).

    Returns ``(col_of_row, u, v)`` with ``a[i, j] - u[i] - v[j] >= 0`` (up to rounding) and
    equality on the assignment, so ``u.sum() + v.sum()`` is the optimum.
    """
    n = a.shape[0]
    inf = np.inf
    u = np.zeros(n + 1)
    v = np.zeros(n + 1)
    p = np.zeros(n + 1, dtype=np.int64)  # p[j]: row assigned to column j (1-based, 0 = none)
    way = np.zeros(n + 1, dtype=np.int64)
    A = np.zeros((n + 1, n + 1))
    A[1:, 1:] = a
    for i in range(1, n + 1):
        p[0] = i
        j0 = 0
        minv = np.full(n + 1, inf)
        used = np.zeros(n + 1, dtype=bool)
        while True:
            used[j0] = True
            i0 = p[j0]
            cur = A[i0, 1:] - u[i0] - v[1:]
            free = ~used[1:]
            better = free & (cur < minv[1:])
            minv[1:][better] = cur[better]
            way[1:][better] = j0
            cand = np.where(free, minv[1:], inf)
            j1 = int(np.argmin(cand)) + 1
            delta = cand[j1 - 1]
            u[p[used]] += delta
            v[used] -= delta
            minv[1:][free] -= delta
            j0 = j1
            if p[j0] == 0:
                break
        while True:
            j1 = way[j0]
            p[j0] = p[j1]
            j0 = j1
            if j0 == 0:
                break
    col = np.zeros(n, dtype=np.int64)
    for j in range(1, n + 1):
        if p[j]:
            col[p[j] - 1] = j - 1
    return col, u[1:], v[1:]


def ap_bound(problem: Problem) -> float:
    """The AP lower bound alone (scipy's assignment solver, no duals): fast for any size."""
    c = _closed(problem)
    r, col = linear_sum_assignment(c)
    value = float(c[r, col].sum())
    return value if value < problem.big else 0.0


def _closed(problem: Problem) -> np.ndarray:
    """Costs of the assignment relaxation: the end's only successor is the start, at cost 0."""
    c = problem.costs.copy()
    n = problem.n
    big = problem.big
    c[n - 1, :] = big
    c[:, 0] = big
    c[n - 1, 0] = 0.0
    if n == 2:
        c[0, 1] = problem.costs[0, 1]
    return c


def ap_duals(problem: Problem) -> tuple[float, np.ndarray, np.ndarray, np.ndarray]:
    """AP bound of the SOP, potentials u, v and reduced costs (forbidden arcs stay ``big``).

    The closing arc end -> start costs 0 and is the only arc into the start or out of the end.
    """
    c = _closed(problem)
    big = problem.big
    _, u, v = hungarian(c)
    value = float(u.sum() + v.sum())
    red = c - u[:, None] - v[None, :]
    red = np.maximum(red, 0.0)
    red[c >= big] = big
    return value, u, v, red
