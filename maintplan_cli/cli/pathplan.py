"""``maintplan pathplan MAP``: collision-free paths (Greedy, A*, RRT, bi-RRT) with ASD stepsizes."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Optional

import typer

from maintplan_cli.cli.common import NoTimeLimitOpt, OutputOpt, stage_command, time_limit_option


def register(app: typer.Typer) -> None:
    @stage_command(app, "pathplan", "pathplan.run:run_pathplan", "pathplan.request:PathplanRequest", rename={"map_": "map"})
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
        planner: Annotated[str, typer.Option("--planner", help="greedy | astar | rrt | birrt (OMPL's RRTConnect, RRT too).")] = "birrt",
        step: Annotated[str, typer.Option("--step", help="min | max | adaptive | a fixed step in m.")] = "adaptive",
        space: Annotated[str, typer.Option("--space", help="cartesian | joint.")] = "cartesian",
        time_limit: Annotated[str, time_limit_option(
            "Per query, s: the search of every planner stops there (exit 3).")] = "5",
        no_time_limit: NoTimeLimitOpt = False,
        goal_bias: Annotated[float, typer.Option("--goal-bias", help="RRT goal sampling probability.")] = 0.05,
        unknown: Annotated[str, typer.Option("--unknown", help="Unknown voxels: occupied | free.")] = "occupied",
        clearance: Annotated[float, typer.Option("--clearance", help="Margin, m (>= 0): a body is free iff its exact "
                             "distance to every occupied voxel's box exceeds it.")] = 0.0,
        tool_length: Annotated[float, typer.Option("--tool-length", help="Tool along the flange z axis, m (arms).")] = 0.0,
        part_radius: Annotated[float, typer.Option("--part-radius", help="Held part: a sphere at the TCP, m (arms).")] = 0.0,
        pairwise: Annotated[bool, typer.Option("--pairwise", help="Plan every pair of approach poses; write a maintplan.costmatrix.")] = False,
        smooth: Annotated[bool, typer.Option("--smooth/--no-smooth", help="Shortcut + Bezier smoothing.")] = True,
        png: Annotated[Optional[Path], typer.Option("--png", help="Also draw the paths among the occupied voxels (three views) into this PNG.")] = None,
        ompl_log: Annotated[Optional[Path], typer.Option("--ompl-log", help="Also write OMPL's benchmark log of "
                            "the queries (one run each; ompl_benchmark_statistics makes a Planner Arena database).")] = None,
    ) -> None:
        """Plan collision-free motions in the voxel map, step adapted by ASD (paper §III.D.2-3)."""
