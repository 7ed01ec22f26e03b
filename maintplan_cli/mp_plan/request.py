"""The request of the mp-plan stage: every option, validated once for the CLI, run config and batch.

Ranges and choices belong on the fields (``Field(gt=0)``, ``Literal[...]``); see :mod:`maintplan_cli.runner`.
This module stays light (pydantic only), so a run config is checked without loading the stage.
"""

from __future__ import annotations

from pathlib import Path
from typing import Optional

from pydantic import Field

from maintplan_cli.runner import StageRequest


class MpPlanRequest(StageRequest):
    """Options of ``maintplan mp-plan`` (paper §III.A.1, Eq. 2-5, Table I)."""

    positional = ("relgraph",)

    relgraph: Path = Field(description="relation graph (maintplan.relgraph)")
    target: str = Field(description="C_da: id of the component to free")
    output: Path = Field(Path("-"), description="output file (.json/.yaml/.txt; '-' for stdout)")
    kb: Optional[Path] = Field(None, description="knowledge base (maintplan.kb YAML); default: the packaged one")
    assembly: Optional[Path] = Field(None, description="the assembly model the relation graph must come from")
    base: Optional[str] = Field(None, description="component held fixed (default: the KB's anchor types)")
    reassemble: bool = False
    fcl: bool = Field(True, description="sweep chosen directions against the meshes with python-fcl")
    seed: int = Field(0, description="recorded; the planner is deterministic")
    fmt: Optional[str] = Field(None, description="json|yaml|text (default: from the output's extension; json on stdout)")
