"""``maintplan.mpset``: the set of manipulation primitives that frees the target (Eq. 2-5)."""

from __future__ import annotations

from typing import Literal

from pydantic import Field

from maintplan_cli.artifacts.common import Op, SDoF
from maintplan_cli.artifacts.envelope import Envelope, Strict


class SymbolicPose(Strict):
    """p_i -> p_{i+1} in the reference frame (the assembly frame)."""

    approach: list[float] = Field(description="approach position p_i, [x, y, z] m, assembly frame")
    direction: list[float] = Field(description="unit direction of the motion (for twist: the screw axis)")
    distance: float = Field(ge=0, description="travel along direction until clear plus a margin, m (twist: axial)")
    target: list[float] = Field(description="p_{i+1} = approach + distance * direction")
    rotation: float | None = Field(default=None, description="twist: total rotation about direction, rad")


class Primitive(Strict):
    id: str = Field(description="op:component, e.g. twist:screw_1")
    op: Op
    component: str
    tool: str
    pre: SDoF = Field(description="sdof of the component before the primitive")
    post: SDoF = Field(description="sdof after it")
    frame: str = Field(default="assembly", description="reference frame F_R of the poses")
    pose: SymbolicPose
    force: float | None = Field(default=None, description="symbolic force, N")
    torque: float | None = Field(default=None, description="symbolic torque, N m")
    requires: list[str] = Field(default_factory=list, description="ids of primitives that must come before")
    members: list[str] | None = Field(default=None, description="components moved together (sub-assembly)")


class MPSetData(Strict):
    target: str
    mode: Literal["disassemble", "reassemble"] = "disassemble"
    primitives: list[Primitive]


class MPSet(Envelope[MPSetData]):
    kind: Literal["maintplan.mpset"] = "maintplan.mpset"
    schema_version: Literal[1] = 1
