"""``maintplan.voxelmap``: a probabilistic voxel map PVM (OctoMap's sensor model)."""

from __future__ import annotations

from typing import Literal

from pydantic import Field, model_validator

from maintplan_cli.artifacts.arrays import EncodedArray
from maintplan_cli.artifacts.envelope import Envelope, Strict


class SensorModel(Strict):
    p_hit: float = Field(default=0.7, gt=0.5, lt=1)
    p_miss: float = Field(default=0.4, gt=0, lt=0.5)
    clamp_min: float = Field(default=0.1192, gt=0, lt=1)
    clamp_max: float = Field(default=0.971, gt=0, lt=1)
    occupied: float = Field(default=0.5, gt=0, lt=1, description="occupancy threshold")

    @model_validator(mode="after")
    def _clamp_order(self) -> SensorModel:
        if self.clamp_min >= self.clamp_max:
            raise ValueError(f"clamp_min {self.clamp_min:g} must be below clamp_max {self.clamp_max:g}")
        return self


class VoxelMapData(Strict):
    origin: list[float] = Field(description="world position of voxel [0,0,0]'s lower corner, m")
    resolution: float = Field(gt=0, description="voxel edge, m")
    shape: list[int] = Field(description="[nx, ny, nz], index order x, y, z")
    sensor: SensorModel = Field(default_factory=SensorModel)
    log_odds: EncodedArray = Field(description="(nx, ny, nz) float32 log-odds; NaN-free; unknown = exactly 0 and unseen")
    known: EncodedArray = Field(description="(nx, ny, nz) bool, voxel observed at least once (or from CAD/import)")
    counts: dict[str, int] = Field(default_factory=dict, description="occupied / free / unknown voxel counts")


    @model_validator(mode="after")
    def _consistent(self) -> VoxelMapData:
        if len(self.shape) != 3 or any(n < 1 for n in self.shape):
            raise ValueError(f"shape: {self.shape} is not three voxel counts >= 1")
        if len(self.origin) != 3:
            raise ValueError("origin: expected [x, y, z]")
        for name in ("log_odds", "known"):
            arr = getattr(self, name)
            if list(arr.shape) != list(self.shape):
                raise ValueError(f"{name}: array shape {arr.shape} is not the map's shape {self.shape}")
        if self.log_odds.dtype not in ("float32", "float64"):
            raise ValueError(f"log_odds: dtype {self.log_odds.dtype} (expected float32)")
        if self.known.dtype != "bool":
            raise ValueError(f"known: dtype {self.known.dtype} (expected bool)")
        for k, v in self.counts.items():
            if v < 0:
                raise ValueError(f"counts.{k}: {v} is negative")
        return self


class VoxelMap(Envelope[VoxelMapData]):
    kind: Literal["maintplan.voxelmap"] = "maintplan.voxelmap"
    schema_version: Literal[1] = 1
