"""Detection frames -> the dense (T, N) matrix of the filter, and the detected poses.

Per frame and component there are three cases (issue 5, "visibility-aware updates"):

* detected: the detection's P(C_i | z_t);
* visible but not detected: a miss, updated with ``p_miss``;
* not visible (out of view or occluded): no update, NaN in the matrix.

Detections of components that are not in the assembly are counted and ignored.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from maintplan_cli.artifacts.detections import DetectionsData


@dataclass
class DenseFrames:
    """``P``: (T, N) float, NaN = no update; ``times``: (T,) float s; ``ids``: the N component ids.

    ``poses[i]``: detected poses of component i as (frame index, p, position (3,), quaternion (4,)).
    ``unknown``: detections per component id that is not in the assembly.
    """

    ids: list[str]
    times: np.ndarray
    P: np.ndarray
    poses: dict[int, list[tuple[int, float, list[float], list[float]]]] = field(default_factory=dict)
    unknown: dict[str, int] = field(default_factory=dict)
    misses: int = 0


def dense_frames(data: DetectionsData, ids: list[str], p_miss: float) -> DenseFrames:
    """Build the filter input from detection frames.

    Parameters
    ----------
    data : the detections (already checked: probabilities in (0, 1), frames in order)
    ids : the assembly's component ids; column order of ``P``
    p_miss : P(C_i | z_t) for a component that is visible but not detected, in (0, 1)
    """
    index = {c: i for i, c in enumerate(ids)}
    T, N = len(data.frames), len(ids)
    P = np.full((T, N), np.nan)
    times = np.fromiter((f.t for f in data.frames), dtype=float, count=T)
    poses: dict[int, list] = {}
    unknown: dict[str, int] = {}
    misses = 0
    all_cols = np.arange(N)
    for t, frame in enumerate(data.frames):
        row = P[t]
        if frame.visible is None:
            vis_cols = all_cols
        else:
            vis_cols = np.fromiter((index[c] for c in frame.visible if c in index), dtype=np.int64)
        row[vis_cols] = p_miss
        detected: set[int] = set()
        for det in frame.detections:
            i = index.get(det.component)
            if i is None:
                unknown[det.component] = unknown.get(det.component, 0) + 1
                continue
            row[i] = det.p  # a detection counts even when the frame's visible list omits it
            detected.add(i)
            if det.pose is not None:
                poses.setdefault(i, []).append((t, det.p, det.pose.position, det.pose.quaternion))
        misses += int(vis_cols.size) - len(detected.intersection(vis_cols.tolist()))
    return DenseFrames(ids=list(ids), times=times, P=P, poses=poses, unknown=dict(sorted(unknown.items())), misses=misses)
