"""The request of the pathplan stage: every option, validated once for the CLI, run config and batch.

Ranges and choices belong on the fields (``Field(gt=0)``, ``Literal[...]``); see :mod:`maintplan_cli.runner`.
This module stays light (pydantic only), so a run config is checked without loading the stage.
"""

from __future__ import annotations

from pathlib import Path
from typing import Optional

from pydantic import Field

from maintplan_cli.runner import StageRequest
from maintplan_cli.timelimit import field_type

TimeLimit = field_type()  # seconds > 0, or None for no limit (maintplan_cli.timelimit)


class PathplanRequest(StageRequest):
    """Options of ``maintplan pathplan`` (paper §III.D.2-3); lengths in m, times in s."""

    positional = ("map",)

    map: Path = Field(description="maintplan.asdmap or .voxelmap, or a reference problem .json/.npy")
    output: Path
    robot: Optional[str] = Field(None, description="sphere:R | ur5 | panda | DH .yaml | .urdf")
    start: Optional[str] = Field(None, description="TCP x,y,z (m) [+ quaternion x,y,z,w] or a joint vector (rad)")
    goal: Optional[str] = None
    queries: Optional[Path] = None
    sequence: Optional[Path] = None
    mpset: Optional[Path] = None
    scene: Optional[Path] = None
    planner: str = Field("birrt", description="greedy | astar | rrt | birrt")
    step: str = Field("adaptive", description="min | max | adaptive | a fixed step in m")
    space: str = Field("cartesian", description="cartesian | joint")
    time_limit: TimeLimit = Field(5.0, description="per query, s; > 0")
    no_time_limit: bool = Field(False, description="search without a time limit (time_limit is ignored)")
    goal_bias: float = Field(0.05, ge=0, le=1, description="RRT goal sampling probability")
    unknown: str = Field("occupied", description="unknown voxels: occupied | free")
    clearance: float = Field(0.0, ge=0.0, description="margin, m: a body is free iff its exact distance to every "
                             "occupied (and, with --unknown occupied, unknown) voxel's box exceeds it")
    tool_length: float = Field(0.0, ge=0, description="tool along the flange z axis, m (arms)")
    part_radius: float = Field(0.0, ge=0, description="held part: a sphere at the TCP, m (arms)")
    pairwise: bool = False
    smooth: bool = True
    png: Optional[Path] = None
    ompl_log: Optional[Path] = Field(None, description="also write OMPL's benchmark log of the queries "
                                     "(ompl_benchmark_statistics turns it into a Planner Arena database)")
    seed: int = 0
    fmt: Optional[str] = None
