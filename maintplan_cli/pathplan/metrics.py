"""The paper's path metrics (§III.D.3, after [45]), on the planner's raw path and after smoothing."""

from __future__ import annotations

import numpy as np


def path_metrics(path, start, goal) -> dict:
    """length |p| (m), deviation |dp*| = |p| / |goal - start|, smoothness kappa (rad).

    kappa is the total turning angle: the sum over interior vertices of the angle
    between the incoming and outgoing segment (zero-length segments skipped).
    """
    P = np.asarray(path, float).reshape(-1, 3)
    seg = np.diff(P, axis=0)
    L = np.linalg.norm(seg, axis=1)
    length = float(L.sum())
    straight = float(np.linalg.norm(np.asarray(goal, float) - np.asarray(start, float)))
    dev = length / straight if straight > 0 else None
    d = seg[L > 1e-12] / L[L > 1e-12, None]
    kappa = float(np.sum(np.arccos(np.clip(np.sum(d[1:] * d[:-1], axis=1), -1.0, 1.0)))) if len(d) > 1 else 0.0
    return {"length": length, "deviation": dev, "smoothness": kappa}


#: the metrics measured on a path, each also kept for the planner's raw path as ``raw_<name>``
SHAPE_METRICS = ("length", "deviation", "smoothness")


def raw_and_smoothed(raw, smoothed, start, goal) -> dict:
    """``length``, ``deviation``, ``smoothness`` of the smoothed path (what is executed) and
    ``raw_length``, ``raw_deviation``, ``raw_smoothness`` of the planner's own path (the
    lattice or tree path, before shortcutting and the Bezier curve), both against the same
    straight line start -> goal."""
    out = path_metrics(smoothed, start, goal)
    out.update({f"raw_{k}": v for k, v in path_metrics(raw, start, goal).items()})
    return out
