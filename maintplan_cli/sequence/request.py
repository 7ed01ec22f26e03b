"""The request of the sequence stage: every option, validated once for the CLI, run config and batch.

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


class SequenceRequest(StageRequest):
    """Options of ``maintplan sequence``: the fastest order of the primitives under precedences."""

    positional = ("mpset",)

    output: Path
    mpset: Optional[Path] = Field(None, description="MP set (maintplan.mpset); or give tsplib")
    beliefs: Optional[Path] = Field(None, description="belief table: exclusions and extra precedences")
    costs: Optional[Path] = Field(None, description="path-cost matrix from pathplan (maintplan.costmatrix)")
    start: Optional[str] = Field(None, description="robot start TCP position x,y,z, m, world frame")
    scene: Optional[Path] = Field(None, description="the assembly's placement in the world and the robot's home")
    kb: Optional[Path] = Field(None, description="knowledge base with a tool_change table")
    tsplib: Optional[Path] = Field(None, description="solve a TSPLIB .sop or .atsp file instead")
    solver: str = Field("auto", description="one of sequence.solve.SOLVERS")
    time_limit: TimeLimit = Field(10.0, gt=0, description="seconds for the search (kept within 10 %); > 0")
    no_time_limit: bool = Field(False, description="search without a time limit (time_limit is ignored)")
    speed: float = Field(0.25, gt=0, description="travel speed for the distance estimate, m/s")
    start_tool: Optional[str] = Field(None, description="tool mounted at the start (default: none)")
    seed: int = 0
    fmt: Optional[str] = None
