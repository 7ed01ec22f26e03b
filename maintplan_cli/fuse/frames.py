"""Detection frames -> the dense (T, N) matrix of the filter, and the detected poses.

Per frame and component there are three cases (issue 5, "visibility-aware updates"):

* detected: the detection's P(C_i | z_t);
* visible but not detected: a miss, updated with ``p_miss``;
* not visible (out of view or occluded): no update, NaN in the matrix.

Detections of components that are not in the assembly are counted and ignored. A
detection counts even when its frame's ``visible`` list omits the component.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from itertools import repeat

import numpy as np

from maintplan_cli.artifacts.detections import DetectionsData, FrameColumns


@dataclass
class DenseFrames:
    """``P``: (T, N) float, NaN = no update; ``times``: (T,) float s; ``ids``: the N component ids.

    ``poses[i]``: detected poses of component i as arrays (frame index (k,), p (k,),
    position (k, 3), quaternion (k, 4)).
    ``unknown``: detections per component id that is not in the assembly.
    """

    ids: list[str]
    times: np.ndarray
    P: np.ndarray
    poses: dict[int, tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]] = field(default_factory=dict)
    unknown: dict[str, int] = field(default_factory=dict)
    misses: int = 0


def dense_frames(data: DetectionsData | FrameColumns, ids: list[str], p_miss: float) -> DenseFrames:
    """Build the filter input from detection frames.

    Parameters
    ----------
    data : the detections (checked: probabilities in (0, 1), frames in order), as the
        model or as the columns of ``read_detection_columns``
    ids : the assembly's component ids; column order of ``P``
    p_miss : P(C_i | z_t) for a component that is visible but not detected, in (0, 1)
    """
    cols = data if isinstance(data, FrameColumns) else FrameColumns.from_data(data)
    index = {c: i for i, c in enumerate(ids)}
    T, N = len(cols.times), len(ids)
    P = np.full((T, N), np.nan)
    for t, vis in enumerate(cols.visible):
        if vis is None:
            P[t] = p_miss
        elif vis:
            P[t, [index[c] for c in vis if c in index]] = p_miss
    seen_mask = ~np.isnan(P)
    idx = np.fromiter(map(index.get, cols.component, repeat(-1)), dtype=np.int64, count=len(cols.component))
    known = idx >= 0
    unknown: dict[str, int] = {}
    if not known.all():
        for c in (cols.component[k] for k in np.nonzero(~known)[0]):
            unknown[c] = unknown.get(c, 0) + 1
    fr, ix = cols.frame[known], idx[known]
    misses = int(seen_mask.sum()) - int(seen_mask[fr, ix].sum())
    P[fr, ix] = cols.p[known]
    poses: dict[int, tuple] = {}
    sel = np.nonzero(known & cols.has_pose)[0]
    if sel.size:
        order = sel[np.argsort(idx[sel], kind="stable")]
        comps = idx[order]
        cuts = np.flatnonzero(np.diff(comps)) + 1
        for group in np.split(order, cuts):
            i = int(idx[group[0]])
            poses[i] = (cols.frame[group], cols.p[group], cols.position[group], cols.quaternion[group])
    return DenseFrames(ids=list(ids), times=cols.times, P=P, poses=poses, unknown=dict(sorted(unknown.items())),
                       misses=misses)
