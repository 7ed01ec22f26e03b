"""``maintplan pathplan MAP``: collision-free paths (Greedy, A*, RRT, bi-RRT) with ASD stepsizes."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Optional

import typer

from maintplan_cli.cli.common import FormatOpt, JsonOpt, OutputOpt, QuietOpt, SeedOpt, emit_summary, info, user_errors


def register(app: typer.Typer) -> None:
    @app.command("pathplan")
    def pathplan_cmd(
        map_: Annotated[Path, typer.Argument(metavar="MAP", help="maintplan.asdmap or .voxelmap, or a reference problem .json/.npy.")],
        output: OutputOpt,
        robot: Annotated[Optional[str], typer.Option("--robot", help="sphere:R | ur5 | panda | DH .yaml | .urdf (default: the scene's, else sphere:0.03).")] = None,
        start: Annotated[Optional[str], typer.Option("--start", help="TCP x,y,z (m) [+ quaternion x,y,z,w] or a joint vector (rad).")] = None,
        goal: Annotated[Optional[str], typer.Option("--goal", help="Like --start.")] = None,
        queries: Annotated[Optional[Path], typer.Option("--queries", help="JSON/YAML list of {name, start, goal}.")] = None,
        sequence: Annotated[Optional[Path], typer.Option("--sequence", help="maintplan.sequence: plan its legs and primitive motions.")] = None,
        mpset: Annotated[Optional[Path], typer.Option("--mpset", help="The sequence's MP set (default: from the sequence's inputs).")] = None,
        scene: Annotated[Optional[Path], typer.Option("--scene", help="maintplan.scene: robot, base, assembly placement, queries.")] = None,
        planner: Annotated[str, typer.Option("--planner", help="greedy | astar | rrt | birrt.")] = "birrt",
        step: Annotated[str, typer.Option("--step", help="min | max | adaptive | a fixed step in m.")] = "adaptive",
        space: Annotated[str, typer.Option("--space", help="cartesian | joint.")] = "cartesian",
        time_limit: Annotated[float, typer.Option("--time-limit", help="Per query, s: the search of every planner stops there (exit 3).")] = 5.0,
        goal_bias: Annotated[float, typer.Option("--goal-bias", help="RRT goal sampling probability.")] = 0.05,
        unknown: Annotated[str, typer.Option("--unknown", help="Unknown voxels: occupied | free.")] = "occupied",
        tool_length: Annotated[float, typer.Option("--tool-length", help="Tool along the flange z axis, m (arms).")] = 0.0,
        part_radius: Annotated[float, typer.Option("--part-radius", help="Held part: a sphere at the TCP, m (arms).")] = 0.0,
        pairwise: Annotated[bool, typer.Option("--pairwise", help="Plan every pair of approach poses; write a maintplan.costmatrix.")] = False,
        smooth: Annotated[bool, typer.Option("--smooth/--no-smooth", help="Shortcut + Bezier smoothing.")] = True,
        png: Annotated[Optional[Path], typer.Option("--png", help="Also draw the paths among the occupied voxels (three views) into this PNG.")] = None,
        seed: SeedOpt = 0,
        fmt: FormatOpt = None,
        quiet: QuietOpt = False,
        json_: JsonOpt = False,
    ) -> None:
        """Plan collision-free motions in the voxel map, step adapted by ASD (paper §III.D.2-3)."""
        with user_errors(quiet):
            from maintplan_cli.cli.common import check_format
            from maintplan_cli.errors import UsageError
            from maintplan_cli.pathplan.run import PathplanRequest, run_pathplan

            check_format(fmt)
            if unknown not in ("occupied", "free"):
                raise UsageError(f"--unknown {unknown}: use occupied or free")
            if (start is None) != (goal is None):
                raise UsageError("--start and --goal go together")
            sources = sum(x is not None for x in (start, queries, sequence))
            if sources > 1:
                raise UsageError("give one query source: --start/--goal, --queries or --sequence")
            if pairwise and png is not None:
                raise UsageError("--png draws planned paths; --pairwise writes a cost matrix (leave one out)")
            if pairwise and mpset is None and sequence is None:
                raise UsageError("--pairwise needs --mpset (or a --sequence whose inputs name it)")
            req = PathplanRequest(map=map_, output=output, robot=robot, start=start, goal=goal, queries=queries,
                                  sequence=sequence, mpset=mpset, scene=scene, planner=planner, step=step,
                                  space=space, time_limit=time_limit, goal_bias=goal_bias, unknown=unknown,
                                  tool_length=tool_length, part_radius=part_radius, pairwise=pairwise,
                                  smooth=smooth, seed=seed, fmt=fmt, png=png)
            summary = run_pathplan(req, progress=info)
            emit_summary(json_, summary, output)
