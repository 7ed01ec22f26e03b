"""Poses: ``position: [x, y, z]`` (m) and ``quaternion: [x, y, z, w]`` (scalar last).

The convention is the one of ROS and ``scipy.spatial.transform.Rotation``. The
assembly-to-world placement used by fuse, sequence, pathplan and compile-dsl goes
through :func:`to_world` only. The pose as it stands in files is the model
``maintplan_cli.artifacts.common.Pose``; this module is numpy only.
"""

from __future__ import annotations

import numpy as np

from maintplan_cli.errors import InputError
from maintplan_cli.geometry.tol import DEFAULT


def pose_matrix(position, quaternion=(0.0, 0.0, 0.0, 1.0)) -> np.ndarray:
    """(4, 4) transform from a position and an [x, y, z, w] quaternion."""
    x, y, z, w = (float(c) for c in quaternion)
    n = np.sqrt(x * x + y * y + z * z + w * w)
    x, y, z, w = x / n, y / n, z / n, w / n
    T = np.eye(4)
    T[:3, :3] = [
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ]
    T[:3, 3] = position
    return T


def check_rigid(T: np.ndarray, where: str, tol: float = DEFAULT.rigid) -> np.ndarray:
    """Raise InputError unless ``T`` is a (4, 4) rigid transform (orthonormal, det +1)."""
    T = np.asarray(T, dtype=float)
    if T.shape != (4, 4) or not np.all(np.isfinite(T)):
        raise InputError(f"{where}: expected a finite 4x4 transform")
    R = T[:3, :3]
    if not np.allclose(R @ R.T, np.eye(3), atol=max(tol, 1e-6) * 1e3) or abs(np.linalg.det(R) - 1) > 1e-3:
        raise InputError(f"{where}: not a rigid transform (rotation part is not orthonormal with det +1)")
    if not np.allclose(T[3], [0, 0, 0, 1]):
        raise InputError(f"{where}: last row must be [0, 0, 0, 1]")
    return T


def transform_points(T: np.ndarray, pts: np.ndarray) -> np.ndarray:
    """Apply (4, 4) ``T`` to (n, 3) points."""
    pts = np.asarray(pts, dtype=float)
    return pts @ T[:3, :3].T + T[:3, 3]


def transform_dirs(T: np.ndarray, dirs: np.ndarray) -> np.ndarray:
    """Rotate (n, 3) directions by the rotation part of ``T``."""
    return np.asarray(dirs, dtype=float) @ T[:3, :3].T


def to_world(placement, position, direction=None):
    """Symbolic pose in the assembly frame -> world frame (the one place this happens).

    ``placement`` is the assembly's pose in the world (anything with ``matrix()``, such
    as an ``artifacts.common.Pose``) or None for the identity. Returns
    ``(position_world, direction_world)``; ``direction`` may be None.
    """
    T = np.eye(4) if placement is None else placement.matrix()
    p = transform_points(T, np.atleast_2d(position))[0]
    d = None if direction is None else transform_dirs(T, np.atleast_2d(direction))[0]
    return p, d
