"""``maintplan.beliefs``: the belief table and the visible / accessible primitives (Eq. 6-7)."""

from __future__ import annotations

from typing import Literal

from pydantic import Field

from maintplan_cli.artifacts.envelope import Envelope, Strict
from maintplan_cli.geometry.poses import Pose


class ComponentBelief(Strict):
    id: str
    probability: list[float] = Field(description="bel after every frame, as a probability")
    log_odds: list[float] = Field(description="the same in log-odds")
    state: Literal["accepted", "rejected", "uncertain"]
    p_trust: float
    pose_source: Literal["cad", "fused"]
    pose: Pose = Field(description="pose to use downstream, assembly frame")


class Exclusion(Strict):
    primitive: str
    reason: Literal["not_accepted", "occluded", "unreachable", "tool_collision"]
    blockers: list[str] = Field(default_factory=list, description="components that hide or block it")
    detail: str = ""


class Precedence(Strict):
    before: str = Field(description="primitive id that must run first")
    after: str


class BeliefsData(Strict):
    components: list[ComponentBelief]
    visible: list[str]
    accessible: list[str]
    excluded: list[Exclusion] = Field(default_factory=list)
    precedences: list[Precedence] = Field(default_factory=list, description="extra precedences for sequence")


class Beliefs(Envelope[BeliefsData]):
    kind: Literal["maintplan.beliefs"] = "maintplan.beliefs"
    schema_version: Literal[1] = 1
