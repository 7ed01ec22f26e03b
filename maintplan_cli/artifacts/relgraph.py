"""``maintplan.relgraph``: the relation graph G_sdof with each component's disassembly space."""

from __future__ import annotations

from typing import Literal

from pydantic import Field

from maintplan_cli.artifacts.arrays import EncodedArray
from maintplan_cli.artifacts.assembly import AssemblyData, Feature
from maintplan_cli.artifacts.common import SDoF
from maintplan_cli.artifacts.envelope import Envelope, Strict


class SpaceSummary(Strict):
    n_allowed: int = Field(description="number of allowed directions of the direction set")
    mean_direction: list[float] | None = Field(description="unit mean of the allowed directions (None if empty)")
    half_angle: float | None = Field(description="cone half-angle about the mean, rad")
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
    n_samples: int = Field(description="Marsaglia samples; the rest of directions are exact candidate rays")
    directions: EncodedArray = Field(description="(n, 3) float64 unit direction set: samples then candidates")
    components: list[ComponentDoF]
    connections: list[Edge]
    verify: list[VerifyComponent] | None = None


class RelGraph(Envelope[RelGraphData]):
    kind: Literal["maintplan.relgraph"] = "maintplan.relgraph"
    schema_version: Literal[1] = 1
