"""The request of the compile-dsl stage: every option, validated once for the CLI, run config and batch.

Ranges and choices belong on the fields (``Field(gt=0)``, ``Literal[...]``); see :mod:`maintplan_cli.runner`.
This module stays light (pydantic only), so a run config is checked without loading the stage.
"""

from __future__ import annotations

from pathlib import Path
from typing import Optional

from pydantic import Field

from maintplan_cli.runner import StageRequest


class CompileDslRequest(StageRequest):
    """Options of ``maintplan compile-dsl`` (paper §IV). Exactly one of sequence, check, reformat, run."""

    positional = ("sequence",)

    sequence: Optional[Path] = Field(None, description="maintplan.sequence to compile")
    paths: Optional[Path] = Field(None, description="maintplan.paths: planned legs and primitive motions")
    output: Optional[Path] = Field(None, description="program file to write (.mpl; '-' for stdout)")
    mpset: Optional[Path] = Field(None, description="maintplan.mpset (default: from the sequence's inputs)")
    beliefs: Optional[Path] = Field(None, description="maintplan.beliefs (default: from the sequence's inputs)")
    scene: Optional[Path] = Field(None, description="maintplan.scene (assembly placement, robot base)")
    robot: Optional[str] = Field(None, description="robot spec for the header / the dry run")
    guard: float = Field(0.9, le=1, description="guard by belief(target) >= guard; negative disables it")
    retry: int = Field(0, ge=0, le=10, description="wrap every twist in retry N")
    check: Optional[Path] = Field(None, description="parse and validate this program")
    reformat: Optional[Path] = Field(None, description="rewrite this program in canonical layout")
    run: Optional[Path] = Field(None, description="interpret this program into skill primitives")
    trace: Optional[Path] = Field(None, description="where run/dry_run writes the maintplan.trace")
    dry_run: Optional[Path] = Field(None, description="maintplan.voxelmap to replay every pose and path against")
    skills: Optional[Path] = Field(None, description="skill library YAML (default: the built-in one)")
    fmt: Optional[str] = Field(None, description="json|yaml for the trace")
    seed: int = 0
