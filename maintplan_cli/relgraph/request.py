"""The request of the relgraph stage: every option, validated once for the CLI, run config and batch.

Ranges and choices belong on the fields (``Field(gt=0)``, ``Literal[...]``); see :mod:`maintplan_cli.runner`.
This module stays light (pydantic only), so a run config is checked without loading the stage.
"""

from __future__ import annotations

from pathlib import Path
from typing import Optional

from pydantic import Field

from maintplan_cli.runner import StageRequest

# Marsaglia samples at most: 10^6 unit directions are 24 MB per array and minutes of cone tests
MAX_SAMPLES = 1_000_000


class RelgraphRequest(StageRequest):
    """Options of ``maintplan relgraph`` (paper §III.A.1, Algorithm 1)."""

    positional = ("model",)

    model: Path = Field(description="relational model (assembly.yaml/.json) or a folder of part meshes")
    output: Path = Field(description="the maintplan.relgraph to write ('-' for stdout)")
    samples: int = Field(10_000, ge=1, le=MAX_SAMPLES, description="Marsaglia sphere samples n")
    seed: int = 0
    unit: Optional[str] = Field(None, description="mesh-folder unit mm|cm|m where the files state none "
                                "(default: guessed, with a warning)")
    clearance: Optional[float] = Field(None, ge=0, description="mesh folder: radial clearance accepted between coaxial "
                                       "surfaces, m (default: 0.5 % of the median part size)")
    emit_model: Optional[Path] = Field(None, description="mesh folder: also write the derived assembly model")
    verify: bool = False
    plot: Optional[Path] = Field(None, description="folder for one PNG per component")
    fmt: Optional[str] = None
