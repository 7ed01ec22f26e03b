"""Stage entry points: order an MP set (Eq. 8) or a TSPLIB instance, as ``SequenceData``."""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from maintplan_cli.artifacts.sequence import SearchStats, SequenceData, Step
from maintplan_cli.sequence.costs import DEFAULT_SPEED, build_cost_model, model_problem
from maintplan_cli.sequence.problem import require_feasible
from maintplan_cli.sequence.solve import Solution, solve_sequence


def _stats(sol: Solution) -> SearchStats:
    return SearchStats(expanded=sol.expanded, generated=sol.generated, proved_by=sol.proved_by,
                       kicks=sol.kicks, note=sol.note)


def _timed_solve(problem, solver, time_limit, rng, timing: dict | None) -> Solution:
    """``solve_sequence``, its search time in ``timing["solve_s"]`` and the kernels it loaded on
    the way in ``timing["t_load"]`` (added to what is there: the caller's own warm-up)."""
    t = time.perf_counter()
    sol = solve_sequence(problem, solver, time_limit=time_limit, rng=rng)
    if timing is not None:
        timing["solve_s"] = round(time.perf_counter() - t - sol.load_s, 4)
        timing["t_load"] = round(timing.get("t_load", 0.0) + sol.load_s, 4)
    return sol


def _num(x: float | None) -> float | None:
    if x is None or not np.isfinite(x):
        return None
    return float(round(x, 9))


def order_primitives(
    mpset,
    *,
    beliefs=None,
    costmatrix=None,
    start: list[float] | None = None,
    speed: float = DEFAULT_SPEED,
    kb=None,
    start_tool: str | None = None,
    placement=None,
    solver: str = "auto",
    time_limit: float | None = 10.0,
    rng: np.random.Generator,
    where: str = "mpset",
    costs_where: str = "costs",
    timing: dict | None = None,
) -> SequenceData:
    """The fastest precedence-respecting order of an MP set's primitives (Eq. 8).

    See :func:`costs.build_cost_model` for the inputs and :func:`solve.solve_sequence` for
    ``solver`` and ``time_limit`` (None: no limit); ``timing`` (a dict) receives ``solve_s``
    and ``t_load`` (see :func:`_timed_solve`). Raises ``NoSolution`` when no order avoids the arcs
    without a path, ``InputError`` for precedence cycles, unknown ids and missing tool times.
    """
    model, before = build_cost_model(mpset, beliefs=beliefs, costmatrix=costmatrix, start=start, speed=speed,
                                     kb=kb, start_tool=start_tool, placement=placement, where=where,
                                     costs_where=costs_where)
    m = len(model.ids) - 1
    if m == 0:
        return SequenceData(order=[], cost=0.0, steps=[], solver=solver, optimal=True, lower_bound=0.0,
                            start=start, excluded=model.excluded)
    problem = model_problem(model, before)
    sol = _timed_solve(problem, solver, time_limit, rng, timing)
    require_feasible(problem, sol.path, sol.cost)
    nodes = [int(k) for k in sol.path[1:-1]]
    steps = []
    prev = 0
    kept = set(model.ids[1:])
    tools = [None] + [p.tool for p in mpset.primitives if p.id in kept]
    for k in nodes:
        tr, tc = float(model.travel[prev, k]), float(model.tool[prev, k])
        steps.append(Step(id=model.ids[k], travel=_num(tr), tool_change=_num(tc), cost=_num(tr + tc), tool=tools[k]))
        prev = k
    cost = float(sum(model.travel[a, b] + model.tool[a, b] for a, b in zip([0] + nodes[:-1], nodes)))
    return SequenceData(order=[model.ids[k] for k in nodes], cost=_num(cost), steps=steps, solver=sol.solver,
                        optimal=sol.optimal, lower_bound=_num(sol.lower_bound), stats=_stats(sol),
                        source="mpset", start=start, excluded=model.excluded)


def order_tsplib(
    path: str | Path,
    *,
    solver: str = "auto",
    time_limit: float | None = 10.0,
    rng: np.random.Generator,
    timing: dict | None = None,
) -> SequenceData:
    """Solve a TSPLIB ``.sop`` (path from node 1 to node n) or ``.atsp`` (closed tour) file.

    ``order`` lists TSPLIB's 1-based node numbers: all n nodes from 1 to n for SOP, the tour's
    n nodes from node 1 for ATSP; ``cost`` is the instance's objective (for ATSP with the
    return arc to node 1).
    """
    from maintplan_cli.sequence.tsplib import read_name, read_tsplib

    problem = read_tsplib(path)
    sol = _timed_solve(problem, solver, time_limit, rng, timing)
    require_feasible(problem, sol.path, sol.cost)
    nodes = [int(k) for k in sol.path]
    if problem.kind == "atsp":
        nodes = nodes[:-1]
    c = problem.costs
    steps = []
    for a, b in zip(sol.path[:-1], sol.path[1:]):
        steps.append(Step(id=problem.labels[b], travel=float(c[a, b]), cost=float(c[a, b])))
    return SequenceData(order=[problem.labels[k] for k in nodes], cost=_num(sol.cost), steps=steps,
                        solver=sol.solver, optimal=sol.optimal, lower_bound=_num(sol.lower_bound),
                        stats=_stats(sol), source=problem.kind, instance=read_name(path))
