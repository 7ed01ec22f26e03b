"""Named constants that compiled kernels and their Python drivers share.

numba compiles module-level integers into a kernel as constants, so these live in one module
of the kernel registry (:data:`maintplan_cli.jit.KERNELS`): a change here moves every kernel
to a fresh cache, and no kernel keeps an old value.
"""

from __future__ import annotations

# ---------------------------------------------------------------- robot modes (robot models, planners)
POINT, JOINT, CARTESIAN = 0, 1, 2
MODES = {"point": POINT, "joint": JOINT, "cartesian": CARTESIAN}

# ---------------------------------------------------------------- why a search stopped
STOP_FOUND = 0  # a solution (for an exact search: an optimal one)
STOP_EXHAUSTED = 1  # nothing left to expand: no solution exists in the searched space
STOP_EXPANSIONS = 2  # the expansion limit was reached
STOP_TIME = 3  # the time limit was reached
STOP_STATES = 4  # the state table or the open list is full (the state limit)
STOP_INFEASIBLE = 5  # no order satisfies the precedences

STOP_WORDS = {
    STOP_FOUND: "found",
    STOP_EXHAUSTED: "exhausted",
    STOP_EXPANSIONS: "expansion limit",
    STOP_TIME: "time limit",
    STOP_STATES: "state limit",
    STOP_INFEASIBLE: "infeasible",
}
