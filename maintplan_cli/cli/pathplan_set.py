"""``maintplan pathplan-set PROBLEMS``: a problem set (MoveIt scenes + requests) planned in one call."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Optional

import typer

from maintplan_cli.cli.common import (
    FormatOpt,
    JsonOpt,
    NoTimeLimitOpt,
    OutputOpt,
    QuietOpt,
    SeedOpt,
    emit_summary,
    info,
    time_limit_option,
    user_errors,
)


def register(app: typer.Typer) -> None:
    @app.command("pathplan-set")
    def pathplan_set_cmd(
        problems: Annotated[Path, typer.Argument(metavar="PROBLEMS", help="A MoveIt requestNNNN.yaml (its sceneNNNN.yaml beside it) or a folder of such pairs, searched recursively (MotionBenchMaker's layout).")],
        output: OutputOpt,
        robot: Annotated[str, typer.Option("--robot", help="mbm:panda (MotionBenchMaker's Panda, fetched once with pip) | a spherized or ordinary .urdf | ur5 | panda.")] = "mbm:panda",
        srdf: Annotated[Optional[Path], typer.Option("--srdf", help="The URDF's SRDF: its disabled collision pairs are not checked.")] = None,
        time_limit: Annotated[str, time_limit_option(
            "Per problem, s: a problem not solved by then is a failure with its reason.")] = "5",
        no_time_limit: NoTimeLimitOpt = False,
        range_: Annotated[float, typer.Option("--range", help="RRT-Connect step, rad of joint motion (Euclidean).")] = 1.0,
        map_: Annotated[Optional[Path], typer.Option("--map", help="A voxel map (maintplan.asdmap / .voxelmap): its occupied voxels are obstacles in every problem too (camera data).")] = None,
        clearance: Annotated[float, typer.Option("--clearance", help="Margin every robot sphere keeps from the obstacles, m.")] = 0.0,
        only: Annotated[Optional[str], typer.Option("--only", help="Comma-separated name parts: plan only the problems whose name contains one (e.g. cage,box).")] = None,
        limit: Annotated[Optional[int], typer.Option("--limit", help="Plan at most this many problems (in name order).")] = None,
        smooth: Annotated[bool, typer.Option("--smooth/--no-smooth", help="Shortcut the paths.")] = True,
        seed: SeedOpt = 0,
        fmt: FormatOpt = None,
        quiet: QuietOpt = False,
        json_: JsonOpt = False,
    ) -> None:
        """Plan every problem of a set, each against its own scene's obstacles (exact primitives), into one paths artifact."""
        with user_errors(quiet):
            import math

            from maintplan_cli.cli.common import check_format
            from maintplan_cli.errors import UsageError
            from maintplan_cli.pathplan.problemset import ProblemSetRequest, run_problemset
            from maintplan_cli.timelimit import resolve

            check_format(fmt)
            seconds = resolve(time_limit, no_time_limit)
            if limit is not None and limit < 1:
                raise UsageError(f"--limit {limit}: give at least 1")
            names = [s.strip() for s in only.split(",") if s.strip()] if only else []
            req = ProblemSetRequest(problems=problems, output=output, robot=robot, srdf=srdf,
                                    time_limit=math.inf if seconds is None else seconds,
                                    range=range_, clearance=clearance, smooth=smooth, seed=seed, limit=limit,
                                    map=map_, fmt=fmt, names=names)
            summary = run_problemset(req, progress=info)
            emit_summary(json_, summary, output)
