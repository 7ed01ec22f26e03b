"""``maintplan.asdmap``: the adaptive space division of a voxel map (Algorithm 2)."""

from __future__ import annotations

from typing import Literal

from pydantic import Field, model_validator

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
    s_min: float = Field(gt=0, description="s_max * 0.5^max_depth")
    leaves: list[Leaf] = Field(description="depth-first (preorder), children by (x, y, z) halves with x slowest")
    origin: list[float] | None = Field(default=None, description="the voxel map's origin, m (so the lookup needs no map)")
    resolution: float | None = Field(default=None, gt=0, description="the voxel map's voxel edge, m")
    shape: list[int] | None = Field(default=None, description="the voxel map's [nx, ny, nz]")
    leaves_per_depth: list[int] = Field(default_factory=list, description="number of leaves of depth 0, 1, ...")


    @model_validator(mode="after")
    def _consistent(self) -> ASDMapData:
        p = self.params
        if abs(self.s_min - p.s_max * 0.5 ** p.max_depth) > 1e-9 * p.s_max:
            raise ValueError(f"s_min: {self.s_min} is not s_max * 0.5^max_depth = {p.s_max * 0.5 ** p.max_depth}")
        if not self.leaves:
            raise ValueError("leaves: empty (the division has at least its root)")
        if self.shape is not None and (len(self.shape) != 3 or any(n < 1 for n in self.shape)):
            raise ValueError(f"shape: {self.shape} is not three voxel counts >= 1")
        if self.origin is not None and len(self.origin) != 3:
            raise ValueError("origin: expected [x, y, z]")
        total = 0
        for i, lf in enumerate(self.leaves):
            if len(lf.index_min) != 3 or len(lf.index_max) != 3 or len(lf.min) != 3 or len(lf.max) != 3:
                raise ValueError(f"leaves[{i}]: index_min, index_max, min and max need 3 numbers each")
            if any(a >= b for a, b in zip(lf.index_min, lf.index_max)) or any(a < 0 for a in lf.index_min):
                raise ValueError(f"leaves[{i}]: index_min {lf.index_min} .. index_max {lf.index_max} is empty")
            if self.shape is not None and any(b > n for b, n in zip(lf.index_max, self.shape)):
                raise ValueError(f"leaves[{i}]: index_max {lf.index_max} is outside the map's shape {self.shape}")
            if any(a >= b for a, b in zip(lf.min, lf.max)):
                raise ValueError(f"leaves[{i}]: min {lf.min} .. max {lf.max} is empty")
            if lf.depth > p.max_depth:
                raise ValueError(f"leaves[{i}]: depth {lf.depth} exceeds max_depth {p.max_depth}")
            total += (lf.index_max[0] - lf.index_min[0]) * (lf.index_max[1] - lf.index_min[1]) * (
                lf.index_max[2] - lf.index_min[2])
        if self.shape is not None and total != self.shape[0] * self.shape[1] * self.shape[2]:
            raise ValueError(f"leaves: cover {total} voxels, the map has {self.shape[0] * self.shape[1] * self.shape[2]} "
                             "(a leaf is missing or listed twice)")
        if self.leaves_per_depth and sum(self.leaves_per_depth) != len(self.leaves):
            raise ValueError(f"leaves_per_depth: sums to {sum(self.leaves_per_depth)}, not {len(self.leaves)} leaves")
        return self


class ASDMap(Envelope[ASDMapData]):
    kind: Literal["maintplan.asdmap"] = "maintplan.asdmap"
    schema_version: Literal[1] = 1
