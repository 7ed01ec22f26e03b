"""``maintplan.trace``: what the interpreter did with a program (paper §IV, the link to execution).

One step per executed statement, in execution order: a primitive with the skill
primitives it maps to (parameters in SI, poses in the world frame), a guard with the
belief it read and the branch taken, a retry, an abort. With ``--dry-run MAP`` each
motion is replayed against the voxel map and the robot model; the first collision or
unreachable pose stops the run and is named by its program line.
"""

from __future__ import annotations

from typing import Any, Literal

from pydantic import Field

from maintplan_cli.artifacts.envelope import Envelope, Strict


class SkillCall(Strict):
    skill: str = Field(description="skill primitive, e.g. approach, grasp, retract, release")
    params: dict[str, Any] = Field(default_factory=dict, description="bound parameters: SI units, world frame")


class TraceStep(Strict):
    index: int = Field(description="0-based position in execution order")
    line: int = Field(description="program line of the statement (1-based)")
    kind: Literal["primitive", "move", "guard", "retry", "abort"]
    statement: str = Field(description="the statement in canonical form (blocks: their head)")
    primitive: str | None = Field(default=None, description="op:component, as in the mpset")
    status: Literal["ok", "collision", "unreachable", "aborted", "failed"] = "ok"
    detail: str = ""
    branch: Literal["then", "else", "none"] | None = Field(default=None, description="guards: branch taken")
    belief: float | None = Field(default=None, description="guards: bel(C) read from the beliefs")
    attempts: int | None = Field(default=None, description="retries: attempts made")
    skills: list[SkillCall] = Field(default_factory=list)
    checked_points: int | None = Field(default=None, description="dry run: TCP points replayed")


class TraceData(Strict):
    program: str = Field(description="the program file, relative to this artifact")
    skills: str = Field(description="skill library used")
    dry_run: bool
    map: str | None = Field(default=None, description="dry run: voxel map, relative to this artifact")
    robot: str | None = None
    outcome: Literal["completed", "aborted", "failed"]
    message: str = ""
    failed_line: int | None = None
    steps: list[TraceStep]


class Trace(Envelope[TraceData]):
    kind: Literal["maintplan.trace"] = "maintplan.trace"
    schema_version: Literal[1] = 1
