"""The request of the simulate-detections and fuse stage: every option, validated once for the CLI, run config and batch.

Ranges and choices belong on the fields (``Field(gt=0)``, ``Literal[...]``); see :mod:`maintplan_cli.runner`.
This module stays light (pydantic only), so a run config is checked without loading the stage.
"""

from __future__ import annotations

from pathlib import Path
from typing import Optional

from pydantic import Field, model_validator

from maintplan_cli.errors import InputError, UsageError
from maintplan_cli.runner import StageRequest

# frames one simulation writes at most (an hour of a 30 Hz camera is 108,000): more is a typo
MAX_FRAMES = 1_000_000


class SimulateRequest(StageRequest):
    """Options of ``maintplan simulate-detections``: a seeded camera over the assembly."""

    positional = ("model",)

    model: Path = Field(description="assembly model (assembly.yaml) or an mpset/relgraph that names it")
    output: Path
    frames: int = Field(30, le=MAX_FRAMES, ge=0, description="number of frames")
    dt: float = Field(0.1, ge=0, description="time between frames, s")
    eye: Optional[str] = Field(None, description="camera position x,y,z in the assembly frame, m")
    look_at: Optional[str] = Field(None, description="point the camera looks at, x,y,z, m")
    fov_deg: float = Field(60.0, gt=0, lt=180, description="full opening angle of the view cone, degrees")
    scene: Optional[Path] = Field(None, description="take the camera from this scene")
    camera: Optional[str] = Field(None, description="scene camera name (default: the first)")
    p_hit: float = Field(0.85, gt=0, lt=1, description="mean P(C|z) a true detection reports")
    p_jitter: float = Field(0.05, ge=0, description="standard deviation of the reported P(C|z)")
    miss_rate: float = Field(0.1, ge=0, le=1, description="probability that a visible component is not detected")
    fp_rate: float = Field(0.02, ge=0, le=1, description="probability per frame of a false detection")
    p_miss: float = Field(0.3, gt=0, lt=1, description="P(C|z) that fuse applies to a miss (written into the file)")
    pose_noise: float = Field(1e-3, ge=0, description="position noise (standard deviation), m")
    angle_noise_deg: float = Field(0.5, ge=0, description="rotation noise (standard deviation), degrees")
    absent: Optional[str] = Field(None, description="comma-separated components that are not really there")
    table: bool = Field(False, description="write the frames as columns (data.table)")
    displace: Optional[list[str]] = Field(None, description="COMP:dx,dy,dz, m (repeatable)")
    seed: int = 0
    fmt: Optional[str] = None

    @model_validator(mode="after")
    def _camera_options(self) -> SimulateRequest:
        if self.scene is not None and (self.eye is not None or self.look_at is not None):
            given = "--eye" if self.eye is not None else "--look-at"
            raise UsageError(f"{given} with --scene: the scene's camera is used; give one of the two")
        if self.look_at is not None and self.eye is None:
            raise UsageError(f"--look-at {self.look_at}: needs --eye (the camera position it is seen from)")
        return self


class FuseRequest(StageRequest):
    """Options of ``maintplan fuse``: binary Bayes filter (Eq. 6-7), MP_vis and MP_acc (§III.B)."""

    positional = ("mpset", "detections")

    mpset: Path = Field(description="manipulation primitives (maintplan.mpset)")
    detections: Path = Field(description="detection frames (maintplan.detections)")
    output: Path
    assembly: Optional[Path] = Field(None, description="assembly model (default: found through the mpset's inputs)")
    scene: Optional[Path] = Field(None, description="robot for IK reachability, assembly placement, camera")
    kb: Optional[Path] = Field(None, description="knowledge base with the tool envelopes")
    p_trust: float = Field(0.9, gt=0, le=1, description="accept a component once its belief reaches this")
    p_reject: float = Field(0.15, ge=0, lt=1, description="reject a component once its belief falls to this")
    clamp: str = Field("0.1192,0.9707", description="clamping bounds min,max of the belief")
    no_clamp: bool = Field(False, description="unbounded filter (exact odds product, Eq. 6)")
    latch: bool = Field(True, description="states with hysteresis, or from the final belief")
    p_miss: float = Field(0.3, gt=0, lt=1, description="P(C|z) of a visible component without a detection")
    prior: float = Field(0.5, gt=0, lt=1, description="bel(C^-) where neither the file nor the attributes give one")
    min_visible: float = Field(0.1, ge=0, le=1, description="fraction of camera-facing samples that must be unhidden")
    pose_tol: float = Field(2e-3, ge=0, description="fused pose replaces CAD beyond this distance, m")
    angle_tol_deg: float = Field(2.0, ge=0, le=180, description="... or beyond this angle, degrees")
    camera: Optional[str] = Field(None, description="scene camera name")
    admit_unseen: bool = Field(False, description="judge a component no frame saw on its CAD pose (default: "
                               "excluded as unseen, reported with the primitives that need it)")
    allow_excluded: bool = Field(False, description="write the beliefs (exit 0) even when a primitive stays excluded")
    seed: int = 0
    fmt: Optional[str] = None

    @model_validator(mode="after")
    def _thresholds(self) -> FuseRequest:
        if not self.p_reject < self.p_trust:
            raise InputError(f"--p-reject {self.p_reject:g} must be below --p-trust {self.p_trust:g}")
        return self

