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
from maintplan_cli.sequence.bounds import ap_bound
from maintplan_cli.sequence.problem import Problem

SOLVERS = ("auto", "nn", "dijkstra", "astar-nn", "astar-mst", "dp", "ls")
_ASTAR = {"dijkstra": "zero", "astar-nn": "nn", "astar-mst": "mst"}
# Below this many primitives the DP alone is instantaneous (2^12 * 12 states at most).
SMALL = 12
# Time the local search gets before the DP tries to prove its result: a share of the limit,
# at most LS_PER_NODE s per node (small instances reach their optimum in a few ms).
LS_SHARE = 0.15
LS_PER_NODE = 0.004
# auto runs the DP only up to this many nodes: beyond 40 the bounded DP does not finish within
# seconds on the TSPLIB SOP instances, so the time goes to the local search instead.
DP_MAX_AUTO = 40
# Share of the time left that the DP may spend trying to prove (the rest goes back to the LS).
DP_SHARE = 0.8
# Without a time limit (--no-time-limit) the local search stops after this many kicks per node
# (a deterministic budget: about a second at 100 nodes), the DP and A* when they finish.
NO_LIMIT_KICKS = 1000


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
    load_s: float = 0.0  # kernels loaded (or compiled) during the solve: not search time


def solve_sequence(
    problem: Problem,
    solver: str = "auto",
    *,
    time_limit: float | None = 10.0,
    rng: np.random.Generator,
    max_states: int | None = None,
) -> Solution:
    """Solve ``problem`` with ``solver`` (one of :data:`SOLVERS`).

    Parameters
    ----------
    time_limit : float or None
        Seconds for the search: ``auto`` and ``ls`` return their best order when they pass,
        ``dp`` and the A* variants give up (the nearest-neighbour or best order found,
        ``optimal`` False, ``note`` says why). None: no limit (the local search then stops
        after :data:`NO_LIMIT_KICKS` kicks per node; the exact searches at their state limit).
    rng : numpy.random.Generator
        For the local search, from the request's seed (required: no hidden fixed seed); the
        same seed gives the same result unless the clock stops the search after a different
        number of chunks.
    """
    from maintplan_cli.sequence.astar import solve_sequence_astar
    from maintplan_cli.sequence.dp import DEFAULT_MAX_STATES, solve_sequence_dp
    from maintplan_cli.sequence.local_search import solve_sequence_nn

    if solver not in SOLVERS:
        raise UsageError(f"--solver {solver!r} is not one of {', '.join(SOLVERS)}")
    t0 = time.perf_counter()
    if solver == "nn":
        path, cost = solve_sequence_nn(problem)
        return Solution(path, cost, "nn", False, _lb(problem))
    if solver in _ASTAR:
        kw = {} if max_states is None else {"max_states": max_states}
        r = solve_sequence_astar(problem, heuristic=_ASTAR[solver], time_limit=time_limit, **kw)
        if r.path is None:
            return _fallback(problem, solver, r.reason, r.expanded, r.generated)
        return Solution(r.path, r.cost, solver, True, r.cost, r.expanded, r.generated, proved_by=solver)
    if solver == "dp":
        path, _ = solve_sequence_nn(problem)
        r = solve_sequence_dp(problem, incumbent=path, time_limit=time_limit,
                              max_states=max_states or DEFAULT_MAX_STATES)
        return _from_exact(problem, r, "dp", path)
    if solver == "ls":
        load_s = _load_local_search()
        h = _ls(problem, time_limit, rng=rng)
        return Solution(h.path, h.cost, "ls", False, _lb(problem), kicks=h.kicks, load_s=load_s,
                        note=_unproved(time_limit))
    return _auto(problem, time_limit, rng, max_states, t0)


def _ls(problem: Problem, seconds: float | None, **kw):
    """The local search for ``seconds``, or (None) for its kick budget without a time limit."""
    from maintplan_cli.sequence.local_search import solve_sequence_ls

    if seconds is None:
        return solve_sequence_ls(problem, max_kicks=NO_LIMIT_KICKS * problem.n, **kw)
    return solve_sequence_ls(problem, time_limit=seconds, **kw)


def _unproved(time_limit: float | None) -> str:
    if time_limit is None:
        return f"best order found in {NO_LIMIT_KICKS} kicks per node (no time limit); optimality not proved"
    return "best order found in the time limit; optimality not proved"


def _auto(problem: Problem, time_limit: float | None, rng, max_states, t0: float) -> Solution:
    from maintplan_cli.sequence.dp import DEFAULT_MAX_STATES, MAX_NODES, solve_sequence_dp
    from maintplan_cli.sequence.local_search import solve_sequence_nn

    budget = None if time_limit is None else 0.93 * time_limit

    def left() -> float | None:
        return None if budget is None else budget - (time.perf_counter() - t0)

    path, cost = solve_sequence_nn(problem)
    if problem.n - 2 <= SMALL:
        r = solve_sequence_dp(problem, incumbent=path, time_limit=budget)
        if r.optimal:
            return _from_exact(problem, r, "dp", path)
    load_s = _load_local_search()  # the local search's first use in this process: not search time
    t0 += load_s
    lb = None
    use_dp = problem.n <= min(MAX_NODES, DP_MAX_AUTO)
    if not use_dp:  # no DP: the AP bound is the bound to report (and to stop at)
        lb = ap_bound(problem)
    if use_dp:
        ls_time = LS_PER_NODE * problem.n if budget is None else min(LS_SHARE * budget, LS_PER_NODE * problem.n)
    else:
        ls_time = left()
    h = _ls(problem, ls_time, rng=rng, initial=path, target=lb)
    best, best_cost, kicks = h.path, h.cost, h.kicks
    expanded = generated = 0
    if use_dp:
        rest = left()
        cap = max_states or DEFAULT_MAX_STATES
        r = solve_sequence_dp(problem, incumbent=best, time_limit=None if rest is None else DP_SHARE * rest,
                              max_states=cap)
        expanded, generated = r.expanded, r.generated
        if r.optimal and r.path is not None:
            s = _from_exact(problem, r, "auto", best)
            s.kicks = kicks
            s.load_s = load_s
            return s
        lb = r.lower_bound
        rest = left()
        if rest is None or rest > 0.01 * time_limit:
            h = _ls(problem, rest, rng=rng, initial=best, target=lb)
            best, best_cost, kicks = h.path, h.cost, kicks + h.kicks
    if lb is None:
        lb = _lb(problem)
    optimal = lb is not None and best_cost <= lb + 1e-9
    return Solution(best, best_cost, "auto", optimal, lb, expanded, generated, kicks,
                    proved_by="bound" if optimal else None, note="" if optimal else _unproved(time_limit),
                    load_s=load_s)


def _lb(problem: Problem) -> float | None:
    """The assignment bound (scipy, O(n^3) in C), or None for very large instances."""
    return ap_bound(problem) if problem.n <= 3000 else None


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


_LS_LOADED = False


def _probe_problem() -> Problem:
    """A 6-node instance whose solves load (or compile) a solver's kernels."""
    from maintplan_cli.sequence.problem import open_path_problem

    rng = np.random.default_rng(0)
    return open_path_problem(rng.uniform(1, 2, (6, 6)), np.zeros((6, 6), bool), [str(k) for k in range(6)])


def _load_local_search() -> float:
    """Load (or compile) the local-search kernels once per process; returns the seconds spent.

    ``auto`` solves a small instance with NN + DP alone, so a first run on a maintenance job
    (10-20 primitives) does not load or compile the iterated local search (most of a cold run).
    """
    global _LS_LOADED
    if _LS_LOADED:
        return 0.0
    from maintplan_cli.sequence.local_search import solve_sequence_ls, solve_sequence_nn

    t = time.perf_counter()
    p = _probe_problem()
    # a warm-up: the result is discarded, so a fixed seed costs the request nothing
    solve_sequence_ls(p, time_limit=0.01, rng=np.random.default_rng(0), max_kicks=2, initial=solve_sequence_nn(p)[0])
    _LS_LOADED = True
    return time.perf_counter() - t


def warm_up(solver: str = "auto") -> float:
    """Load (or, on a fresh checkout, compile) the numba kernels ``solver`` uses; returns the seconds.

    Called before a timed solve so that ``time_limit`` measures the search, not the one-off
    loading of machine code (about 1 s, 30-60 s when compiling from scratch). Only the kernels
    of the chosen solver are loaded: ``auto`` never runs the A* family, whose compilation alone
    costs a fresh checkout tens of seconds, and loads its local search only when an instance
    is too large for the DP alone (:func:`_load_local_search`, outside its time limit).
    """
    from maintplan_cli.sequence.local_search import solve_sequence_nn

    t = time.perf_counter()
    p = _probe_problem()
    path, _ = solve_sequence_nn(p)
    if solver == "ls":
        _load_local_search()
    if solver in ("auto", "dp"):
        from maintplan_cli.sequence.dp import solve_sequence_dp

        solve_sequence_dp(p, incumbent=path, time_limit=1.0, max_states=10)  # overflows: loads layer_bound too
        solve_sequence_dp(p, incumbent=path)
    if solver in _ASTAR:
        from maintplan_cli.sequence import kernels_astar as K
        from maintplan_cli.sequence.astar import HEURISTICS, solve_sequence_astar
        from maintplan_cli.sequence.dp import pred_masks

        solve_sequence_astar(p, heuristic=_ASTAR[solver])
        # a deadline already past, the clock read at the first expansion: the clock's object-mode
        # block is made ready here too (its first run is slow and would fall inside a first time limit)
        K.astar(p.costs, pred_masks(p), HEURISTICS[_ASTAR[solver]], 64, 1e-9, 1)
    return time.perf_counter() - t
