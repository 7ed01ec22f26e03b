"""``maintplan.detections``: vision detection frames (from a camera pipeline or the simulator).

The fuse stage reads it with :func:`read_detections`, which checks every frame before
the model does so that an error names the frame and the component (exit 1):
probabilities must lie in (0, 1) and be finite, frames must come in time order and
every pose must be a rigid transform (unit quaternion, finite position).
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any, Literal

from pydantic import Field

from maintplan_cli.artifacts.envelope import Envelope, Strict
from maintplan_cli.errors import ArtifactError
from maintplan_cli.geometry.poses import Pose


class Detection(Strict):
    component: str
    p: float = Field(description="detection probability P(C_i | z_t), in (0, 1); a miss is a low p")
    pose: Pose | None = Field(default=None, description="detected pose in the assembly frame")


class Frame(Strict):
    t: float = Field(description="time stamp, s (frames in increasing order)")
    detections: list[Detection] = Field(default_factory=list)
    visible: list[str] | None = Field(
        default=None,
        description="components in view and unoccluded in this frame; None = all. A visible component without a "
        "detection is a miss (updated with p_miss); one that is not visible gets no update",
    )


class DetectionsData(Strict):
    camera: Pose | None = Field(default=None, description="camera pose in the assembly frame (looks along its +z)")
    fov_deg: float | None = Field(
        default=None, gt=0, lt=180, description="full opening angle of the camera's view cone; None = unlimited"
    )
    max_range: float | None = Field(default=None, gt=0, description="m; None = unlimited")
    p_miss: float | None = Field(
        default=None, gt=0, lt=1, description="P(C_i | z_t) for a visible component without a detection (None: --p-miss)"
    )
    priors: dict[str, float] = Field(default_factory=dict, description="bel(C_i^-) per component (default 0.5)")
    p_trust: dict[str, float] = Field(default_factory=dict, description="per-component P_trust")
    frames: list[Frame]


class Detections(Envelope[DetectionsData]):
    kind: Literal["maintplan.detections"] = "maintplan.detections"
    schema_version: Literal[1] = 1


# --------------------------------------------------------------------------- checked reading
def _bad_number(v: Any) -> str | None:
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        return f"{v!r} is not a number"
    if not math.isfinite(v):
        return f"{v} is not finite"
    return None


def _check_pose(pose: Any, where: str) -> None:
    if pose is None:
        return
    if not isinstance(pose, dict):
        raise ArtifactError(f"{where}: pose must be a mapping with position and quaternion")
    pos = pose.get("position", [0.0, 0.0, 0.0])
    quat = pose.get("quaternion", [0.0, 0.0, 0.0, 1.0])
    if not isinstance(pos, list) or len(pos) != 3 or any(_bad_number(c) for c in pos):
        raise ArtifactError(f"{where}: pose.position must be 3 finite numbers x, y, z (not a rigid transform)")
    if not isinstance(quat, list) or len(quat) != 4 or any(_bad_number(c) for c in quat):
        raise ArtifactError(f"{where}: pose.quaternion must be 4 finite numbers x, y, z, w (not a rigid transform)")
    n = math.sqrt(sum(c * c for c in quat))
    if abs(n - 1.0) > 1e-3:
        raise ArtifactError(
            f"{where}: pose is not a rigid transform: quaternion norm {n:.4g} is not 1 (normalise the quaternion)"
        )


def check_frames(doc: Any, where: str) -> None:
    """Check the raw frames of a detections document; errors name frame index, time and component.

    Raises ArtifactError (exit 1) on a probability outside (0, 1) or not finite, frames out
    of time order, a non-rigid pose, or a component listed twice in one frame.
    """
    data = doc.get("data") if isinstance(doc, dict) else None
    frames = data.get("frames") if isinstance(data, dict) else None
    if not isinstance(frames, list):
        return  # the model reports the missing or malformed field
    for name in ("priors", "p_trust"):
        table = data.get(name) or {}
        if isinstance(table, dict):
            for comp, v in table.items():
                bad = _bad_number(v)
                if bad or not 0.0 < v < 1.0:
                    raise ArtifactError(f"{where}: data.{name}.{comp}: {bad or f'{v} is outside (0, 1)'} (give a probability)")
    last_t = -math.inf
    for k, fr in enumerate(frames):
        if not isinstance(fr, dict):
            continue
        t = fr.get("t")
        bad = _bad_number(t)
        if bad:
            raise ArtifactError(f"{where}: frame {k}: t: {bad} (give the time stamp in s)")
        if t < last_t:
            raise ArtifactError(
                f"{where}: frame {k} (t={t:g} s) comes after t={last_t:g} s: frames out of time order (sort them by t)"
            )
        last_t = t
        seen: set[str] = set()
        for det in fr.get("detections") or []:
            if not isinstance(det, dict):
                continue
            comp = det.get("component", "?")
            at = f"{where}: frame {k} (t={t:g} s), component {comp}"
            p = det.get("p")
            bad = _bad_number(p)
            if bad:
                raise ArtifactError(f"{at}: p = {bad} (write a probability strictly between 0 and 1)")
            if not 0.0 < p < 1.0:
                raise ArtifactError(f"{at}: p = {p:g} is outside (0, 1) (write a probability strictly between 0 and 1)")
            if comp in seen:
                raise ArtifactError(f"{at}: detected twice in one frame (merge the detections into one)")
            seen.add(comp)
            _check_pose(det.get("pose"), at)
    _check_pose(data.get("camera"), f"{where}: data.camera")


def read_detections(path: str | Path, fmt: str | None = None) -> Detections:
    """Read a detections artifact with the frame checks of :func:`check_frames` first.

    NaN and infinity are parsed (JSON ``NaN``/``Infinity``, YAML ``.nan``) so that the
    error names the frame and the component instead of a line of the file.
    """
    from maintplan_cli.artifacts.io import _check_envelope, display, format_of, load_document, validate_document

    where = display(path)
    p = Path(str(path))
    if str(path) != "-" and format_of(path, fmt) == "json" and p.is_file():
        text = p.read_text(encoding="utf-8", errors="replace")
        try:
            doc = json.loads(text)  # accepts NaN/Infinity, reported below with frame and component
        except json.JSONDecodeError:
            doc = load_document(path, fmt)  # raises the usual one-line syntax error
    else:
        doc = load_document(path, fmt)
    _check_envelope(doc, where, "maintplan.detections")
    check_frames(doc, where)
    return validate_document(doc, Detections, where)
