"""Greedy best-first and A* on nested power-of-two lattices with the local ASD stepsize.

The search itself is the compiled :func:`kernels_lattice.lattice_search`; this module
chooses the lattice unit (s_min for adaptive steps, the step itself for a fixed one)
and the deepest level (s_max / unit).
"""

from __future__ import annotations

import numpy as np


def search(pm, M, E, xs, qs, xg, qg, *, greedy: bool, max_expansions: int):
    """Returns (positions (k, 3), configurations (k, dof), stats dict)."""
    from maintplan_cli.pathplan.kernels_lattice import lattice_search

    fixed = pm.fixed_step
    unit = fixed if fixed > 0 else pm.s_min
    lmax = 0 if fixed > 0 else int(round(np.log2(pm.s_max / pm.s_min)))
    stats = np.zeros(4)
    # C-contiguous float64: a strided view would be a second numba signature (a second compile)
    xs, qs, xg, qg = (np.ascontiguousarray(a, float) for a in (xs, qs, xg, qg))
    X, Q = lattice_search(xs, qs, xg, qg, M, E, float(unit), np.asarray(pm.origin, float), lmax,
                          0.0 if greedy else 1.0, int(max_expansions), 0.5 * pm.resolution, stats)
    return X, Q, {"vertices": int(stats[0]), "generated": int(stats[1]), "closest": float(stats[2])}
