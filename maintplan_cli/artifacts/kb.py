"""``maintplan.kb``: the knowledge base of the hybrid manipulation planner (Eq. 2-5).

A YAML file users extend without code. It holds

* ``transitions`` - rule (4) ``sdof_k(C) => MP`` together with the state transition
  delta of Eq. (2)-(3): which primitive a component in a given sdof gets, what the
  primitive does to the relational model (``effect``) and the sdof it should reach
  (``post``; the planner re-queries the relation analysis and records what it finds);
* ``tool_rules`` - rule (5) ``C and MP => tau``: ordered, the first rule whose ``op``,
  component ``type``, ``id`` glob and ``attributes`` match gives the tool name, a
  template such as ``sd.{thread}``;
* ``tools`` - per tool: symbolic force/torque, the envelope the fuse stage's
  accessibility check sweeps, and its family;
* ``threads`` - per thread designation: pitch and torque (twist effort and rotation);
* ``tool_change`` - changeover times for the sequence stage;
* ``motion`` - clearance margin and direction preferences for the concrete poses;
* ``anchors`` - component types that are never moved (the machine housing).
"""

from __future__ import annotations

from typing import Literal

from pydantic import Field, field_validator, model_validator

from maintplan_cli.artifacts.common import Op, SDoF
from maintplan_cli.artifacts.envelope import Envelope, Strict

Effect = Literal["remove", "unscrew"]


class Transition(Strict):
    """Rule (4) with the delta of Eq. (2)-(3): ``post(C) <= op[tool, sdof(C)]``."""

    sdof: SDoF = Field(description="state sdof_k(C) the rule applies to")
    op: Op = Field(description="the manipulation primitive chosen for it")
    effect: Effect = Field(
        description="what the primitive does to the relational model: remove = the component leaves and its "
        "connections are dropped; unscrew = its screwed features become concentric"
    )
    post: SDoF = Field(description="sdof_{k+1}(C) the rule expects (the planner re-queries and records the result)")
    when_type: list[str] | None = Field(
        default=None, description="restrict the rule to these component types (None: any type)"
    )


class ToolRule(Strict):
    """Rule (5) ``C and MP => tau``; the first matching rule wins."""

    op: Op
    type: list[str] | None = Field(default=None, description="component types it applies to (None: any)")
    id: str | None = Field(default=None, description="fnmatch glob on the component id (None: any)")
    attributes: dict[str, str | int | float | bool] = Field(
        default_factory=dict, description="attribute values the component must have; '*' = present with any value"
    )
    tool: str = Field(min_length=1, description="tool name; {attr} is replaced by the component's attribute")

    @field_validator("type", mode="before")
    @classmethod
    def _listify(cls, v):
        return [v] if isinstance(v, str) else v


class Envelope3(Strict):
    """Cylinder the tool occupies, along the approach axis, from the tool centre point backwards."""

    radius: float = Field(gt=0, description="m")
    length: float = Field(gt=0, description="m")


class ToolSpec(Strict):
    family: Literal["screwdriver", "gripper", "hose_gripper", "other"] = "other"
    force: float = Field(ge=0, description="symbolic force of pull/put/twist (axial push for twist), N")
    torque: float | None = Field(default=None, ge=0, description="default twist torque when no thread is known, N m")
    envelope: Envelope3 = Field(description="tool body for the accessibility check of the fuse stage")
    opening: float | None = Field(default=None, gt=0, description="gripper: maximum jaw opening, m")
    description: str = ""


class ThreadSpec(Strict):
    pitch: float = Field(gt=0, description="m per turn")
    torque: float = Field(gt=0, description="loosening/tightening torque, N m")


class ToolChangePair(Strict):
    a: str = Field(alias="from")
    b: str = Field(alias="to")
    time: float = Field(ge=0, description="s")


class ToolChange(Strict):
    """Changeover times, s: ``pairs`` (symmetric unless both directions are given) else ``same_family``/``default``."""

    default: float = Field(default=8.0, ge=0, description="between tools of different families, s")
    same_family: float = Field(default=4.0, ge=0, description="between two tools of one family, s")
    pairs: list[ToolChangePair] = Field(default_factory=list)


class Motion(Strict):
    margin: float = Field(default=0.01, ge=0, description="extra travel once the bounds clear, m")
    prefer_axis_aligned: bool = Field(
        default=False, description="agpp: take the nearest allowed principal axis instead of the cone's centre"
    )
    default_size: float = Field(default=0.02, gt=0, description="box edge assumed for a component without mesh, m")
    default_pitch: float = Field(default=0.001, gt=0, description="thread pitch assumed for twist without thread, m")
    fcl_shrink: float = Field(
        default=1e-4, ge=0, description="inward offset of the moving mesh in the fcl check so sliding contacts pass, m"
    )


class Anchors(Strict):
    types: list[str] = Field(default_factory=lambda: ["base"], description="component types never moved")
    ids: list[str] = Field(default_factory=list, description="component ids never moved")


class KBData(Strict):
    name: str = "kb"
    transitions: list[Transition] = Field(min_length=1)
    blocked: list[SDoF] = Field(
        default_factory=lambda: ["fix"],
        description="sdofs without a primitive by design: the planner removes the blockers first",
    )
    tool_rules: list[ToolRule] = Field(min_length=1)
    tools: dict[str, ToolSpec] = Field(
        default_factory=dict,
        description="tool name (or fnmatch glob such as 'sd.M*', tried in file order after exact names) -> spec",
    )
    threads: dict[str, ThreadSpec] = Field(default_factory=dict)
    tool_change: ToolChange = Field(default_factory=ToolChange)
    motion: Motion = Field(default_factory=Motion)
    anchors: Anchors = Field(default_factory=Anchors)
    reassembly: dict[str, Op] = Field(
        default_factory=lambda: {"pull": "put", "twist": "twist", "put": "pull", "move": "move"},
        description="op of the reverse primitive for --reassemble",
    )

    @model_validator(mode="after")
    def _consistent(self) -> KBData:
        seen: set[tuple[str, str]] = set()
        for i, t in enumerate(self.transitions):
            key = (t.sdof, ",".join(t.when_type or ["*"]))
            if key in seen:
                raise ValueError(f"transitions[{i}]: a second rule for sdof {t.sdof!r} (keep one per sdof and type)")
            seen.add(key)
            if t.sdof in self.blocked:
                raise ValueError(f"transitions[{i}]: sdof {t.sdof!r} is also listed in blocked (remove one)")
        return self


class KB(Envelope[KBData]):
    kind: Literal["maintplan.kb"] = "maintplan.kb"
    schema_version: Literal[1] = 1
