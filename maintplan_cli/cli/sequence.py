"""``maintplan sequence``: the fastest order of the primitives (Eq. 8), or a TSPLIB instance."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Optional

import typer

from maintplan_cli.cli.common import NoTimeLimitOpt, OutputOpt, stage_command, time_limit_option

SOLVER_HELP = (
    "auto (prove optimal where possible within --time-limit, else best found), dp (bounded bitmask DP), "
    "ls (iterated SOP-3-exchange), nn, dijkstra, astar-nn, astar-mst (the paper's A* family)."
)


def register(app: typer.Typer) -> None:
    @stage_command(app, "sequence", "sequence.run:run_sequence", "sequence.request:SequenceRequest")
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
        time_limit: Annotated[str, time_limit_option(
            "Seconds for the search (kept within 10 %); a search stopped by it returns its best "
            "order with optimal: false.")] = "10",
        no_time_limit: NoTimeLimitOpt = False,
        speed: Annotated[float, typer.Option("--speed", help="Travel speed for the distance estimate, m/s.")] = 0.25,
        start_tool: Annotated[Optional[str], typer.Option("--start-tool", help="Tool mounted at the start (default: none, first change free).")] = None,
    ) -> None:
        """Order the primitives for the shortest execution time (travel + tool changes) under precedences."""
