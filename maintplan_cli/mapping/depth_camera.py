"""A synthetic depth camera: ray casting scene meshes from a pose, with seeded noise.

It lets the CAD + vision fusion of the map be tested and shown without hardware. The
camera looks along its +z with image x right and y down (the scene's ``Camera``
convention); depth is the z-distance in the camera frame, as RGB-D sensors report it.
"""

from __future__ import annotations

import numpy as np

from maintplan_cli.geometry.poses import check_rigid, transform_dirs
from maintplan_cli.mapping.fusion import camera_rays


def render_depth(mesh, pose: np.ndarray, *, width: int = 640, height: int = 480, fov_deg: float = 60.0,
                 max_range: float = 3.0, noise: float = 0.0, rng: np.random.Generator | None = None) -> np.ndarray:
    """(height, width) float64 depth image (m) of ``mesh`` seen from ``pose``; NaN = no return.

    Parameters
    ----------
    mesh : trimesh.Trimesh, world frame (concatenate the scene's meshes first)
    pose : (4, 4) float, camera in the world (rigid)
    max_range : float, m; returns farther than this are dropped (NaN)
    noise : float, m; standard deviation of Gaussian depth noise (needs ``rng`` when > 0)
    rng : numpy Generator from the command's ``--seed``
    """
    T = check_rigid(pose, "camera pose")
    rays = camera_rays(width, height, fov_deg).reshape(-1, 3)
    dirs_cam = rays / np.linalg.norm(rays, axis=1, keepdims=True)
    dirs = transform_dirs(T, dirs_cam)
    origins = np.broadcast_to(T[:3, 3], dirs.shape)
    depth = np.full(width * height, np.nan)
    if len(mesh.faces):
        loc, ray_idx, _ = mesh.ray.intersects_location(origins, dirs, multiple_hits=False)
        if len(ray_idx):
            dist = np.linalg.norm(loc - T[:3, 3], axis=1)
            # z-depth = distance * cos(angle to the optical axis) = distance * dir_cam.z
            z = dist * dirs_cam[ray_idx, 2]
            keep = dist <= max_range
            depth[ray_idx[keep]] = z[keep]
    if noise > 0:
        if rng is None:
            raise ValueError("render_depth: noise > 0 needs an rng (from --seed)")
        ok = np.isfinite(depth)
        depth[ok] += rng.normal(0.0, noise, int(ok.sum()))
        depth[ok & (depth <= 0)] = np.nan
    return depth.reshape(height, width)
