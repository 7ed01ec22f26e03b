"""Arms: Cartesian planning with IK per node, joint-space planning, trajectories."""

from __future__ import annotations

import numpy as np
import pytest

from maintplan_cli.pathplan.collision import CollisionChecker
from maintplan_cli.pathplan.planner import PlanOptions, plan_path
from maintplan_cli.pathplan.robots import load_robot
from maintplan_cli.pathplan.trajectory import time_parameterize
from maintplan_cli.pathplan.world import build_map


@pytest.fixture(scope="module")
def scene():
    occ = np.zeros((40, 40, 40), bool)
    occ[:, :, :5] = True  # a table below z = 0
    occ[26:31, 18:22, 5:17] = True  # a block between the two TCP positions
    return build_map(occ, [-0.8, -0.8, -0.2], 0.04), load_robot("ur5").attach(length=0.1)


@pytest.mark.parametrize("planner", ["astar", "birrt"])
def test_cartesian_arm_nodes_are_ik_solutions(scene, planner):
    pm, r = scene
    down = [1.0, 0.0, 0.0, 0.0]  # quaternion x, y, z, w: the tool points down
    a, b = [0.35, -0.3, 0.3], [0.35, 0.3, 0.3]
    res = plan_path(pm, r, a + down, b + down, PlanOptions(planner=planner, space="cartesian", time_limit=5.0),
                    np.random.default_rng(1))
    np.testing.assert_allclose(r.fk(res.raw_q)[:, :3, 3], res.raw, atol=2e-4)  # every node reached by IK
    assert np.linalg.norm(res.raw[0] - a) <= 0.02 and np.linalg.norm(res.raw[-1] - b) <= 0.02
    cc = CollisionChecker(pm, r)
    assert cc.check_motion(res.raw_q) and cc.check_motion(res.smoothed_q)


def test_joint_space_arm(scene):
    pm, r = scene
    down = np.diag([1.0, -1.0, -1.0])
    qa = r.ik(np.r_[np.c_[down, [0.35, -0.3, 0.3]], [[0, 0, 0, 1]]])
    qb = r.ik(np.r_[np.c_[down, [0.35, 0.3, 0.3]], [[0, 0, 0, 1]]], qa)
    res = plan_path(pm, r, qa, qb, PlanOptions(planner="birrt", space="joint"), np.random.default_rng(0))
    np.testing.assert_allclose(res.smoothed_q[[0, -1]], [qa, qb])
    assert CollisionChecker(pm, r).check_motion(res.smoothed_q)


def test_time_parameterisation_respects_limits():
    Q = np.cumsum(np.random.default_rng(0).uniform(-0.05, 0.05, (60, 6)), axis=0)
    vmax, amax = np.full(6, 1.0), np.full(6, 2.0)
    t, v = time_parameterize(Q, vmax, amax)
    assert t[0] == 0 and np.all(np.diff(t) >= 0)
    dt = np.diff(t)
    qd = np.diff(Q, axis=0) / np.where(dt > 0, dt, 1)[:, None]
    assert np.all(np.abs(qd) <= vmax * (1 + 1e-6))
    np.testing.assert_allclose(v[[0, -1]], 0)
