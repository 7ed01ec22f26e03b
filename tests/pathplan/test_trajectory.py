"""Trajectories as ROS trajectory_msgs/JointTrajectory: fields, sampling rate, and a profile
whose velocities and accelerations agree with its positions (finite differences) and limits."""

from __future__ import annotations

import numpy as np
import pytest

from maintplan_cli.artifacts.paths import Trajectory
from maintplan_cli.pathplan.trajectory import (
    TRAJECTORY_RATE_HZ,
    duration_msg,
    sample,
    speed_profile,
    trajectory_for,
)
from maintplan_cli.robots.load import load_robot


def _path(k=400, dof=6, seed=0):
    rng = np.random.default_rng(seed)
    return np.cumsum(rng.uniform(-0.01, 0.01, (k, dof)), axis=0) + np.linspace(0, 1.5, k)[:, None]


def _secs(d):
    return d["sec"] + d["nanosec"] * 1e-9


@pytest.mark.parametrize("Q", [_path(), _path(2), np.array([[0.0, 0, 0], [0.3, 0.1, 0]])], ids=["dense", "2", "line"])
def test_profile_is_consistent_with_its_positions_and_limits(Q):
    vmax, amax = np.full(Q.shape[1], 1.0), np.full(Q.shape[1], 2.0)
    p = speed_profile(Q, vmax, amax)
    h = 1e-4
    t = np.arange(0, p.duration, h)
    pos, vel, acc = sample(p, t)
    # every sampled position lies on the polyline; velocities are the positions' derivative
    fd = np.diff(pos, axis=0) / h
    mid = 0.5 * (vel[1:] + vel[:-1])
    assert np.percentile(np.abs(fd - mid), 99) < 1e-3
    assert np.all(np.abs(vel) <= vmax * (1 + 1e-6)) and np.all(np.abs(acc) <= amax * (1 + 1e-6))
    np.testing.assert_allclose(sample(p, [0.0])[0][0], Q[0])
    np.testing.assert_allclose(sample(p, [p.duration])[0][0], Q[-1], atol=1e-9)
    np.testing.assert_allclose(sample(p, [0.0, p.duration])[1], 0, atol=1e-9)  # from rest, to rest


def test_rest_to_rest_segment_peaks_in_the_middle():
    p = speed_profile(np.array([[0.0], [0.5]]), 10.0, 2.0)  # accel-limited: T = 2 sqrt(0.5 / 2) = 1 s
    assert p.duration == pytest.approx(1.0)
    pos, vel, acc = sample(p, [0.25, 0.5, 0.75])
    np.testing.assert_allclose(pos[:, 0], [0.0625, 0.25, 0.4375])
    np.testing.assert_allclose(vel[:, 0], [0.5, 1.0, 0.5])
    np.testing.assert_allclose(acc[[0, 2], 0], [2.0, -2.0])


def test_joint_trajectory_message_fields_and_rate():
    robot = load_robot("ur5")
    Q = _path(3000, 6, seed=3) * 0.5  # a dense smoothed path: thousands of knots
    traj = trajectory_for(robot, Q)
    Trajectory.model_validate(traj)  # the artifact's model (strict: no other fields)
    assert traj["joint_names"] == list(robot.joint_names) and len(traj["joint_names"]) == 6
    pts = traj["points"]
    times = np.array([_secs(p["time_from_start"]) for p in pts])
    duration = speed_profile(Q, robot.max_velocity, robot.max_acceleration).duration
    assert times[0] == 0 and times[-1] == pytest.approx(duration, abs=1e-9) and np.all(np.diff(times) > 0)
    assert len(pts) <= duration * TRAJECTORY_RATE_HZ + 2 < len(Q) / 10
    assert np.all(np.diff(times)[:-1] == pytest.approx(1 / TRAJECTORY_RATE_HZ))
    for p in pts:
        assert set(p) == {"positions", "velocities", "accelerations", "effort", "time_from_start"}
        assert len(p["positions"]) == len(p["velocities"]) == len(p["accelerations"]) == 6
        assert 0 <= p["time_from_start"]["nanosec"] < 1_000_000_000
    np.testing.assert_allclose(pts[0]["positions"], Q[0], atol=1e-9)
    np.testing.assert_array_equal(pts[-1]["positions"], np.round(Q[-1], 9))


def test_duration_message():
    assert duration_msg(0) == {"sec": 0, "nanosec": 0}
    assert duration_msg(2.5) == {"sec": 2, "nanosec": 500_000_000}
    assert duration_msg(0.999999999999) == {"sec": 1, "nanosec": 0}


def test_sphere_robot_moves_x_y_z():
    traj = trajectory_for(load_robot("sphere:0.02"), np.array([[0.0, 0, 0], [0.1, 0, 0], [0.1, 0.1, 0]]))
    assert traj["joint_names"] == ["x", "y", "z"]
    assert traj["points"][-1]["positions"] == [0.1, 0.1, 0.0]


def test_rest_to_rest_segment_cruises_at_its_speed_limit():
    p = speed_profile(np.array([[0.0], [2.0]]), 1.0, 2.0)  # 0.5 s up to 1 m/s, 1.5 s cruise, 0.5 s down
    assert p.duration == pytest.approx(2.5)
    pos, vel, acc = sample(p, [0.25, 1.25, 2.25, 2.5])
    np.testing.assert_allclose(pos[:, 0], [0.0625, 1.0, 1.9375, 2.0])
    np.testing.assert_allclose(vel[:, 0], [0.5, 1.0, 0.5, 0.0], atol=1e-12)
    np.testing.assert_allclose(acc[:3, 0], [2.0, 0.0, -2.0])
