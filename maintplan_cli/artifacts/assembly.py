"""``maintplan.assembly``: the relational assembly model RM (paper §III.A).

Components (vertices) and connections (one per pair in contact). A connection's
features are written for component ``a``: the feature vector ``f = [o e]`` has its
normal/axis ``e`` pointing away from the partner ``b`` (the direction ``a`` may leave
in). For ``b`` the analysis uses ``-e``.
"""

from __future__ import annotations

import math
from typing import Literal

from pydantic import Field, field_validator, model_validator

from maintplan_cli.artifacts.common import Pose
from maintplan_cli.artifacts.envelope import Envelope, Strict

SSR = Literal["concentric", "congruent", "screwed"]
FG = Literal["plane", "line", "point", "circle"]


class Feature(Strict):
    ssr: SSR = Field(description="symbolic spatial relation")
    fg: FG = Field(description="feature geometry")
    origin: list[float] = Field(description="o: [x, y, z] in the assembly frame, m")
    axis: list[float] = Field(description="e: normal or axis, pointing away from the partner (for component a)")
    radius: float | None = Field(default=None, ge=0, description="circle/cylinder radius, m")
    extent: float | None = Field(default=None, ge=0, description="length of a line/cylinder or size of a plane, m")
    blind: bool = Field(default=False, description="the hole or shoulder stops one way: only +e is free")
    thread: str | None = Field(default=None, description="thread designation for screwed features, e.g. M4")
    clearance: float | None = Field(default=None, ge=0, description="radial clearance of a concentric fit "
                                    "(a screw in its clearance hole), m")

    @field_validator("origin", "axis")
    @classmethod
    def _three(cls, v: list[float]) -> list[float]:
        if len(v) != 3:
            raise ValueError("expected [x, y, z]")
        return v

    @field_validator("origin", "axis")
    @classmethod
    def _finite(cls, v: list[float]) -> list[float]:
        if not all(math.isfinite(c) for c in v):
            raise ValueError("non-finite coordinate (write finite numbers)")
        return v

    @field_validator("axis")
    @classmethod
    def _nonzero(cls, v: list[float]) -> list[float]:
        if sum(c * c for c in v) < 1e-24:
            raise ValueError("axis is a zero vector (give the feature's normal or axis)")
        return v


class Component(Strict):
    id: str = Field(min_length=1)
    type: str = Field(default="part", description="screw, block, airhose, connector, valve, base, ...")
    attributes: dict[str, str | int | float | bool] = Field(default_factory=dict)
    mesh: str | None = Field(default=None, description="mesh file, relative to the model file")
    pose: Pose | None = Field(default=None, description="pose of the mesh in the assembly frame")


class Connection(Strict):
    a: str
    b: str
    features: list[Feature] = Field(min_length=1)


class AssemblyData(Strict):
    name: str = "assembly"
    unit_to_m: float = Field(default=1.0, gt=0, description="factor applied to mesh coordinates at import")
    components: list[Component] = Field(min_length=1)
    connections: list[Connection] = Field(default_factory=list)

    @model_validator(mode="after")
    def _references(self) -> AssemblyData:
        ids = [c.id for c in self.components]
        seen = set()
        for i, cid in enumerate(ids):
            if cid in seen:
                raise ValueError(f"components[{i}].id: duplicate id {cid!r}")
            seen.add(cid)
        for i, con in enumerate(self.connections):
            for end in ("a", "b"):
                name = getattr(con, end)
                if name not in seen:
                    raise ValueError(f"connections[{i}].{end}: component {name!r} is not in components")
            if con.a == con.b:
                raise ValueError(f"connections[{i}]: a and b are the same component {con.a!r}")
        return self


class Assembly(Envelope[AssemblyData]):
    kind: Literal["maintplan.assembly"] = "maintplan.assembly"
    schema_version: Literal[1] = 1
