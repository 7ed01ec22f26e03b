"""Fusing depth frames and point clouds into a voxel map by ray casting (OctoMap's update).

For every scan: the voxel of each end point within ``max_range`` is a hit, every voxel a
ray passes before it is a miss, rays longer than ``max_range`` clear up to it and hit
nothing; each voxel is updated once per scan and a hit wins over a miss (OctoMap's
``computeUpdate``). The update is the log-odds Bayes rule of :mod:`.grid`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from maintplan_cli.errors import InputError
from maintplan_cli.geometry.poses import check_rigid, transform_points


@dataclass
class ScanStats:
    """What one fused scan did."""

    points: int = 0  #: points given
    dropped_nan: int = 0  #: points with a NaN or infinite coordinate, dropped
    occupied_updates: int = 0  #: voxels updated as hits
    free_updates: int = 0  #: voxels updated as misses

    def add(self, other: ScanStats) -> ScanStats:
        return ScanStats(self.points + other.points, self.dropped_nan + other.dropped_nan,
                         self.occupied_updates + other.occupied_updates, self.free_updates + other.free_updates)


def _frame(grid) -> tuple[np.ndarray, np.ndarray]:
    """(shift, k0): coordinates fed to the kernel are ``x - shift``; voxel [0,0,0] has key ``k0``.

    When the origin lies on the resolution lattice (as OctoMap's grid does), world
    coordinates go in unchanged so the keys are OctoMap's; otherwise they are shifted.
    """
    q = grid.origin / grid.resolution
    k0 = np.round(q)
    if np.all(np.abs(q - k0) < 1e-6):
        return np.zeros(3), k0.astype(np.int64)
    return grid.origin.copy(), np.zeros(3, dtype=np.int64)


def _scratch(grid) -> tuple[np.ndarray, np.ndarray]:
    """Per-grid scratch: the mark array (zero between scans) and the touched-voxel list.

    The list holds at most one entry per voxel per scan, so it has the grid's size;
    ``np.empty`` only reserves it, and only the part a scan fills becomes resident memory.
    """
    m = getattr(grid, "_mark", None)
    if m is None or m.shape != grid.shape:
        m = np.zeros(grid.shape, dtype=np.uint8)
        grid._mark = m
        n = int(np.prod(grid.shape))
        grid._touched = np.empty(n, dtype=np.int32 if n < 2**31 else np.int64)
    return m, grid._touched


def integrate_points(grid, points: np.ndarray, sensor_origin, *, max_range: float | None = None) -> ScanStats:
    """Fuse one scan of world points seen from ``sensor_origin`` into ``grid`` (in place).

    Parameters
    ----------
    grid : VoxelGrid
    points : (n, 3) float, world frame, m; rows with NaN/inf are dropped and counted
    sensor_origin : (3,) float, world frame, m
    max_range : float or None
        m; None or <= 0 means unlimited.
    """
    from maintplan_cli.mapping.kernels_raycast import integrate_scan

    pts = np.asarray(points, dtype=np.float64)
    if pts.ndim != 2 or pts.shape[1] != 3:
        raise InputError(f"point cloud: expected (n, 3) points, got shape {list(pts.shape)}")
    o = np.asarray(sensor_origin, dtype=np.float64).reshape(-1)
    if o.shape != (3,) or not np.all(np.isfinite(o)):
        raise InputError("sensor origin: expected 3 finite numbers [x, y, z]")
    good = np.all(np.isfinite(pts), axis=1)
    stats = ScanStats(points=int(len(pts)), dropped_nan=int(len(pts) - np.count_nonzero(good)))
    pts = pts[good]
    if len(pts) == 0:
        return stats
    grid.make_writable()
    mr = -1.0 if max_range is None or not math.isfinite(max_range) or max_range <= 0 else float(max_range)
    shift, k0 = _frame(grid)
    s = grid.sensor
    mark, touched = _scratch(grid)
    n_occ, n_free = integrate_scan(
        grid.log_odds, grid.known, mark, touched, np.ascontiguousarray(pts - shift, dtype=np.float32),
        (o - shift).astype(np.float32), 1.0 / grid.resolution, grid.resolution, k0, mr,
        s.hit_log, s.miss_log, s.min_log, s.max_log)
    stats.occupied_updates, stats.free_updates = int(n_occ), int(n_free)
    return stats


def camera_rays(width: int, height: int, fov_deg: float) -> np.ndarray:
    """(h, w, 3) float ray directions in the camera frame (+z forward, x right, y down), z = 1.

    Pinhole model, horizontal field of view ``fov_deg``, square pixels, principal point at
    the image centre.
    """
    f = 0.5 * width / math.tan(math.radians(fov_deg) / 2.0)
    u = (np.arange(width) + 0.5 - 0.5 * width) / f
    v = (np.arange(height) + 0.5 - 0.5 * height) / f
    uu, vv = np.meshgrid(u, v)
    return np.stack([uu, vv, np.ones_like(uu)], axis=-1)


def depth_to_points(depth: np.ndarray, fov_deg: float, pose: np.ndarray) -> tuple[np.ndarray, int]:
    """World points of a depth frame.

    Parameters
    ----------
    depth : (h, w) float
        z-depth along the camera's +z, m; 0, NaN or inf = no return.
    fov_deg : float
        Horizontal field of view.
    pose : (4, 4) float
        Camera in the world (rigid).

    Returns
    -------
    points : (m, 3) float, world, m
    no_return : int, pixels without a return (dropped)
    """
    T = check_rigid(pose, "sensor pose")
    d = np.asarray(depth, dtype=np.float64)
    if d.ndim != 2:
        raise InputError(f"depth frame: expected a 2-D image, got shape {list(d.shape)}")
    rays = camera_rays(d.shape[1], d.shape[0], fov_deg)
    ok = np.isfinite(d) & (d > 0)
    local = rays[ok] * d[ok][:, None]
    return transform_points(T, local), int(d.size - np.count_nonzero(ok))


def integrate_depth(grid, depth: np.ndarray, fov_deg: float, pose: np.ndarray, *,
                    max_range: float | None = None) -> ScanStats:
    """Fuse one depth frame (see :func:`depth_to_points`) from a camera at ``pose``."""
    T = check_rigid(pose, "sensor pose")
    pts, missing = depth_to_points(depth, fov_deg, T)
    stats = integrate_points(grid, pts, T[:3, 3], max_range=max_range)
    stats.points += missing
    stats.dropped_nan += missing
    return stats
