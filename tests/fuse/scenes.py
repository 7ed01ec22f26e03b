"""Tiny hand-checked assemblies for the fuse tests: boxes on a base, a cover, an overhang."""

from __future__ import annotations

import numpy as np
import trimesh

from maintplan_cli.artifacts.detections import DetectionsData
from maintplan_cli.artifacts.mpset import MPSetData
from maintplan_cli.fuse.visibility import CameraModel


def box(lo, hi):
    return trimesh.creation.box(bounds=np.array([lo, hi], dtype=float))


BASE = box([-0.1, -0.1, 0.0], [0.1, 0.1, 0.02])
BLOCK = box([-0.03, -0.03, 0.02], [0.03, 0.03, 0.06])
COVER = box([-0.05, -0.05, 0.08], [0.05, 0.05, 0.09])  # a plate above the block
BAR = box([-0.045, -0.01, 0.07], [-0.02, 0.01, 0.08])  # an overhang beside the camera's line of sight


def camera_looking(at, eye, fov_deg=None) -> CameraModel:
    """Camera at ``eye`` whose +z points at ``at``."""
    eye, at = np.asarray(eye, float), np.asarray(at, float)
    z = at - eye
    z /= np.linalg.norm(z)
    helper = np.array([0.0, 0.0, 1.0]) if abs(z[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
    x = np.cross(helper, z)
    x /= np.linalg.norm(x)
    T = np.eye(4)
    T[:3, :3] = np.column_stack([x, np.cross(z, x), z])
    T[:3, 3] = eye
    return CameraModel(T, fov_deg)


TOP = camera_looking([0, 0, 0.04], [0, 0, 0.5])
SIDE = camera_looking([0, 0, 0.04], [0.5, 0, 0.04])


def prim(comp, op="pull", tool="gr.2f", approach=(0, 0, 0.06), direction=(0, 0, 1), requires=(), pre="fits"):
    d = 0.05
    target = [a + d * b for a, b in zip(approach, direction)]
    return {
        "id": f"{op}:{comp}", "op": op, "component": comp, "tool": tool, "pre": pre,
        "post": "free" if op == "pull" else "fits",
        "pose": {"approach": list(approach), "direction": list(direction), "distance": d, "target": target},
        "requires": list(requires),
    }


def mpset(*prims, target="block") -> MPSetData:
    return MPSetData.model_validate({"target": target, "primitives": list(prims)})


def seen_by_all(ids, frames=5, p=0.9) -> DetectionsData:
    return DetectionsData.model_validate(
        {"frames": [{"t": 0.1 * k, "detections": [{"component": c, "p": p} for c in ids]} for k in range(frames)]}
    )
