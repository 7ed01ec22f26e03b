"""Greedy best-first and A* on nested power-of-two lattices with the local ASD stepsize.

The search itself is the compiled :func:`kernels_lattice.lattice_search`; this module
chooses the lattice unit (s_min for adaptive steps, the step itself for a fixed one)
and the deepest level (s_max / unit).
"""

from __future__ import annotations

import time

import numpy as np

# dense lattice indexes, all entries empty, by length: the kernel hands its index back clean,
# so queries on one map (a benchmark, --pairwise, a sequence's legs) allocate it once
_INDEXES: dict[int, np.ndarray] = {}


def _index_size(pm, unit: float | None = None) -> int:
    """Entries of the lattice index of ``pm`` (1: the kernel's own hash table)."""
    from maintplan_cli.pathplan import kernels_lattice as kl

    if unit is None:
        unit = pm.fixed_step if pm.fixed_step > 0 else pm.s_min
    n = kl.dense_size(pm.shape, pm.resolution, unit)
    return 1 if n > kl._DENSE_MAX else n


def reserve(pm) -> None:
    """Make the lattice index of ``pm`` ready before a query's clock starts: a first query's
    allocation (up to 16 MB) is set-up, not search, and would otherwise be timed as the first query's."""
    from maintplan_cli.pathplan import kernels_lattice as kl

    n = _index_size(pm)
    if n not in _INDEXES:
        _INDEXES[n] = np.full(n, kl._EMPTY, np.int32)


def search(pm, M, E, xs, qs, xg, qg, *, greedy: bool, max_expansions: int, time_limit: float = 0.0):
    """Returns (positions (k, 3), configurations (k, dof), stats dict); ``time_limit`` in s
    (<= 0: none). Without a path, stats["stop"] says why the search ended."""
    from maintplan_cli.geometry.tol import DEFAULT
    from maintplan_cli.pathplan import kernels_lattice as kl

    fixed = pm.fixed_step
    unit = fixed if fixed > 0 else pm.s_min
    lmax = 0 if fixed > 0 else int(round(np.log2(pm.s_max / pm.s_min)))
    stats = np.zeros(5)
    n = _index_size(pm, unit)
    # taken out while in use: an exception inside the kernel leaves it out (written to), not back
    grid = _INDEXES.pop(n, None)
    if grid is None:
        grid = np.full(n, kl._EMPTY, np.int32)
    deadline = time.perf_counter() + time_limit if time_limit > 0 else 0.0
    # C-contiguous float64: a strided view would be a second numba signature (a second compile)
    xs, qs, xg, qg = (np.ascontiguousarray(a, float) for a in (xs, qs, xg, qg))
    X, Q = kl.lattice_search(xs, qs, xg, qg, M, E, float(unit), np.asarray(pm.origin, float), lmax,
                             0.0 if greedy else 1.0, int(max_expansions), deadline, DEFAULT.motion, grid,
                             stats)
    if len(_INDEXES) >= 4:  # a few maps' worth (16 MB at most each)
        _INDEXES.pop(next(iter(_INDEXES)))
    _INDEXES[n] = grid
    why = ""
    if len(X) == 0:  # (worded only when there is no path)
        why = {kl.STOP_EXHAUSTED: "every lattice node reachable from the start was expanded",
               kl.STOP_EXPANSIONS: f"the expansion limit ({int(max_expansions):,}) was reached",
               kl.STOP_TIME: f"the time limit ({time_limit:g} s) was reached"}.get(int(stats[4]), "")
    return X, Q, {"vertices": int(stats[0]), "generated": int(stats[1]), "closest": float(stats[2]), "stop": why}
