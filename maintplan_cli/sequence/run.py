"""The sequence stage between files: order an MP set (Eq. 8) or solve a TSPLIB instance, write.

``run_sequence(request)`` is what ``maintplan sequence``, ``maintplan run`` and
``maintplan batch`` call.
"""

from __future__ import annotations

import time

import numpy as np

from maintplan_cli.artifacts.beliefs import Beliefs
from maintplan_cli.artifacts.io import display, read_artifact, refs
from maintplan_cli.artifacts.mpset import MPSet
from maintplan_cli.artifacts.scene import read_scene
from maintplan_cli.artifacts.sequence import CostMatrix, Sequence
from maintplan_cli.errors import UsageError
from maintplan_cli.mp_plan.kb import load_kb
from maintplan_cli.runner import SILENT, Log, StageResult, finish
from maintplan_cli.sequence.order import order_primitives, order_tsplib
from maintplan_cli.sequence.request import SequenceRequest
from maintplan_cli.sequence.solve import SOLVERS, warm_up
from maintplan_cli.timelimit import resolve


def parse_start(text: str | None) -> list[float] | None:
    """``x,y,z`` in metres, or None; UsageError for anything else."""
    if text is None:
        return None
    try:
        xyz = [float(v) for v in text.split(",")]
    except ValueError:
        xyz = []
    if len(xyz) != 3 or any(v != v or v in (float("inf"), float("-inf")) for v in xyz):
        raise UsageError(f"--start {text!r}: expected three finite numbers x,y,z in metres")
    return xyz


def run_sequence(req: SequenceRequest, log: Log = SILENT) -> StageResult:
    """Order the primitives for the shortest execution time (travel + tool changes); write the sequence."""
    if req.solver not in SOLVERS:
        raise UsageError(f"--solver {req.solver!r} is not one of {', '.join(SOLVERS)}")
    limit = resolve(req.time_limit, req.no_time_limit)
    if (req.tsplib is None) == (req.mpset is None):
        raise UsageError("give either an MP set or --tsplib FILE (exactly one)")
    out = req.output
    rng = np.random.default_rng(req.seed)
    params = {"solver": req.solver, "time_limit": limit, "seed": req.seed}
    # the solver's kernels are loaded once every input is read and checked (no work on a bad
    # input), before the solver's clock starts (t_load, never inside solve_s or stage_s)
    timing: dict[str, float] = {}
    t0 = time.perf_counter()
    if req.tsplib is not None:
        if req.beliefs or req.costs or req.start or req.kb or req.scene:
            raise UsageError("--beliefs/--costs/--start/--kb/--scene apply to an MP set, not to --tsplib")
        from maintplan_cli.sequence.tsplib import read_tsplib

        read_tsplib(req.tsplib)  # checked first (milliseconds); order_tsplib reads it again to solve
        timing["t_load"] = round(warm_up(req.solver), 4)
        t0 += timing["t_load"]
        data = order_tsplib(req.tsplib, solver=req.solver, time_limit=limit, rng=rng, timing=timing)
        inputs = refs(out, req.tsplib, roles=["tsplib"])
    else:
        xyz = parse_start(req.start)
        placement = None
        if req.scene is not None:
            sc = read_scene(req.scene).data
            placement = sc.assembly.pose if sc.assembly is not None else None
            if xyz is None and sc.home is not None and len(sc.home) == 3:
                xyz = [float(v) for v in sc.home]
        mp = read_artifact(req.mpset, MPSet)
        bel = read_artifact(req.beliefs, Beliefs) if req.beliefs else None
        cm = read_artifact(req.costs, CostMatrix) if req.costs else None
        knowledge = load_kb(req.kb) if req.kb is not None else None
        timing["t_load"] = round(warm_up(req.solver), 4)
        t0 += timing["t_load"]
        data = order_primitives(
            mp.data, beliefs=bel.data if bel else None, costmatrix=cm.data if cm else None, start=xyz,
            speed=req.speed, kb=knowledge, start_tool=req.start_tool, placement=placement, solver=req.solver,
            time_limit=limit, rng=rng, where=display(req.mpset), timing=timing,
            costs_where=display(req.costs) if req.costs else "costs",
        )
        params.update({"speed": req.speed, "start": xyz, "start_tool": req.start_tool})
        inputs = refs(out, req.mpset, req.beliefs, req.costs, req.kb, req.scene,
                      roles=["mpset", "beliefs", "costs", "kb", "scene"])
    elapsed = time.perf_counter() - t0  # reading the inputs, the cost model and the solve
    timing["stage_s"] = round(elapsed, 4)
    art = Sequence(data=data, inputs=inputs, params=params, timing=timing)
    state = "optimal" if data.optimal else f"not proved (lower bound {data.lower_bound})"
    summary = {"output": display(out), "cost": data.cost, "optimal": data.optimal, "lower_bound": data.lower_bound,
               "solver": data.solver, "steps": len(data.order), "time_s": timing.get("solve_s", 0.0)}
    return finish(out, art, summary, fmt=req.fmt, log=log, label="sequence",
                  message=f"{len(data.order)} steps, cost {data.cost:g} ({data.solver}, {state}, "
                          f"search {timing.get('solve_s', 0.0):.2f} s) -> {display(out)}")
