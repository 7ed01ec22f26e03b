"""``maintplan.detections``: vision detection frames (from a camera pipeline or the simulator).

The fuse stage reads it with :func:`read_detections`, which checks every frame before
the model does so that an error names the frame and the component (exit 1):
probabilities must lie in (0, 1) and be finite, frames must come in time order and
every pose must be a rigid transform (unit quaternion, finite position).
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from itertools import chain
from pathlib import Path
from typing import Annotated, Any, Literal

import numpy as np
from pydantic import Field, model_validator

from maintplan_cli.artifacts.arrays import EncodedArray
from maintplan_cli.artifacts.common import Pose
from maintplan_cli.artifacts.envelope import Envelope, Strict
from maintplan_cli.errors import ArtifactError


class Detection(Strict):
    component: str = Field(min_length=1)
    p: float = Field(gt=0, lt=1, description="detection probability P(C_i | z_t), in (0, 1); a miss is a low p")
    pose: Pose | None = Field(default=None, description="detected pose in the assembly frame")


class Frame(Strict):
    t: float = Field(description="time stamp, s (frames in increasing order)")
    detections: list[Detection] = Field(default_factory=list)
    visible: list[str] | None = Field(
        default=None,
        description="components in view and unoccluded in this frame; None = all. A visible component without a "
        "detection is a miss (updated with p_miss); one that is not visible gets no update",
    )


class DetectionTable(Strict):
    """The frames as columns, for long logs (read far faster than one mapping per detection).

    Same meaning as ``frames``: detection k belongs to frame ``frame[k]`` (non-decreasing),
    is of component ``components[component[k]]`` with probability ``p[k]`` and, unless
    its row is NaN, pose ``pose[k] = [x, y, z, qx, qy, qz, qw]``.
    """

    components: list[str] = Field(description="component ids the ``component`` column indexes")
    t: EncodedArray = Field(description="(T,) float64 time stamps, s, increasing")
    frame: EncodedArray = Field(description="(K,) int32 frame index of each detection, non-decreasing")
    component: EncodedArray = Field(description="(K,) int32 index into components")
    p: EncodedArray = Field(description="(K,) float64 P(C_i | z_t) in (0, 1)")
    pose: EncodedArray | None = Field(default=None, description="(K, 7) float64 position + quaternion; NaN rows: none")
    visible: list[list[str] | None] | None = Field(
        default=None, description="per frame the components in view (None entries or None: all)"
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
    priors: dict[str, Annotated[float, Field(gt=0, lt=1)]] = Field(
        default_factory=dict, description="bel(C_i^-) per component (default 0.5)")
    p_trust: dict[str, Annotated[float, Field(gt=0, lt=1)]] = Field(
        default_factory=dict, description="per-component P_trust")
    frames: list[Frame] = Field(default_factory=list, description="one entry per camera frame (or use table)")
    table: DetectionTable | None = Field(default=None, description="the frames as columns instead (frames empty)")

    @model_validator(mode="after")
    def _one_form(self) -> DetectionsData:
        if self.table is not None and self.frames:
            raise ValueError("give the frames either as frames or as table, not both")
        return self


class Detections(Envelope[DetectionsData]):
    kind: Literal["maintplan.detections"] = "maintplan.detections"
    schema_version: Literal[1] = 1


# --------------------------------------------------------------------------- checked, columnar reading
@dataclass
class FrameColumns:
    """All detections of all frames as columns (what the filter consumes), K detections, T frames.

    ``times`` (T,) float s; ``frame`` (K,) int frame index; ``component`` K ids; ``p`` (K,)
    float; ``has_pose`` (K,) bool; ``position`` (K, 3) and ``quaternion`` (K, 4) float
    (identity where there is no pose); ``visible`` per frame a list of ids or None (= all).
    """

    times: np.ndarray
    frame: np.ndarray
    component: list[str]
    p: np.ndarray
    has_pose: np.ndarray
    position: np.ndarray
    quaternion: np.ndarray
    visible: list[list[str] | None]

    @classmethod
    def from_data(cls, data: DetectionsData) -> FrameColumns:
        """Columns of already validated detections (library callers)."""
        if data.table is not None:
            from maintplan_cli.artifacts.detection_table import table_columns

            return table_columns(data.table, "detections")
        frame, comp, p, has, pos, quat = [], [], [], [], [], []
        for k, fr in enumerate(data.frames):
            for d in fr.detections:
                frame.append(k)
                comp.append(d.component)
                p.append(d.p)
                has.append(d.pose is not None)
                pos.append(d.pose.position if d.pose is not None else _ORIGIN)
                quat.append(d.pose.quaternion if d.pose is not None else _IDENTITY)
        return cls._build([f.t for f in data.frames], frame, comp, p, has, pos, quat, [f.visible for f in data.frames])

    @classmethod
    def _build(cls, times, frame, comp, p, has, pos, quat, visible) -> FrameColumns:
        return cls(
            times=np.asarray(times, dtype=float), frame=np.asarray(frame, dtype=np.int64), component=comp,
            p=np.asarray(p, dtype=float), has_pose=np.asarray(has, dtype=bool),
            position=np.asarray(pos, dtype=float).reshape(-1, 3), quaternion=np.asarray(quat, dtype=float).reshape(-1, 4),
            visible=visible,
        )


_ORIGIN = [0.0, 0.0, 0.0]
_IDENTITY = [0.0, 0.0, 0.0, 1.0]
_FRAME_KEYS = {"t", "detections", "visible"}
_DET_KEYS = {"component", "p", "pose"}
_POSE_KEYS = {"position", "quaternion"}


def _bad_number(v: Any) -> str | None:
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        return f"{v!r} is not a number"
    if not math.isfinite(v):
        return f"{v} is not finite"
    return None


def _pose_problem(pose: Any) -> str | None:
    """Why ``pose`` (raw) is not a rigid transform, or None."""
    if not isinstance(pose, dict):
        return "pose must be a mapping with position and quaternion"
    extra = set(pose) - _POSE_KEYS
    if extra:
        return f"pose: unknown key {sorted(extra)[0]!r} (remove it or check its spelling)"
    pos = pose.get("position", _ORIGIN)
    quat = pose.get("quaternion", _IDENTITY)
    if not isinstance(pos, list) or len(pos) != 3 or any(_bad_number(c) for c in pos):
        return "pose.position must be 3 finite numbers x, y, z (not a rigid transform)"
    if not isinstance(quat, list) or len(quat) != 4 or any(_bad_number(c) for c in quat):
        return "pose.quaternion must be 4 finite numbers x, y, z, w (not a rigid transform)"
    n = math.sqrt(sum(c * c for c in quat))
    if abs(n - 1.0) > 1e-3:
        return f"pose is not a rigid transform: quaternion norm {n:.4g} is not 1 (normalise the quaternion)"
    return None


def _frame_problem(dets: list, where: str, k: int, t: float) -> None:
    """Raise the ArtifactError for the first malformed detection of frame ``k``."""
    for det in dets:
        if not isinstance(det, dict) or not isinstance(det.get("component"), str):
            raise ArtifactError(f"{where}: frame {k} (t={t:g} s): each detection needs a component id and p")
        at = f"{where}: frame {k} (t={t:g} s), component {det['component']}"
        extra = set(det) - _DET_KEYS
        if extra:
            raise ArtifactError(f"{at}: unknown key {sorted(extra)[0]!r} (remove it or check its spelling)")
        if det.get("pose") is not None:
            bad = _pose_problem(det["pose"])
            if bad:
                raise ArtifactError(f"{at}: {bad}")
    raise ArtifactError(f"{where}: frame {k} (t={t:g} s): malformed detections")


def parse_frames(doc: Any, where: str) -> FrameColumns:
    """Check the raw frames of a detections document and return them as columns.

    Errors (ArtifactError, exit 1) name the frame index, its time and the component: a
    probability outside (0, 1) or not finite, frames out of time order, a pose that is
    not a rigid transform, a component listed twice in one frame, an unknown key. The
    number checks run vectorised over all detections at once; the per-detection loop
    only gathers values and checks structure.
    """
    data = doc.get("data") if isinstance(doc, dict) else None
    frames = data.get("frames") if isinstance(data, dict) else None
    if not isinstance(frames, list):
        raise ArtifactError(f"{where}: data.frames: field required (a list of frames, each with t and detections)")
    for name in ("priors", "p_trust"):
        table = data.get(name) or {}
        if isinstance(table, dict):
            for comp, v in table.items():
                bad = _bad_number(v)
                if bad or not 0.0 < v < 1.0:
                    raise ArtifactError(f"{where}: data.{name}.{comp}: {bad or f'{v} is outside (0, 1)'} (give a probability)")
    if data.get("camera") is not None:
        bad = _pose_problem(data["camera"])
        if bad:
            raise ArtifactError(f"{where}: data.camera: {bad}")
    times, frame, comp, p, has, pos, quat, visible = [], [], [], [], [], [], [], []
    last_t = -math.inf
    for k, fr in enumerate(frames):
        if not isinstance(fr, dict):
            raise ArtifactError(f"{where}: frame {k}: expected a mapping with t and detections")
        extra = set(fr) - _FRAME_KEYS
        if extra:
            raise ArtifactError(f"{where}: frame {k}: unknown key {sorted(extra)[0]!r} (remove it or check its spelling)")
        t = fr.get("t")
        bad = _bad_number(t)
        if bad:
            raise ArtifactError(f"{where}: frame {k}: t: {bad} (give the time stamp in s)")
        if t < last_t:
            raise ArtifactError(
                f"{where}: frame {k} (t={t:g} s) comes after t={last_t:g} s: frames out of time order (sort them by t)"
            )
        last_t = t
        times.append(t)
        vis = fr.get("visible")
        if vis is not None and (not isinstance(vis, list) or not all(isinstance(c, str) for c in vis)):
            raise ArtifactError(f"{where}: frame {k} (t={t:g} s): visible must be a list of component ids")
        visible.append(vis)
        dets = fr.get("detections") or []
        if not isinstance(dets, list):
            raise ArtifactError(f"{where}: frame {k} (t={t:g} s): detections must be a list")
        n0 = len(comp)
        try:  # fast path: comprehensions over well-formed detections; lengths are checked by numpy below
            if not all(type(d) is dict and d.keys() <= _DET_KEYS for d in dets):
                raise TypeError
            names = [d["component"] for d in dets]
            poses = [d.get("pose") for d in dets]
            if not all(q is None or (type(q) is dict and q.keys() <= _POSE_KEYS) for q in poses):
                raise TypeError
            pp = [_ORIGIN if q is None else q.get("position", _ORIGIN) for q in poses]
            pq = [_IDENTITY if q is None else q.get("quaternion", _IDENTITY) for q in poses]
        except (TypeError, KeyError):
            _frame_problem(dets, where, k, t)
            raise  # pragma: no cover - _frame_problem always raises
        if not all(type(c) is str and c for c in names):
            c = next(c for c in names if type(c) is not str or not c)
            raise ArtifactError(f"{where}: frame {k} (t={t:g} s): a detection's component must be a string id, got {c!r}")
        comp.extend(names)
        frame.extend([k] * len(dets))
        p.extend([d.get("p") for d in dets])
        has.extend([q is not None for q in poses])
        pos.extend(pp)
        quat.extend(pq)
        if len(set(comp[n0:])) != len(comp) - n0:
            seen: set[str] = set()
            for c in comp[n0:]:
                if c in seen:
                    raise ArtifactError(f"{where}: frame {k} (t={t:g} s), component {c}: detected twice in one frame "
                                        "(merge the detections into one)")
                seen.add(c)

    def at(i: int) -> str:
        return f"{where}: frame {frame[i]} (t={times[frame[i]]:g} s), component {comp[i]}"

    try:
        P = np.asarray(p, dtype=float)
        if any(isinstance(v, bool) or v is None for v in p):
            raise TypeError
    except (TypeError, ValueError):
        i = next(i for i, v in enumerate(p) if _bad_number(v))
        raise ArtifactError(f"{at(i)}: p = {_bad_number(p[i])} (write a probability strictly between 0 and 1)") from None
    bad = ~np.isfinite(P)
    if bad.any():
        i = int(np.argmax(bad))
        raise ArtifactError(f"{at(i)}: p = {_bad_number(p[i])} (write a probability strictly between 0 and 1)")
    bad = ~((P > 0.0) & (P < 1.0))
    if bad.any():
        i = int(np.argmax(bad))
        raise ArtifactError(f"{at(i)}: p = {P[i]:g} is outside (0, 1) (write a probability strictly between 0 and 1)")
    if not all(type(c) is str for c in comp):
        i = next(i for i, c in enumerate(comp) if type(c) is not str)
        raise ArtifactError(f"{where}: frame {frame[i]}: a detection's component must be a string id, got {comp[i]!r}")
    try:  # lengths first (cheap), then a flat fromiter: ~2.5x faster than np.asarray on nested lists
        if set(map(len, pos)) - {3} or set(map(len, quat)) - {4}:
            raise ValueError
        X = np.fromiter(chain.from_iterable(pos), dtype=float, count=3 * len(pos)).reshape(-1, 3)
        Q = np.fromiter(chain.from_iterable(quat), dtype=float, count=4 * len(quat)).reshape(-1, 4)
    except (TypeError, ValueError):
        i = next(i for i in range(len(pos)) if has[i] and _pose_problem({"position": pos[i], "quaternion": quat[i]}))
        raise ArtifactError(f"{at(i)}: {_pose_problem({'position': pos[i], 'quaternion': quat[i]})}") from None
    with np.errstate(over="ignore", invalid="ignore"):  # a huge entry: the norm is inf, refused here
        bad = ~np.isfinite(X).all(axis=1) | ~np.isfinite(Q).all(axis=1) | (np.abs(np.linalg.norm(Q, axis=1) - 1.0) > 1e-3)
    if bad.any():
        i = int(np.argmax(bad))
        raise ArtifactError(f"{at(i)}: {_pose_problem({'position': pos[i], 'quaternion': quat[i]})}")
    return FrameColumns._build(times, frame, comp, P, has, X, Q, visible)


def _load(path: str | Path, fmt: str | None):
    from maintplan_cli.artifacts.io import check_envelope, display, format_of, load_document

    where = display(path)
    p = Path(str(path))
    if str(path) != "-" and format_of(path, fmt) == "json" and p.is_file():
        text = p.read_text(encoding="utf-8", errors="replace")
        try:
            doc = json.loads(text)  # accepts NaN/Infinity, reported with frame and component
        except (json.JSONDecodeError, RecursionError):
            doc = load_document(path, fmt)  # raises the usual one-line syntax error
    else:
        doc = load_document(path, fmt)
    check_envelope(doc, where, "maintplan.detections")
    return doc, where


def read_detections(path: str | Path, fmt: str | None = None) -> Detections:
    """Read a detections artifact: the frame checks of :func:`parse_frames`, then the model.

    NaN and infinity are parsed (JSON ``NaN``/``Infinity``, YAML ``.nan``) so that the
    error names the frame and the component instead of a line of the file.
    """
    from maintplan_cli.artifacts.io import validate_document

    doc, where = _load(path, fmt)
    data = doc.get("data") if isinstance(doc, dict) else None
    if isinstance(data, dict) and data.get("table") is not None:
        from maintplan_cli.artifacts.detection_table import table_columns

        det = validate_document(doc, Detections, where)
        table_columns(det.data.table, where)
        return det
    parse_frames(doc, where)
    return validate_document(doc, Detections, where)


def read_detection_columns(path: str | Path, fmt: str | None = None) -> tuple[Detections, FrameColumns]:
    """Fast reading for large files: the envelope validated by the model with ``frames`` empty,
    the frames checked and returned as columns by :func:`parse_frames`."""
    from maintplan_cli.artifacts.io import validate_document

    doc, where = _load(path, fmt)
    data = doc.get("data") if isinstance(doc, dict) else None
    if isinstance(data, dict) and data.get("table") is not None:
        from maintplan_cli.artifacts.detection_table import table_columns

        det = validate_document(doc, Detections, where)
        return det, table_columns(det.data.table, where)
    cols = parse_frames(doc, where)
    head = dict(doc)
    head["data"] = {**doc["data"], "frames": []}
    return validate_document(head, Detections, where), cols
