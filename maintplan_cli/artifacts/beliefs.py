"""``maintplan.beliefs``: the belief table and the visible / accessible primitives (Eq. 6-7, Fig. 4).

``visible`` is MP_vis and ``accessible`` MP_acc (subset of MP_vis), both judged at the
disassembly state in which each primitive runs: the components removed by the
primitives it requires (plus the extra ``precedences``) are taken away first.
``excluded`` lists the primitives that stay outside (the plan cannot free them), each
with the reason and the components that hide or block it. ``precedences`` are the
extra ``before -> after`` orderings that free the others (``sequence`` must respect
them together with each primitive's ``requires``); what they freed is explained in
``freed`` (``resolved: true``), and those primitives are in ``visible``/``accessible``.
"""

from __future__ import annotations

from typing import Literal

from pydantic import Field, model_validator

from maintplan_cli.artifacts.common import Pose, Probability, duplicate
from maintplan_cli.artifacts.envelope import Envelope, Strict
from maintplan_cli.artifacts.mpset import SymbolicPose


class ComponentBelief(Strict):
    id: str
    probability: list[Probability] = Field(description="bel after every frame, as a probability")
    log_odds: list[float] = Field(description="the same in log-odds")
    state: Literal["accepted", "rejected", "uncertain"] = Field(
        description="accepted once bel reaches p_trust, rejected once it falls to p_reject, uncertain if it "
        "reached neither; with latching (default) the last threshold reached counts, else the final belief"
    )
    p_trust: float = Field(ge=0, le=1)
    pose_source: Literal["cad", "fused"]
    pose: Pose = Field(description="pose to use downstream, assembly frame")
    prior: float = Field(default=0.5, ge=0, le=1, description="bel(C_i^-), also the initial belief")
    updates: int = Field(default=0, ge=0, description="frames that updated this belief (detections and misses)")
    first_accepted: int | None = Field(default=None, description="index of the first frame with bel >= p_trust")
    pose_offset: list[float] | None = Field(
        default=None, description="[position m, angle rad] of the fused detections' mean from the CAD pose"
    )

    @model_validator(mode="after")
    def _lengths(self) -> ComponentBelief:
        if len(self.probability) != len(self.log_odds):
            raise ValueError(f"{self.id}: probability has {len(self.probability)} entries, log_odds "
                             f"{len(self.log_odds)} (one per frame each)")
        if self.first_accepted is not None and not 0 <= self.first_accepted < max(len(self.probability), 1):
            raise ValueError(f"{self.id}: first_accepted {self.first_accepted} is not a frame index")
        return self


class Exclusion(Strict):
    primitive: str
    reason: Literal["not_accepted", "unseen", "occluded", "unreachable", "tool_collision"] = Field(
        description="not_accepted: seen but below p_trust or rejected; unseen: no frame saw the component "
        "(its belief stayed at the prior); occluded, unreachable, tool_collision: MP_vis / MP_acc"
    )
    blockers: list[str] = Field(default_factory=list, description="components that hide or block it")
    detail: str = ""
    resolved: bool = Field(
        default=False, description="the extra precedences free it (it is then in visible/accessible)"
    )
    removed: list[str] = Field(
        default_factory=list, description="components taken away in the disassembly state where it was judged"
    )


class UnseenPart(Strict):
    """A component that no frame saw, and what of the plan needs it."""

    component: str
    belief: float = Field(description="its belief, still the prior")
    primitives: list[str] = Field(description="the primitives on it")
    dependents: list[str] = Field(
        default_factory=list, description="primitives that require those (transitively): sequence drops them too")
    admitted: bool = Field(default=False, description="judged on its CAD pose anyway (--admit-unseen)")


class Precedence(Strict):
    before: str = Field(description="primitive id that must run first")
    after: str
    reason: str = Field(default="", description="why: e.g. 'block hides screw_1'")


class BeliefsData(Strict):
    components: list[ComponentBelief]
    visible: list[str]
    accessible: list[str]
    excluded: list[Exclusion] = Field(default_factory=list, description="primitives the plan cannot free as it stands")
    freed: list[Exclusion] = Field(
        default_factory=list,
        description="hidden or blocked at first and freed by the extra precedences, or (unseen, with "
        "--admit-unseen) never in view yet and judged on the CAD pose; these primitives are in visible/accessible",
    )
    unseen: list[UnseenPart] = Field(
        default_factory=list,
        description="components no frame saw, with the primitives that need them; not admitted to visible / "
        "accessible (excluded, reason unseen) unless fuse ran with --admit-unseen",
    )
    precedences: list[Precedence] = Field(default_factory=list, description="extra precedences for sequence")
    times: list[float] = Field(default_factory=list, description="time stamp of every frame, s")
    unknown_components: dict[str, int] = Field(
        default_factory=dict, description="detections of components not in the assembly: count per id (ignored)"
    )
    primitive_poses: dict[str, SymbolicPose] = Field(
        default_factory=dict,
        description="symbolic poses moved with a fused component pose (assembly frame); primitives not listed "
        "keep the mpset's pose",
    )
    checks: dict[str, str] = Field(
        default_factory=dict, description="how visibility and accessibility were judged (camera, robot, tools)"
    )


    @model_validator(mode="after")
    def _consistent(self) -> BeliefsData:
        dup = duplicate([c.id for c in self.components])
        if dup is not None:
            raise ValueError(f"components: {dup!r} listed twice")
        for name in ("visible", "accessible"):
            dup = duplicate(getattr(self, name))
            if dup is not None:
                raise ValueError(f"{name}: {dup!r} listed twice")
        vis = set(self.visible)
        for pid in self.accessible:
            if pid not in vis:
                raise ValueError(f"accessible: {pid!r} is not in visible (MP_acc is a subset of MP_vis)")
        stay_out = {e.primitive for e in self.excluded if not e.resolved}
        for pid in self.accessible:
            if pid in stay_out:
                raise ValueError(f"accessible: {pid!r} is also in excluded (a primitive is one or the other)")
        for i, pr in enumerate(self.precedences):
            if pr.before == pr.after:
                raise ValueError(f"precedences[{i}]: {pr.before!r} before itself")
        if any(b < a for a, b in zip(self.times, self.times[1:])):
            raise ValueError("times: frame time stamps must not decrease")
        for c in self.components:
            if self.times and len(c.probability) != len(self.times):
                raise ValueError(f"components: {c.id}: {len(c.probability)} beliefs for {len(self.times)} frames")
        return self


class Beliefs(Envelope[BeliefsData]):
    kind: Literal["maintplan.beliefs"] = "maintplan.beliefs"
    schema_version: Literal[1] = 1
