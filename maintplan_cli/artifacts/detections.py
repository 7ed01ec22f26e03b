"""``maintplan.detections``: vision detection frames (from a camera pipeline or the simulator)."""

from __future__ import annotations

from typing import Literal

from pydantic import Field

from maintplan_cli.artifacts.envelope import Envelope, Strict
from maintplan_cli.geometry.poses import Pose


class Detection(Strict):
    component: str
    p: float = Field(description="detection probability P(C_i | z_t), in (0, 1); a miss is a low p")
    pose: Pose | None = Field(default=None, description="detected pose in the assembly frame")


class Frame(Strict):
    t: float = Field(description="time stamp, s (frames in increasing order)")
    detections: list[Detection] = Field(default_factory=list)
    visible: list[str] | None = Field(
        default=None, description="components in view and unoccluded; None = all (only these can be missed)"
    )


class DetectionsData(Strict):
    camera: Pose | None = Field(default=None, description="camera pose in the assembly frame")
    priors: dict[str, float] = Field(default_factory=dict, description="bel(C_i^-) per component (default 0.5)")
    p_trust: dict[str, float] = Field(default_factory=dict, description="per-component P_trust")
    frames: list[Frame]


class Detections(Envelope[DetectionsData]):
    kind: Literal["maintplan.detections"] = "maintplan.detections"
    schema_version: Literal[1] = 1
