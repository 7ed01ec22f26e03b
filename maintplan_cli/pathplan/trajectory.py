"""Time parameterisation of a smoothed path under velocity and acceleration limits.

The path (k, dof) is followed at a path speed ``v(s)`` on the arc parameter s with
per-segment limits: ``v <= min_j vmax_j / |dq_j/ds|`` and ``|dv/dt| <= min_j
amax_j / |dq_j/ds|``; a forward and a backward pass (v = 0 at both ends) give the
fastest profile under these limits on the polyline (the classic two-pass rule of
time-optimal path parameterisation, applied per vertex). Output is shaped like ROS
``trajectory_msgs/JointTrajectory``: positions, velocities, time_from_start.
"""

from __future__ import annotations

import numpy as np

#: a sphere robot (a free-flying tool point) moves at most this fast, m/s and m/s^2
POINT_VMAX, POINT_AMAX = 0.25, 1.0


def time_parameterize(Q, vmax, amax) -> tuple[np.ndarray, np.ndarray]:
    """(k, dof) positions -> (time_from_start (k,), velocities (k, dof))."""
    Q = np.asarray(Q, float)
    k = len(Q)
    if k < 2:
        return np.zeros(k), np.zeros_like(Q)
    vmax, amax = np.broadcast_to(vmax, Q.shape[1:]), np.broadcast_to(amax, Q.shape[1:])
    dq = np.diff(Q, axis=0)
    ds = np.linalg.norm(dq, axis=1)
    ds_safe = np.where(ds > 0, ds, 1.0)
    u = np.abs(dq) / ds_safe[:, None]  # |dq/ds| per segment
    with np.errstate(divide="ignore"):
        vseg = np.min(np.where(u > 1e-12, vmax / np.maximum(u, 1e-12), np.inf), axis=1)
        aseg = np.min(np.where(u > 1e-12, amax / np.maximum(u, 1e-12), np.inf), axis=1)
    vseg = np.where(np.isfinite(vseg), vseg, 1e3)
    aseg = np.where(np.isfinite(aseg), aseg, 1e3)
    v = np.zeros(k)
    vcap = np.concatenate(([0.0], np.minimum(vseg[:-1], vseg[1:]), [0.0]))
    for i in range(1, k):  # forward: accelerate from rest
        v[i] = min(vcap[i], np.sqrt(v[i - 1] ** 2 + 2 * aseg[i - 1] * ds[i - 1]))
    v[-1] = 0.0
    for i in range(k - 2, -1, -1):  # backward: stop at the end
        v[i] = min(v[i], np.sqrt(v[i + 1] ** 2 + 2 * aseg[i] * ds[i]))
    vm = 0.5 * (v[1:] + v[:-1])
    dt = np.where(ds > 0, ds / np.maximum(vm, 1e-9), 0.0)
    # a segment travelled from and to rest (two-point paths) takes the bang-bang time
    dt = np.where((vm < 1e-9) & (ds > 0), 2 * np.sqrt(ds / aseg), dt)
    t = np.concatenate(([0.0], np.cumsum(dt)))
    vel = np.zeros_like(Q)
    direction = dq / ds_safe[:, None]
    vel[1:-1] = v[1:-1, None] * 0.5 * (direction[1:] + direction[:-1])
    return t, vel


def trajectory_for(robot, SQ) -> dict:
    """The Trajectory fields for a robot's smoothed path (point robot: x, y, z)."""
    if robot.is_point:
        names, vmax, amax = ["x", "y", "z"], POINT_VMAX, POINT_AMAX
    else:
        names = robot.joint_names or [f"joint_{i + 1}" for i in range(robot.dof)]
        vmax = robot.max_velocity if robot.max_velocity is not None else np.full(robot.dof, 1.0)
        amax = robot.max_acceleration if robot.max_acceleration is not None else np.full(robot.dof, 2.0)
    t, vel = time_parameterize(SQ, vmax, amax)
    return {"joint_names": names, "positions": np.round(SQ, 9).tolist(), "velocities": np.round(vel, 9).tolist(),
            "time_from_start": np.round(t, 9).tolist()}
