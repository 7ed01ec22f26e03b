"""Loading a planner's compiled kernels before the first query's clock starts.

:func:`load_planner` is what ``pathplan`` calls before its first query (the seconds go to
``timing.t_load``); ``maintplan warmup`` (:mod:`maintplan_cli.warmup`) compiles through
the same tiny query.
"""

from __future__ import annotations

import time

import numpy as np

from maintplan_cli.errors import NoSolution
from maintplan_cli.pathplan.planner import PlanOptions, plan_path
from maintplan_cli.pathplan.world import build_map
from maintplan_cli.robots.load import load_robot


def tiny_map():
    """A 0.6 m box at 2 cm voxels with a wall that has a hole: every planner finds a path."""
    occ = np.zeros((30, 30, 30), bool)
    occ[14:16] = True
    occ[14:16, 11:19, 11:19] = False
    return build_map(occ, [0.0, 0.0, 0.0], 0.02, s_max=0.16, rho_limit=0.02, max_depth=3)


def plan_tiny(name: str) -> None:
    """Plan one query of planner ``name`` on :func:`tiny_map` (loads or compiles its kernels)."""
    try:  # (the point robot's kernel signature is the arms' too: one compilation serves both)
        plan_path(tiny_map(), load_robot("sphere:0.03"), [0.1, 0.3, 0.3], [0.5, 0.3, 0.3],
                  PlanOptions(planner=name, time_limit=5.0), np.random.default_rng(0))
    except NoSolution:
        pass


_LOADED: set[str] = set()


def load_planner(name: str) -> float:
    """Load the kernels of planner ``name`` into this process (from the cache; compiling them
    only where ``maintplan warmup`` has not) by planning one query on a tiny map; returns the
    seconds. A stage calls it before its first query and reports the seconds as ``t_load``,
    so no query's ``t_p`` holds the loading (which can take longer than a short query)."""
    if name in _LOADED:
        return 0.0
    t = time.perf_counter()
    plan_tiny(name)
    _LOADED.add(name)
    return time.perf_counter() - t
