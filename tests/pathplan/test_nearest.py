"""The RRTs' nearest-neighbour grid returns the plain scan's node (ties included), for trees
that grow between queries, queries near and far from the tree, and inside and outside it."""

from __future__ import annotations

import numpy as np

from maintplan_cli.pathplan.kernels_rrt import GRID_MIN, _nearest, _nearest_ix
from maintplan_cli.pathplan.rrt import _grid, _grow_grid
from tests.pathplan.helpers import wall_map


def test_grid_nearest_equals_the_scan():
    pm = wall_map()
    lo, hi = pm.bounds
    rng = np.random.default_rng(5)
    cap = 4 * GRID_MIN
    X = np.empty((cap, 3))
    # a compact blob (as an RRT tree is) plus a few far nodes, and lattice points (exact ties)
    centre = lo + 0.3 * (hi - lo)
    X[: cap // 2] = centre + rng.normal(0, 0.05, (cap // 2, 3))
    X[cap // 2 : cap - 64] = rng.uniform(lo, hi, (cap // 2 - 64, 3))
    X[cap - 64 :] = np.round(rng.uniform(lo, hi, (64, 3)) / 0.04) * 0.04
    X = np.clip(X, lo, hi - 1e-9)
    GI, GF = _grid(pm, GRID_MIN)
    wx = np.ones(3)
    n = GRID_MIN
    checked = 0
    while n <= cap:
        if len(GI) < 4 + int(np.prod(GI[1:4])) + n:
            GI = _grow_grid(GI, 2 * (len(GI) - 4 - int(np.prod(GI[1:4]))))
        queries = np.vstack((rng.uniform(lo, hi, (40, 3)), centre + rng.normal(0, 0.03, (40, 3)), X[:n:97]))
        for q in queries:
            assert _nearest_ix(X, n, q, wx, GI, GF) == _nearest(X, n, q, wx)
            checked += 1
        n += GRID_MIN // 2 + 17  # the tree grew: its new nodes are indexed at the next query
    assert checked > 500 and GI[0] == n - (GRID_MIN // 2 + 17)
