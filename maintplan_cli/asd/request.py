"""The request of the asd stage: every option, validated once for the CLI, run config and batch.

Ranges and choices belong on the fields (``Field(gt=0)``, ``Literal[...]``); see :mod:`maintplan_cli.runner`.
This module stays light (pydantic only), so a run config is checked without loading the stage.
"""

from __future__ import annotations

from pathlib import Path
from typing import Optional

from pydantic import Field

from maintplan_cli.runner import StageRequest

# the deepest division asked for: 2^12 cells per axis is already finer than any map's voxels
# (a 4096^3 map exceeds the artifacts' array limit); deeper only loops over empty halvings
MAX_DEPTH = 12


class AsdRequest(StageRequest):
    """Options of ``maintplan asd``: stepsizes s_d = s_max * 0.5^d per octree leaf (m)."""

    positional = ("voxelmap",)

    voxelmap: Path = Field(description="a maintplan.voxelmap artifact")
    output: Path
    s_max: Optional[float] = Field(None, gt=0, le=1e4, description="stepsize of the root, m (default: 2 voxels * 2^max_depth, "
                                   "at most half the map)")
    rho_limit: Optional[float] = Field(None, ge=0, le=1, description="divide cells with occupancy above this, in [0, 1] "
                                       "(default: half the global occupancy, within 0.005..0.25)")
    max_depth: int = Field(3, ge=0, le=MAX_DEPTH, description="deepest tree level (paper: 3)")
    unknown: str = Field("occupied", description="occupied|free: how unknown voxels count")
    plot: Optional[Path] = Field(None, description="folder for PNG slices (Fig. 7-8)")
    seed: int = 0
    fmt: Optional[str] = None
