"""Pack a Robot and a PlanningMap into the array tuples the compiled kernels read.

All arrays are C-contiguous float64 / int64 (float32 / uint8 for the grids), so every
robot and map shares one compiled specialisation of each kernel.
"""

from __future__ import annotations

import numpy as np

#: planning modes of the kernels
from maintplan_cli.codes import CARTESIAN, JOINT, POINT  # noqa: F401 (re-exported; codes.py holds every mode and stop code)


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
                ik_tol: float = 1e-4, ik_lambda: float = 0.05, pairs=None, self_collision: bool = True, stage2: bool = True) -> tuple:
    """The model tuple ``M`` of :mod:`kernels_robot` (see its docstring for the layout).

    ``stage2=False`` drops the boxes: a sphere that fails stage 1 is a collision (the
    pure sphere rule of ../shared/data/scenes/README.md).
    """
    if robot.is_point:
        mode = POINT
    if pairs is None:
        pairs = self_collision_pairs(robot) if self_collision else np.zeros((0, 2), np.int64)
    info = np.zeros(8)
    info[:5] = [mode, ik_iters, ik_tol, ik_lambda, 1.0 if orient else 0.0]
    S = _static_arrays(robot, stage2)
    info[5] = S[15]  # standard DH: skip A_i
    return (*S[:9], np.ascontiguousarray(pairs, dtype=np.int64).reshape(-1, 2), *S[9:13], info, S[13],
            _f(np.eye(4) if target is None else target, (4, 4)), S[14])


def _static_arrays(robot, stage2: bool) -> tuple:
    """The arrays of ``M`` that depend on the robot only, memoised on the robot.

    Planning calls ``robot_model`` for every IK and validity query (hundreds per
    sequence); rebuilding the lever arms each time cost seconds. The memo is keyed on
    the identity of the robot's arrays, so ``attach`` (a new robot) or replacing an
    array invalidates it."""
    fields = (robot.A, robot.B, robot.axis, robot.jtype, robot.base, robot.tool, robot.limits, robot.spheres,
              robot.sphere_r, robot.box_pose, robot.box_half, robot.box_frame, robot.box_link)
    key = (bool(stage2), *(id(a) for a in fields))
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
        _f(robot.box_pose, (-1, 4, 4)),
        _f(robot.box_half, (-1, 3)),
        np.ascontiguousarray(robot.box_frame, dtype=np.int64).reshape(-1),
        np.ascontiguousarray(robot.link_box if stage2 else -np.ones(n + 2), dtype=np.int64),
        _f(robot.lever_arms(), (-1,)),
        _f(sphere_levers(robot), (len(robot.sphere_r), max(n, 1)) if n else (len(robot.sphere_r), 1)),
        1.0 if n and np.allclose(robot.A, np.eye(4)) else 0.0,
    )
    memo.clear()  # stale keys (replaced arrays) go; both stage2 variants are rebuilt on demand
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


def env_tuple(pmap) -> tuple:
    """The env tuple ``E``: clearance, occupancy, origin, resolution, local step."""
    return (pmap.clear, pmap.occ_u8, _f(pmap.origin, (3,)), np.array([pmap.resolution], np.float64),
            np.ascontiguousarray(pmap.step, dtype=np.float32), np.zeros(4, np.int64))
