"""The columnar form of ``maintplan.detections`` (``data.table``): checking and building it.

A 1,000-frame log of 100 components holds ~10^5 detections; as one JSON mapping each
it takes most of ``maintplan fuse``'s time just to parse. The table stores the same
columns as zlib+base64 arrays (:mod:`.arrays`), checked here with numpy; errors name
the frame and the component exactly as for the row form.
"""

from __future__ import annotations

import numpy as np

from maintplan_cli.artifacts.arrays import encode_array
from maintplan_cli.artifacts.detections import DetectionTable, FrameColumns
from maintplan_cli.errors import ArtifactError


def _column(enc, name: str, where: str, shape: tuple, dtype) -> np.ndarray:
    try:
        arr = enc.to_numpy()
    except ValueError as exc:
        raise ArtifactError(f"{where}: data.table.{name}: {exc}") from None
    if arr.ndim != len(shape) or any(s is not None and a != s for a, s in zip(arr.shape, shape)):
        raise ArtifactError(f"{where}: data.table.{name}: shape {list(arr.shape)}, expected {list(shape)}")
    return arr.astype(dtype, copy=False)


def table_columns(table: DetectionTable, where: str) -> FrameColumns:
    """Check a detection table and return its columns (ArtifactError naming frame and component)."""
    t = _column(table.t, "t", where, (None,), float)
    T = len(t)
    frame = _column(table.frame, "frame", where, (None,), np.int64)
    K = len(frame)
    comp = _column(table.component, "component", where, (K,), np.int64)
    p = _column(table.p, "p", where, (K,), float)
    pose = _column(table.pose, "pose", where, (K, 7), float) if table.pose is not None else np.full((K, 7), np.nan)
    names = table.components
    bad = ~np.isfinite(t)
    if bad.any():
        k = int(np.argmax(bad))
        raise ArtifactError(f"{where}: frame {k}: t: {t[k]} is not finite (give the time stamp in s)")
    back = np.flatnonzero(np.diff(t) < 0)
    if back.size:
        k = int(back[0]) + 1
        raise ArtifactError(
            f"{where}: frame {k} (t={t[k]:g} s) comes after t={t[k - 1]:g} s: frames out of time order (sort them by t)"
        )
    if K and (frame.min() < 0 or frame.max() >= T or np.any(np.diff(frame) < 0)):
        raise ArtifactError(f"{where}: data.table.frame: indices must be non-decreasing and below {T} (the frame count)")
    if K and (comp.min() < 0 or comp.max() >= len(names)):
        raise ArtifactError(f"{where}: data.table.component: indices must be below {len(names)} (the components list)")

    def at(i: int) -> str:
        return f"{where}: frame {frame[i]} (t={t[frame[i]]:g} s), component {names[comp[i]]}"

    bad = ~np.isfinite(p)
    if bad.any():
        i = int(np.argmax(bad))
        raise ArtifactError(f"{at(i)}: p = {p[i]} is not finite (write a probability strictly between 0 and 1)")
    bad = ~((p > 0.0) & (p < 1.0))
    if bad.any():
        i = int(np.argmax(bad))
        raise ArtifactError(f"{at(i)}: p = {p[i]:g} is outside (0, 1) (write a probability strictly between 0 and 1)")
    has = ~np.isnan(pose).all(axis=1)
    with np.errstate(over="ignore", invalid="ignore"):  # a huge entry: the norm is inf, refused below
        norm = np.linalg.norm(pose[:, 3:], axis=1)
    bad = has & (~np.isfinite(pose).all(axis=1) | (np.abs(norm - 1.0) > 1e-3))
    if bad.any():
        i = int(np.argmax(bad))
        raise ArtifactError(f"{at(i)}: pose is not a rigid transform (finite position, unit quaternion; norm {norm[i]:.4g})")
    key = frame * max(len(names), 1) + comp
    if K and np.unique(key).size != K:
        _, first = np.unique(key, return_index=True)
        dup = int(np.setdiff1d(np.arange(K), first)[0])
        raise ArtifactError(f"{at(dup)}: detected twice in one frame (merge the detections into one)")
    visible = table.visible if table.visible is not None else [None] * T
    if len(visible) != T:
        raise ArtifactError(f"{where}: data.table.visible: {len(visible)} entries for {T} frames")
    position = np.where(has[:, None], pose[:, :3], 0.0)
    quaternion = np.where(has[:, None], pose[:, 3:], np.array([0.0, 0.0, 0.0, 1.0]))
    return FrameColumns(times=t, frame=frame, component=[names[i] for i in comp], p=p, has_pose=has,
                        position=position, quaternion=quaternion, visible=list(visible))


def make_table(frames: list[dict]) -> DetectionTable:
    """A table from row-form frames (dicts or ``Frame`` models): what ``simulate-detections --table`` writes."""
    names: dict[str, int] = {}
    t, fr, comp, p, pose, visible = [], [], [], [], [], []
    for k, f in enumerate(frames):
        f = f if isinstance(f, dict) else f.model_dump()
        t.append(f["t"])
        visible.append(f.get("visible"))
        for d in f.get("detections", []):
            fr.append(k)
            comp.append(names.setdefault(d["component"], len(names)))
            p.append(d["p"])
            q = d.get("pose")
            if q is None:
                pose.append([np.nan] * 7)
            else:
                q = q if isinstance(q, dict) else q.model_dump()
                pose.append([*q["position"], *q["quaternion"]])
    return DetectionTable(
        components=list(names), t=encode_array(np.asarray(t, dtype=np.float64)),
        frame=encode_array(np.asarray(fr, dtype=np.int32)), component=encode_array(np.asarray(comp, dtype=np.int32)),
        p=encode_array(np.asarray(p, dtype=np.float64)),
        pose=encode_array(np.asarray(pose, dtype=np.float64).reshape(-1, 7)),
        visible=None if all(v is None for v in visible) else visible,
    )
