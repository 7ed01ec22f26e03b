"""``maintplan.relgraph``: the relation graph G_sdof with each component's disassembly space."""

from __future__ import annotations

from typing import Literal

from pydantic import Field, model_validator

from maintplan_cli.artifacts.arrays import EncodedArray
from maintplan_cli.artifacts.assembly import AssemblyData, Feature
from maintplan_cli.artifacts.common import SDoF, duplicate
from maintplan_cli.artifacts.envelope import Envelope, Strict


class SpaceSummary(Strict):
    n_allowed: int = Field(ge=0, description="number of allowed directions of the direction set")
    mean_direction: list[float] | None = Field(description="unit mean of the allowed directions (None if empty)")
    half_angle: float | None = Field(ge=0, description="cone half-angle about the mean, rad")
    dimension: int = Field(ge=0, le=3, description="rank of the allowed set (0..3)")


class DisassemblySpace(Strict):
    indices: EncodedArray = Field(description="sorted int32 indices into data.directions of allowed directions")
    extreme_rays: list[list[float]] = Field(description="exact unit extreme rays of the allowed cone")
    summary: SpaceSummary


class ComponentDoF(Strict):
    id: str
    sdof: SDoF
    free_axes: list[str] = Field(description="which of +x -x +y -y +z -z lie in the disassembly space")
    rotation_axis: list[float] | None = Field(default=None, description="free rotation axis for fits/rot (unit)")
    rotation_origin: list[float] | None = Field(default=None, description="a point on the rotation axis, m")
    neighbours: list[str] = Field(default_factory=list, description="ids of the components it is connected to")
    space: DisassemblySpace


class Edge(Strict):
    a: str
    b: str
    features: list[Feature]
    sdof: SDoF = Field(description="sdof of a when only this connection holds it")


class VerifyComponent(Strict):
    id: str
    allowed_colliding: int = Field(description="allowed directions along which a short move collides")
    forbidden_free: int = Field(description="forbidden directions along which a short move is free")
    passed: bool
    free_axes: list[str] | None = Field(default=None, description="axes free in the collision sweep")
    n_tested: int | None = Field(default=None, description="directions tested")
    blocked_far: int | None = Field(
        default=None, description="allowed directions free for the short move but blocked further out (absolute DoF)"
    )


class RelGraphData(Strict):
    assembly: AssemblyData = Field(description="the model the graph was computed from (derived for mesh folders)")
    n_samples: int = Field(ge=0, description="Marsaglia samples; the rest of directions are exact candidate rays")
    directions: EncodedArray = Field(description="(n, 3) float64 unit direction set: samples then candidates")
    components: list[ComponentDoF]
    connections: list[Edge]
    verify: list[VerifyComponent] | None = None


    @model_validator(mode="after")
    def _consistent(self) -> RelGraphData:
        shape = self.directions.shape
        if len(shape) != 2 or shape[1] != 3:
            raise ValueError(f"directions: shape {shape} is not (n, 3)")
        if shape[0] < self.n_samples:
            raise ValueError(f"directions: {shape[0]} rows, fewer than n_samples {self.n_samples}")
        ids = [c.id for c in self.assembly.components]
        mine = [c.id for c in self.components]
        dup = duplicate(mine)
        if dup is not None:
            raise ValueError(f"components: {dup!r} listed twice")
        if sorted(mine) != sorted(ids):
            extra = sorted(set(mine) - set(ids)) or sorted(set(ids) - set(mine))
            raise ValueError(f"components: {extra[0]!r} is not in both components and assembly.components "
                             "(one entry per component of the model)")
        known = set(ids)
        for i, c in enumerate(self.components):
            for nb in c.neighbours:
                if nb not in known:
                    raise ValueError(f"components[{i}].neighbours: {nb!r} is not a component")
            idx = c.space.indices
            if len(idx.shape) != 1 or idx.dtype not in ("int32", "int64"):
                raise ValueError(f"components[{i}].space.indices: expected a 1-d integer array")
            arr = idx.to_numpy() if idx.shape[0] else None
            if arr is not None and (arr.min() < 0 or arr.max() >= shape[0]):
                raise ValueError(f"components[{i}].space.indices: an index outside the {shape[0]} directions")
        for i, e in enumerate(self.connections):
            for end in (e.a, e.b):
                if end not in known:
                    raise ValueError(f"connections[{i}]: {end!r} is not a component")
        return self


class RelGraph(Envelope[RelGraphData]):
    kind: Literal["maintplan.relgraph"] = "maintplan.relgraph"
    schema_version: Literal[1] = 1
