"""``maintplan.mpset``: the set of manipulation primitives that frees the target (Eq. 2-5)."""

from __future__ import annotations

from typing import Literal

from pydantic import Field, model_validator

from maintplan_cli.artifacts.common import Op, SDoF, duplicate, find_cycle
from maintplan_cli.artifacts.envelope import Envelope, Strict
from maintplan_cli.artifacts.kb import ToolSpec


class SymbolicPose(Strict):
    """p_i -> p_{i+1} in the reference frame (the assembly frame)."""

    approach: list[float] = Field(description="approach position p_i, [x, y, z] m, assembly frame")
    direction: list[float] = Field(description="unit direction of the motion (for twist: the screw axis)")
    distance: float = Field(ge=0, description="travel along direction until clear plus a margin, m (twist: axial)")
    target: list[float] = Field(description="p_{i+1} = approach + distance * direction")
    rotation: float | None = Field(default=None, description="twist: total rotation about direction, rad")

    @model_validator(mode="after")
    def _vectors(self) -> SymbolicPose:
        for name in ("approach", "direction", "target"):
            if len(getattr(self, name)) != 3:
                raise ValueError(f"{name}: expected [x, y, z]")
        if sum(c * c for c in self.direction) < 1e-12:
            raise ValueError("direction: a zero vector (give the unit direction of the motion)")
        return self


class Primitive(Strict):
    id: str = Field(description="op:component, e.g. twist:screw_1")
    op: Op
    component: str
    tool: str
    pre: SDoF = Field(description="sdof of the component before the primitive")
    post: SDoF = Field(description="sdof after it")
    frame: str = Field(default="assembly", description="reference frame F_R of the poses")
    pose: SymbolicPose
    force: float | None = Field(default=None, ge=0, description="symbolic force, N")
    torque: float | None = Field(default=None, ge=0, description="symbolic torque, N m")
    requires: list[str] = Field(default_factory=list, description="ids of primitives that must come before")
    members: list[str] | None = Field(default=None, description="components moved together (sub-assembly)")
    thread: str | None = Field(default=None, description="thread of the component (twist), e.g. M4")
    check: Literal["fcl", "fcl-colliding", "bounds", "axis"] = Field(
        default="bounds",
        description="how the direction was checked: fcl = swept to infinity free of every present mesh; "
        "fcl-colliding = every allowed direction collides (absolute space smaller than relative); "
        "bounds = bounding boxes only (no meshes); axis = twist about the screw axis",
    )
    text: str | None = Field(default=None, description="the paper's notation, e.g. fits(screw_1) <= twist[sd.M4, rot(screw_1)]")


class MPSetData(Strict):
    target: str
    mode: Literal["disassemble", "reassemble"] = "disassemble"
    primitives: list[Primitive] = Field(description="in a valid order (a linear extension of requires)")
    kb: str | None = Field(default=None, description="name of the knowledge base used")
    tools: dict[str, ToolSpec] = Field(
        default_factory=dict, description="spec of every tool the primitives use (envelope for fuse's accessibility)"
    )
    tool_change: dict[str, dict[str, float]] = Field(
        default_factory=dict, description="changeover time from -> to between the used tools, s (for sequence)"
    )
    isolated: list[str] | None = Field(
        default=None, description="the sub-assembly C_da was taken out with, when the plan went on inside it"
    )
    anchors: list[str] = Field(
        default_factory=list,
        description="components held fixed (the KB's anchor types/ids, plus --base or the inferred base of a "
        "mesh-derived model: the largest part); the target itself may still be planned out",
    )


    @model_validator(mode="after")
    def _references(self) -> MPSetData:
        if not self.target:
            raise ValueError("target: empty (the id of the component to free)")
        ids = [p.id for p in self.primitives]
        dup = duplicate(ids)
        if dup is not None:
            raise ValueError(f"primitives: id {dup!r} listed twice")
        known = set(ids)
        for i, p in enumerate(self.primitives):
            if p.id != f"{p.op}:{p.component}" and not p.id.startswith(f"{p.op}:"):
                raise ValueError(f"primitives[{i}].id: {p.id!r} does not match op {p.op!r} (ids are op:component)")
            for r in p.requires:
                if r not in known:
                    raise ValueError(f"primitives[{i}].requires: {r!r} is not a primitive of this set")
                if r == p.id:
                    raise ValueError(f"primitives[{i}].requires: {p.id!r} requires itself")
            if self.tools and p.tool not in self.tools:
                raise ValueError(f"primitives[{i}].tool: {p.tool!r} is not in tools (known: {', '.join(self.tools)})")
        cycle = find_cycle({p.id: p.requires for p in self.primitives})
        if cycle:
            raise ValueError(f"primitives: precedence cycle {' -> '.join(cycle)} in requires (no order can satisfy it)")
        for a, row in self.tool_change.items():
            for b, t in row.items():
                if t < 0:
                    raise ValueError(f"tool_change.{a}.{b}: {t} s is negative")
        return self


class MPSet(Envelope[MPSetData]):
    kind: Literal["maintplan.mpset"] = "maintplan.mpset"
    schema_version: Literal[1] = 1
