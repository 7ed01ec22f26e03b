"""``maintplan sequence``: the fastest order of the primitives (Eq. 8), or a TSPLIB instance."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Optional

import typer

from maintplan_cli.cli.common import (
    FormatOpt,
    JsonOpt,
    OutputOpt,
    QuietOpt,
    SeedOpt,
    check_format,
    emit_summary,
    info,
    user_errors,
)

SOLVER_HELP = (
    "auto (prove optimal where possible within --time-limit, else best found), dp (bounded bitmask DP), "
    "ls (iterated SOP-3-exchange), nn, dijkstra, astar-nn, astar-mst (the paper's A* family)."
)


def _parse_start(text: str | None):
    from maintplan_cli.errors import UsageError

    if text is None:
        return None
    try:
        xyz = [float(v) for v in text.split(",")]
    except ValueError:
        xyz = []
    if len(xyz) != 3 or any(v != v or v in (float("inf"), float("-inf")) for v in xyz):
        raise UsageError(f"--start {text!r}: expected three finite numbers x,y,z in metres")
    return xyz


def register(app: typer.Typer) -> None:
    @app.command("sequence")
    def sequence_cmd(
        output: OutputOpt,
        mpset: Annotated[Optional[Path], typer.Argument(help="MP set (maintplan.mpset).", show_default=False)] = None,
        beliefs: Annotated[Optional[Path], typer.Option("--beliefs", help="Belief table: exclusions and extra precedences.")] = None,
        costs: Annotated[Optional[Path], typer.Option("--costs", help="Path-cost matrix from pathplan (maintplan.costmatrix).")] = None,
        start: Annotated[Optional[str], typer.Option("--start", help="Robot start TCP position x,y,z (m, world frame; default: the scene's home).")] = None,
        scene: Annotated[Optional[Path], typer.Option("--scene", help="Scene: the assembly's placement in the world and the robot's home.")] = None,
        kb: Annotated[Optional[Path], typer.Option("--kb", help="Knowledge base with a tool_change table (default: the MP set's table).")] = None,
        tsplib: Annotated[Optional[Path], typer.Option("--tsplib", help="Solve a TSPLIB .sop or .atsp file instead.")] = None,
        solver: Annotated[str, typer.Option("--solver", help=SOLVER_HELP)] = "auto",
        time_limit: Annotated[float, typer.Option("--time-limit", help="Seconds (kept within 10 %).")] = 10.0,
        speed: Annotated[float, typer.Option("--speed", help="Travel speed for the distance estimate, m/s.")] = 0.25,
        start_tool: Annotated[Optional[str], typer.Option("--start-tool", help="Tool mounted at the start (default: none, first change free).")] = None,
        seed: SeedOpt = 0,
        fmt: FormatOpt = None,
        quiet: QuietOpt = False,
        json_: JsonOpt = False,
    ) -> None:
        """Order the primitives for the shortest execution time (travel + tool changes) under precedences."""
        with user_errors(quiet):
            import time

            import numpy as np

            from maintplan_cli.artifacts.io import display, read_artifact, refs, write_artifact
            from maintplan_cli.artifacts.sequence import Sequence
            from maintplan_cli.errors import UsageError
            from maintplan_cli.sequence.solve import SOLVERS

            check_format(fmt)
            if solver not in SOLVERS:
                raise UsageError(f"--solver {solver!r} is not one of {', '.join(SOLVERS)}")
            if not time_limit > 0:
                raise UsageError(f"--time-limit {time_limit:g} must be positive (seconds)")
            if (tsplib is None) == (mpset is None):
                raise UsageError("give either an MP set or --tsplib FILE (exactly one)")
            out = output
            rng = np.random.default_rng(seed)
            params = {"solver": solver, "time_limit": time_limit, "seed": seed}
            from maintplan_cli.sequence.solve import warm_up

            load_s = warm_up(solver)  # machine code loaded before the clock starts
            t0 = time.perf_counter()
            if tsplib is not None:
                if beliefs or costs or start or kb or scene:
                    raise UsageError("--beliefs/--costs/--start/--kb/--scene apply to an MP set, not to --tsplib")
                from maintplan_cli.sequence.order import order_tsplib

                data = order_tsplib(tsplib, solver=solver, time_limit=time_limit, rng=rng)
                inputs = refs(out, tsplib, roles=["tsplib"])
            else:
                from maintplan_cli.artifacts.beliefs import Beliefs
                from maintplan_cli.artifacts.mpset import MPSet
                from maintplan_cli.artifacts.sequence import CostMatrix
                from maintplan_cli.sequence.order import order_primitives

                xyz = _parse_start(start)
                placement = None
                if scene is not None:
                    from maintplan_cli.artifacts.scene import Scene

                    sc = read_artifact(scene, Scene).data
                    placement = sc.assembly.pose if sc.assembly is not None else None
                    if xyz is None and sc.home is not None and len(sc.home) == 3:
                        xyz = [float(v) for v in sc.home]
                mp = read_artifact(mpset, MPSet)
                bel = read_artifact(beliefs, Beliefs) if beliefs else None
                cm = read_artifact(costs, CostMatrix) if costs else None
                knowledge = None
                if kb is not None:
                    from maintplan_cli.mp_plan.kb import load_kb

                    knowledge = load_kb(kb)
                data = order_primitives(
                    mp.data, beliefs=bel.data if bel else None, costmatrix=cm.data if cm else None, start=xyz,
                    speed=speed, kb=knowledge, start_tool=start_tool, placement=placement, solver=solver,
                    time_limit=time_limit,
                    rng=rng, where=display(mpset), costs_where=display(costs) if costs else "costs",
                )
                params.update({"speed": speed, "start": xyz, "start_tool": start_tool})
                inputs = refs(out, mpset, beliefs, costs, kb, scene, roles=["mpset", "beliefs", "costs", "kb", "scene"])
            elapsed = time.perf_counter() - t0
            art = Sequence(data=data, inputs=inputs, params=params, timing={"solve_s": round(elapsed, 4), "kernels_load_s": round(load_s, 4)})
            write_artifact(out, art, fmt=fmt)
            state = "optimal" if data.optimal else f"not proved (lower bound {data.lower_bound})"
            info(f"[green]sequence[/] {len(data.order)} steps, cost {data.cost:g} ({data.solver}, {state}, "
                 f"{elapsed:.2f} s) -> {display(out)}")
            emit_summary(json_, {"output": display(out), "cost": data.cost, "optimal": data.optimal,
                                 "lower_bound": data.lower_bound, "solver": data.solver, "steps": len(data.order),
                                 "time_s": round(elapsed, 4)}, output)
