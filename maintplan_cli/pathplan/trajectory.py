"""Time parameterisation of a smoothed path under velocity and acceleration limits, and the
trajectory as ROS ``trajectory_msgs/JointTrajectory`` serialises it.

The path (k, dof) is followed at a path speed ``v(s)`` on the arc parameter s with
per-segment limits: ``v <= min_j vmax_j / |dq_j/ds|`` and ``|dv/dt| <= min_j
amax_j / |dq_j/ds|``; a forward and a backward pass (v = 0 at both ends) give the
fastest profile under these limits on the polyline (the classic two-pass rule of
time-optimal path parameterisation, applied per vertex). Within a segment the path
acceleration is constant (``v^2`` linear in s), so the profile can be evaluated at any
time exactly; a segment travelled from and to rest accelerates, cruises at its speed limit
(if it gets there) and brakes.

Sampling
--------
A smoothed path has a knot every voxel or so (thousands for a long arm motion), far more
than a controller needs: the trajectory is sampled at :data:`TRAJECTORY_RATE_HZ` (every
0.05 s of motion, plus the end), each point with positions, velocities and accelerations
of the profile at that time, so a controller's spline through the points follows the
checked path. A 1 s motion has 21 points. The rate is recorded in the paths artifact's
``params`` (``trajectory_rate_hz``).

Output is exactly the fields of ``trajectory_msgs/JointTrajectory`` (without its header):
``joint_names`` and ``points[]`` of ``JointTrajectoryPoint`` {``positions``,
``velocities``, ``accelerations``, ``effort`` (empty), ``time_from_start`` {``sec``,
``nanosec``}} (ROS 2's ``builtin_interfaces/Duration``), so ``rosidl``'s
``set_message_fields`` or rosbridge take it as it is.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: a sphere robot (a free-flying tool point) moves at most this fast, m/s and m/s^2
POINT_VMAX, POINT_AMAX = 0.25, 1.0
#: trajectory points per second of motion (ROS controllers interpolate between them)
TRAJECTORY_RATE_HZ = 20.0


@dataclass(frozen=True)
class Profile:
    """The path-speed profile on a polyline: per knot time and speed, per segment length,
    unit direction (dq/ds) and path acceleration (constant within a segment)."""

    Q: np.ndarray  # (k, dof) knots
    t: np.ndarray  # (k,) time at each knot, s
    v: np.ndarray  # (k,) path speed at each knot
    ds: np.ndarray  # (k-1,) segment lengths
    direction: np.ndarray  # (k-1, dof) unit directions (0 for zero-length segments)
    accel: np.ndarray  # (k-1,) path acceleration within each segment (rest to rest: the |a| of both ramps)
    bang: np.ndarray  # (k-1,) bool: travelled from rest to rest (accelerate, cruise at vpeak, brake)
    vpeak: np.ndarray  # (k-1,) the cruise speed of a rest-to-rest segment

    @property
    def duration(self) -> float:
        return float(self.t[-1]) if len(self.t) else 0.0


def speed_profile(Q, vmax, amax) -> Profile:
    """The two-pass time-optimal profile of a (k, dof) polyline (see the module notes)."""
    Q = np.asarray(Q, float)
    k = len(Q)
    if k < 2:
        z = np.zeros(0)
        return Profile(Q, np.zeros(k), np.zeros(k), z, np.zeros((0,) + Q.shape[1:]), z, z.astype(bool), z)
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
    bang = (vm < 1e-9) & (ds > 0)
    dt = np.where(ds > 0, ds / np.maximum(vm, 1e-9), 0.0)
    # rest to rest (a two-knot path): accelerate, cruise at the segment's speed limit if it is
    # reached, brake (a trapezoid; bang-bang when the limit is not reached)
    vpeak = np.where(bang, np.minimum(np.sqrt(aseg * ds), vseg), 0.0)
    vpk = np.maximum(vpeak, 1e-12)
    dt = np.where(bang, 2 * vpk / aseg + (ds - vpk**2 / aseg) / vpk, dt)
    t = np.concatenate(([0.0], np.cumsum(dt)))
    accel = np.where(bang, aseg, (v[1:] ** 2 - v[:-1] ** 2) / (2 * ds_safe))
    return Profile(Q, t, v, ds, dq / ds_safe[:, None], accel, bang, vpeak)


def time_parameterize(Q, vmax, amax) -> tuple[np.ndarray, np.ndarray]:
    """(k, dof) positions -> (time_from_start (k,), velocities (k, dof)) at the knots (a knot's
    velocity along the mean of its two segments' directions)."""
    p = speed_profile(Q, vmax, amax)
    vel = np.zeros_like(p.Q)
    if len(p.Q) > 2:
        vel[1:-1] = p.v[1:-1, None] * 0.5 * (p.direction[1:] + p.direction[:-1])
    return p.t, vel


def sample(p: Profile, times) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Positions, velocities and accelerations (each (n, dof)) of the profile at ``times`` (s)."""
    T = np.clip(np.asarray(times, float), 0.0, p.duration)
    dof = p.Q.shape[1]
    if len(p.Q) < 2 or p.duration <= 0:
        q0 = p.Q[:1] if len(p.Q) else np.zeros((1, dof))
        return np.repeat(q0, len(T), 0), np.zeros((len(T), dof)), np.zeros((len(T), dof))
    seg = np.clip(np.searchsorted(p.t, T, side="right") - 1, 0, len(p.ds) - 1)
    tau = T - p.t[seg]
    v0, a, bang = p.v[seg], p.accel[seg], p.bang[seg]
    # rest to rest: +a for t_acc, cruise at vpeak, -a for the last t_acc
    vpk = p.vpeak[seg]
    t_acc = np.where(bang, vpk / np.where(a > 0, a, 1.0), 0.0)
    rest = (p.t[seg + 1] - p.t[seg]) - tau  # time left in the segment
    ramp_up, ramp_down = tau < t_acc, rest < t_acc
    s_bang = np.where(ramp_up, 0.5 * a * tau**2,
                      np.where(ramp_down, p.ds[seg] - 0.5 * a * rest**2, 0.5 * vpk * t_acc + vpk * (tau - t_acc)))
    v_bang = np.where(ramp_up, a * tau, np.where(ramp_down, a * rest, vpk))
    a_bang = np.where(ramp_up, a, np.where(ramp_down, -a, 0.0))
    s = np.where(bang, s_bang, v0 * tau + 0.5 * a * tau**2)
    sd = np.where(bang, v_bang, v0 + a * tau)
    sdd = np.where(bang, a_bang, a)
    s = np.clip(s, 0.0, p.ds[seg])
    d = p.direction[seg]
    return p.Q[seg] + s[:, None] * d, sd[:, None] * d, sdd[:, None] * d


def sample_times(duration: float, rate_hz: float = TRAJECTORY_RATE_HZ) -> np.ndarray:
    """0, 1/rate, 2/rate, ... and the end (a last step shorter than half a period is merged)."""
    n = int(np.floor(duration * rate_hz + 1e-9))
    t = np.arange(n + 1) / rate_hz
    if duration - t[-1] < 0.5 / rate_hz and len(t) > 1:
        t = t[:-1]
    return np.append(t, duration) if duration > 0 else np.zeros(1)


def duration_msg(t: float) -> dict:
    """``builtin_interfaces/Duration`` {sec, nanosec} of t >= 0 s (nanosec in [0, 1e9))."""
    ns = int(round(float(t) * 1e9))
    return {"sec": ns // 1_000_000_000, "nanosec": ns % 1_000_000_000}


def limits_for(robot) -> tuple[list[str], np.ndarray, np.ndarray]:
    """Joint names and velocity / acceleration limits of a robot (a sphere robot: x, y, z)."""
    if robot.is_point:
        return ["x", "y", "z"], np.full(3, POINT_VMAX), np.full(3, POINT_AMAX)
    names = robot.joint_names or [f"joint_{i + 1}" for i in range(robot.dof)]
    vmax = robot.max_velocity if robot.max_velocity is not None else np.full(robot.dof, 1.0)
    amax = robot.max_acceleration if robot.max_acceleration is not None else np.full(robot.dof, 2.0)
    return list(names), np.asarray(vmax, float), np.asarray(amax, float)


def trajectory_for(robot, SQ, rate_hz: float = TRAJECTORY_RATE_HZ) -> dict:
    """The JointTrajectory of a robot's smoothed path (a sphere robot's joints: x, y, z)."""
    names, vmax, amax = limits_for(robot)
    p = speed_profile(SQ, vmax, amax)
    t = sample_times(p.duration, rate_hz)
    pos, vel, acc = sample(p, t)
    if len(p.Q):
        pos[-1] = p.Q[-1]  # the goal exactly, as planned
    points = [{"positions": np.round(pos[i], 9).tolist(), "velocities": np.round(vel[i], 9).tolist(),
               "accelerations": np.round(acc[i], 9).tolist(), "effort": [], "time_from_start": duration_msg(t[i])}
              for i in range(len(t))]
    return {"joint_names": names, "points": points}
