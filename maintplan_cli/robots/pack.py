"""Pack a Robot and a PlanningMap into the named records the compiled kernels read.

``RobotModel`` and ``EnvGrid`` are NamedTuples of arrays (numba passes them by field, the
kernels read ``M.srad``, ``E.occ``). All arrays are C-contiguous float64 / int64 (float32 /
uint8 for the grids), so every robot and map shares one compiled specialisation of each
kernel.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

#: planning modes of the kernels
from maintplan_cli.codes import CARTESIAN, JOINT, POINT  # noqa: F401 (re-exported; codes.py holds every mode and stop code)


class RobotModel(NamedTuple):
    """A robot as the kernels see it (n joints, m body spheres)."""

    A: np.ndarray  # (n, 4, 4) fixed transform before joint i        (T_i = A_i J(q_i) B_i)
    B: np.ndarray  # (n, 4, 4) fixed transform after joint i
    axis: np.ndarray  # (n, 3) unit joint axis in the frame after A_i
    jtype: np.ndarray  # (n,) int64: 0 revolute, 1 prismatic
    base: np.ndarray  # (4, 4) robot base in the world
    tool: np.ndarray  # (4, 4) TCP in the flange frame (tool + held part)
    lim: np.ndarray  # (n, 2) joint limits
    sph: np.ndarray  # (m, 7) [kind, frame, t, x, y, z, link]; kind 0 a point in the frame,
    #                  1 at t on the segment origin(frame-1) -> origin(frame)
    srad: np.ndarray  # (m,) sphere radii, m
    pairs: np.ndarray  # (p, 2) int64 sphere pairs checked for self-collision
    info: np.ndarray  # (8,) [mode, ik_iters, ik_tol, ik_lambda, orient, all A_i = I, 0, 0]; mode 0 point
    #                  robot, 1 arm joint space, 2 arm Cartesian (TCP planning with IK)
    w: np.ndarray  # (n,) lever arm of joint j: a bound of |dp| / |dq_j| for any robot point, m
    target: np.ndarray  # (4, 4) TCP orientation held in Cartesian arm planning
    W: np.ndarray  # (m, n) per-sphere lever arms: a bound of |dc_k| / |dq_j| (0 if j does not move k)
    zcut: np.ndarray  # (m,) allowed collision with the mounting surface: sphere k ignores occupied
    #                  voxels whose top face is at or below zcut[k] (NO_CUT: none)


class EnvGrid(NamedTuple):
    """A voxel map as the kernels see it."""

    clear: np.ndarray  # (nx, ny, nz) float32: edt_m - 0.5 res (edt between voxel centres)
    occ: np.ndarray  # (nx, ny, nz) uint8: 1 occupied (unknown included under --unknown occupied)
    origin: np.ndarray  # (3,) m
    res: np.ndarray  # (1,) voxel edge, m
    step: np.ndarray  # (nx, ny, nz) float32: the local ASD stepsize, m
    counters: np.ndarray  # (4,) int64: [state checks, ...]
    margin: np.ndarray  # (1,) --clearance, m: a body is free iff its distance exceeds it



def _f(a, shape=None) -> np.ndarray:
    a = np.ascontiguousarray(np.asarray(a, dtype=np.float64))
    return a.reshape(shape) if shape is not None else a


def self_collision_pairs(robot) -> np.ndarray:
    """Sphere pairs checked for self-collision: links two or more apart (adjacent links
    excluded), minus pairs already touching at the home configuration (touching by
    design, like the wrist spheres of a UR5 - the same rule as an SRDF's "default")."""
    if robot.self_pairs is not None:
        return robot.self_pairs
    if robot.is_point or len(robot.spheres) < 2:
        robot.self_pairs = np.zeros((0, 2), np.int64)
        return robot.self_pairs
    from maintplan_cli.robots.kernels_robot import fk_batch, sphere_centres

    M = robot_model(robot, mode=JOINT, pairs=np.zeros((0, 2), np.int64))
    F = fk_batch(_f(robot.home(), (1, -1)), M)[0]
    C = np.empty((len(robot.spheres), 3))
    sphere_centres(M, F, C)
    link = robot.spheres[:, 6].astype(int)
    i, j = np.triu_indices(len(link), 1)
    far = np.abs(link[i] - link[j]) >= 2
    d = np.linalg.norm(C[i] - C[j], axis=1)
    free = d > robot.sphere_r[i] + robot.sphere_r[j]
    keep = far & free
    robot.self_pairs = np.ascontiguousarray(np.column_stack([i[keep], j[keep]]).astype(np.int64)).reshape(-1, 2)
    return robot.self_pairs


def robot_model(robot, mode: int = JOINT, *, target=None, orient: bool = False, ik_iters: int = 60,
                ik_tol: float = 1e-4, ik_lambda: float = 0.05, pairs=None, self_collision: bool = True) -> RobotModel:
    """The kernels' :class:`RobotModel` of a robot in a planning mode."""
    if robot.is_point:
        mode = POINT
    if pairs is None:
        pairs = self_collision_pairs(robot) if self_collision else np.zeros((0, 2), np.int64)
    info = np.zeros(8)
    info[:5] = [mode, ik_iters, ik_tol, ik_lambda, 1.0 if orient else 0.0]
    S = _static_arrays(robot)
    info[5] = S[12]  # standard DH: skip A_i
    return RobotModel(*S[:9], np.ascontiguousarray(pairs, dtype=np.int64).reshape(-1, 2), info, S[9],
                      _f(np.eye(4) if target is None else target, (4, 4)), S[10], S[11])


def _static_arrays(robot) -> tuple:
    """The arrays of ``M`` that depend on the robot only, memoised on the robot.

    Planning calls ``robot_model`` for every IK and validity query (hundreds per
    sequence); rebuilding the lever arms each time cost seconds. The memo is keyed on
    the identity of the robot's arrays, so ``attach`` (a new robot) or replacing an
    array invalidates it."""
    fields = (robot.A, robot.B, robot.axis, robot.jtype, robot.base, robot.tool, robot.limits, robot.spheres,
              robot.sphere_r)
    key = tuple(id(a) for a in fields)
    memo = robot.__dict__.setdefault("_static_memo", {})
    if key in memo:
        return memo[key]
    n = robot.A.shape[0]
    S = (
        _f(robot.A, (n, 4, 4)),
        _f(robot.B, (n, 4, 4)),
        _f(robot.axis, (n, 3)),
        np.ascontiguousarray(robot.jtype, dtype=np.int64).reshape(n),
        _f(robot.base, (4, 4)),
        _f(robot.tool, (4, 4)),
        _f(robot.limits, (n, 2)),
        _f(robot.spheres, (-1, 7)),
        _f(robot.sphere_r, (-1,)),
        _f(robot.lever_arms(), (-1,)),
        _f(sphere_levers(robot), (len(robot.sphere_r), max(n, 1)) if n else (len(robot.sphere_r), 1)),
        _f(mount_cuts(robot), (-1,)),
        1.0 if n and np.allclose(robot.A, np.eye(4)) else 0.0,
    )
    memo.clear()  # stale keys (replaced arrays) go
    memo[key] = S
    return S


def sphere_levers(robot) -> np.ndarray:
    """(m, n) bound of how fast sphere k moves per radian (or metre) of joint j, m.

    A point on frame f moves with joints 1..f only; its distance to joint j's axis is
    at most the length of the chain of fixed offsets from joint j to frame f
    (sum of |B_i t| for i = j..f and |A_i t| for i = j+1..f) plus its own offset.
    """
    n = robot.A.shape[0]
    m = len(robot.sphere_r)
    if n == 0:
        return np.ones((m, 1))
    a = np.linalg.norm(robot.A[:, :3, 3], axis=1)
    b = np.linalg.norm(robot.B[:, :3, 3], axis=1)
    W = np.zeros((m, n))
    for k, (kind, f, _t, x, y, z, _l) in enumerate(robot.spheres):
        f = int(f)
        off = float(np.linalg.norm([x, y, z])) if kind == 0 else 0.0
        for j in range(min(f, n)):  # 0-based joint j moves frames j+1..n
            if robot.jtype[j] == 1:
                W[k, j] = 1.0
            else:
                W[k, j] = b[j:f].sum() + a[j + 1:f].sum() + off
    return W


def mount_cuts(robot) -> np.ndarray:
    """(m,) the allowed collision of the bodies the mount carries with the surface the robot
    stands on: spheres of the links the first joint alone moves (and of the base) ignore
    occupied voxels whose top face is at or below the base origin's height plus
    ``robot.mount_clearance`` (NO_CUT for every other sphere)."""
    from maintplan_cli.robots.kernels_robot import NO_CUT

    m = len(robot.sphere_r)
    out = np.full(m, NO_CUT)
    if robot.is_point or not robot.mount_links:
        return out
    link = robot.spheres[:, 6].astype(int)
    cut = float(robot.base[2, 3]) + float(robot.mount_clearance)
    out[np.isin(link, list(robot.mount_links))] = cut
    return out


def env_tuple(pmap, clearance: float = 0.0) -> EnvGrid:
    """The kernels' :class:`EnvGrid` of a map; ``clearance`` the margin (m, >= 0)."""
    return EnvGrid(pmap.clear, pmap.occ_u8, _f(pmap.origin, (3,)), np.array([pmap.resolution], np.float64),
                   np.ascontiguousarray(pmap.step, dtype=np.float32), np.zeros(4, np.int64),
                   np.array([float(clearance)], np.float64))
