"""One entry for every solver, and ``auto``: prove optimality where it can, else the best found.

``auto`` within a time limit T (kept: it returns within about 5 % of T):

1. nearest neighbour, then the iterated local search for a share of T (an upper bound);
2. the bounded DP with that incumbent (at most 63 nodes), which either proves the incumbent
   optimal, finds the optimum, or gives up on its state limit or the clock;
3. if not proved, the local search goes on from the best path for the rest of T, stopping
   early if it reaches the lower bound.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from maintplan_cli.errors import UsageError
from maintplan_cli.sequence.problem import Problem

SOLVERS = ("auto", "nn", "dijkstra", "astar-nn", "astar-mst", "dp", "ls")
_ASTAR = {"dijkstra": "zero", "astar-nn": "nn", "astar-mst": "mst"}
# Below this many primitives the DP alone is instantaneous (2^12 * 12 states at most).
SMALL = 12
# Share of the time limit the local search gets before the DP tries to prove its result.
LS_SHARE = 0.15
# States per layer the DP may keep per second of budget (measured: ~1-3 M states/s on 2 cores).
DP_STATES_PER_S = 1_000_000


@dataclass
class Solution:
    """A solved sequencing problem (node indices of the canonical :class:`Problem`)."""

    path: np.ndarray
    cost: float
    solver: str
    optimal: bool
    lower_bound: float | None
    expanded: int = 0
    generated: int = 0
    kicks: int = 0
    proved_by: str | None = None
    note: str = ""


def solve_sequence(
    problem: Problem,
    solver: str = "auto",
    *,
    time_limit: float = 10.0,
    rng: np.random.Generator | None = None,
    max_states: int | None = None,
) -> Solution:
    """Solve ``problem`` with ``solver`` (one of :data:`SOLVERS`).

    Parameters
    ----------
    time_limit : float
        Seconds for ``auto`` and ``ls``; ``dp`` gives up after it. The A* variants and NN
        have no limit but a state limit (``max_states``).
    rng : numpy.random.Generator
        For the local search; the same seed gives the same result unless the clock stops
        the search after a different number of chunks.
    """
    from maintplan_cli.sequence.astar import solve_sequence_astar
    from maintplan_cli.sequence.dp import DEFAULT_MAX_STATES, root_bound, solve_sequence_dp
    from maintplan_cli.sequence.local_search import solve_sequence_ls, solve_sequence_nn

    if solver not in SOLVERS:
        raise UsageError(f"--solver {solver!r} is not one of {', '.join(SOLVERS)}")
    rng = rng or np.random.default_rng(0)
    t0 = time.perf_counter()
    if solver == "nn":
        path, cost = solve_sequence_nn(problem)
        return Solution(path, cost, "nn", False, _lb(problem, root_bound))
    if solver in _ASTAR:
        kw = {} if max_states is None else {"max_states": max_states}
        r = solve_sequence_astar(problem, heuristic=_ASTAR[solver], **kw)
        if r.path is None:
            return _fallback(problem, solver, r.reason, r.expanded, r.generated)
        return Solution(r.path, r.cost, solver, True, r.cost, r.expanded, r.generated, proved_by=solver)
    if solver == "dp":
        path, _ = solve_sequence_nn(problem)
        r = solve_sequence_dp(problem, incumbent=path, time_limit=time_limit,
                              max_states=max_states or DEFAULT_MAX_STATES)
        return _from_exact(problem, r, "dp", path)
    if solver == "ls":
        h = solve_sequence_ls(problem, time_limit=time_limit, rng=rng)
        return Solution(h.path, h.cost, "ls", False, _lb(problem, root_bound), kicks=h.kicks)
    return _auto(problem, time_limit, rng, max_states, t0)


def _auto(problem: Problem, time_limit: float, rng, max_states, t0: float) -> Solution:
    from maintplan_cli.sequence.dp import DEFAULT_MAX_STATES, MAX_NODES, solve_sequence_dp
    from maintplan_cli.sequence.local_search import solve_sequence_ls, solve_sequence_nn

    budget = 0.95 * time_limit
    path, cost = solve_sequence_nn(problem)
    if problem.n - 2 <= SMALL:
        r = solve_sequence_dp(problem, incumbent=path, time_limit=budget)
        if r.optimal:
            return _from_exact(problem, r, "dp", path)
    h = solve_sequence_ls(problem, time_limit=LS_SHARE * budget, rng=rng, initial=path)
    best, best_cost, kicks = h.path, h.cost, h.kicks
    lb = None
    expanded = generated = 0
    if problem.n <= MAX_NODES:
        left = budget - (time.perf_counter() - t0)
        cap = max_states or int(min(DEFAULT_MAX_STATES, max(10_000, DP_STATES_PER_S * left)))
        r = solve_sequence_dp(problem, incumbent=best, time_limit=0.7 * left, max_states=cap)
        expanded, generated = r.expanded, r.generated
        if r.optimal and r.path is not None:
            s = _from_exact(problem, r, "auto", best)
            s.kicks = kicks
            return s
        lb = r.lower_bound
    left = budget - (time.perf_counter() - t0)
    if left > 0.01 * time_limit:
        h = solve_sequence_ls(problem, time_limit=left, rng=rng, initial=best, target=lb)
        best, best_cost, kicks = h.path, h.cost, kicks + h.kicks
    if lb is None:
        from maintplan_cli.sequence.dp import root_bound

        lb = _lb(problem, root_bound)
    optimal = lb is not None and best_cost <= lb + 1e-9
    return Solution(best, best_cost, "auto", optimal, lb, expanded, generated, kicks,
                    proved_by="bound" if optimal else None,
                    note="" if optimal else "best order found in the time limit; optimality not proved")


def _lb(problem: Problem, root_bound) -> float | None:
    return float(root_bound(problem)) if problem.n <= 1500 else None


def _from_exact(problem: Problem, r, solver: str, fallback_path) -> Solution:
    if r.path is None:
        if r.reason == "infeasible":
            return Solution(fallback_path, problem.path_cost(fallback_path), solver, False, None,
                            r.expanded, r.generated, note="infeasible")
        return Solution(fallback_path, problem.path_cost(fallback_path), solver, False, r.lower_bound,
                        r.expanded, r.generated, note=r.reason)
    return Solution(r.path, r.cost, solver, r.optimal, r.lower_bound, r.expanded, r.generated,
                    proved_by="dp" if r.optimal else None, note="" if r.optimal else r.reason)


def _fallback(problem: Problem, solver: str, reason: str, expanded: int, generated: int) -> Solution:
    from maintplan_cli.sequence.local_search import solve_sequence_nn

    path, cost = solve_sequence_nn(problem)
    return Solution(path, cost, solver, False, None, expanded, generated,
                    note=f"{solver} stopped ({reason}); nearest-neighbour order returned")
