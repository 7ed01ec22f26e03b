"""``maintplan.asdmap``: the adaptive space division of a voxel map (Algorithm 2)."""

from __future__ import annotations

from typing import Literal

from pydantic import Field

from maintplan_cli.artifacts.envelope import Envelope, Strict


class Leaf(Strict):
    index_min: list[int] = Field(description="voxel index of the lower corner (inclusive)")
    index_max: list[int] = Field(description="voxel index of the upper corner (exclusive)")
    min: list[float] = Field(description="m")
    max: list[float] = Field(description="m")
    depth: int = Field(ge=0)
    occupancy: float = Field(ge=0, le=1, description="rho(R)")
    step: float = Field(gt=0, description="exploration stepsize s_d, m")


class ASDParams(Strict):
    s_max: float = Field(gt=0)
    rho_limit: float = Field(ge=0, le=1)
    max_depth: int = Field(ge=0)
    unknown: Literal["occupied", "free"] = "occupied"


class ASDMapData(Strict):
    voxelmap: str = Field(description="the voxel map divided, path relative to this artifact (its sha256 is in inputs)")
    rho_global: float = Field(ge=0, le=1, description="Eq. (11)")
    params: ASDParams
    s_min: float = Field(description="s_max * 0.5^max_depth")
    leaves: list[Leaf] = Field(description="depth-first (preorder), children by (x, y, z) halves with x slowest")
    origin: list[float] | None = Field(default=None, description="the voxel map's origin, m (so the lookup needs no map)")
    resolution: float | None = Field(default=None, gt=0, description="the voxel map's voxel edge, m")
    shape: list[int] | None = Field(default=None, description="the voxel map's [nx, ny, nz]")
    leaves_per_depth: list[int] = Field(default_factory=list, description="number of leaves of depth 0, 1, ...")


class ASDMap(Envelope[ASDMapData]):
    kind: Literal["maintplan.asdmap"] = "maintplan.asdmap"
    schema_version: Literal[1] = 1
