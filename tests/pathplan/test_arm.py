"""Arms: Cartesian planning with IK per node, joint-space planning, trajectories."""

from __future__ import annotations

import numpy as np
import pytest

from maintplan_cli.pathplan.planner import PlanOptions, plan_path
from maintplan_cli.pathplan.trajectory import time_parameterize
from maintplan_cli.pathplan.world import build_map
from maintplan_cli.robots.collision import CollisionChecker
from maintplan_cli.robots.load import load_robot


@pytest.fixture(scope="module")
def scene():
    occ = np.zeros((40, 40, 40), bool)
    occ[:, :, :5] = True  # a table below z = 0
    occ[26:31, 18:22, 5:17] = True  # a block between the two TCP positions
    return build_map(occ, [-0.8, -0.8, -0.2], 0.04), load_robot("ur5").attach(length=0.1)


@pytest.mark.parametrize("planner", ["astar", "rrt", "birrt"])
def test_cartesian_arm_nodes_are_ik_solutions(scene, planner):
    pm, r = scene
    down = [1.0, 0.0, 0.0, 0.0]  # quaternion x, y, z, w: the tool points down
    a, b = [0.35, -0.3, 0.3], [0.35, 0.3, 0.3]
    res = plan_path(pm, r, a + down, b + down, PlanOptions(planner=planner, space="cartesian", time_limit=5.0),
                    np.random.default_rng(1))
    np.testing.assert_allclose(r.fk(res.raw_q)[:, :3, 3], res.raw, atol=2e-4)  # every node reached by IK
    assert np.linalg.norm(res.raw[0] - a) <= 0.02 and np.linalg.norm(res.raw[-1] - b) <= 0.02
    # A* and bi-RRT end in the goal's oriented IK solution; the plain RRT does where the joint motion
    # from its last node to that solution is free, else (as here) in a position-only solution
    for q in (res.raw_q[-1], res.smoothed_q[-1]) if planner != "rrt" else ():
        np.testing.assert_allclose(r.fk(q[None])[0, :3, :3], np.diag([1.0, -1.0, -1.0]), atol=1e-3)
    cc = CollisionChecker(pm, r)
    assert cc.check_motion(res.raw_q) and cc.check_motion(res.smoothed_q)


def test_joint_space_arm(scene):
    pm, r = scene
    down = np.diag([1.0, -1.0, -1.0])
    from maintplan_cli.pathplan.planner import resolve_state

    qa = r.ik(np.r_[np.c_[down, [0.35, -0.3, 0.3]], [[0, 0, 0, 1]]])
    # the goal's collision-free IK branch nearest to the start's
    qb = resolve_state(r, pm, [0.35, 0.3, 0.3, 1.0, 0.0, 0.0, 0.0], "goal", q_hint=qa, branches=True)[1]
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


def test_cartesian_birrt_short_leg_with_wrist_motion():
    """Regression (valve demo): a 3 cm Cartesian leg between two poses whose joint
    motion is large for its TCP motion (sum of lever arms x |dq| ~ 7x the TCP's).
    A joint-motion bound as the IK-branch test trapped every extension of the start
    tree; the test is now the TCP deviation at the joint-space midpoint."""
    occ = np.zeros((30, 30, 30), bool)
    occ[:, :, :3] = True  # a table below z = 0
    pm, r = build_map(occ, [0.0, -0.6, -0.12], 0.04), load_robot("ur5")
    up = [0.0, 0.0, -0.7071068, 0.7071068]  # the valve leg's tool orientation
    a, b = [0.428, -0.012, 0.2004], [0.45, 0.009012, 0.2]
    res = plan_path(pm, r, a + up, b + up, PlanOptions(planner="birrt", space="cartesian", time_limit=2.0),
                    np.random.default_rng(0))
    assert np.linalg.norm(res.raw[0] - a) <= 0.02 and np.linalg.norm(res.raw[-1] - b) <= 0.02
    from scipy.spatial.transform import Rotation

    for q in (res.raw_q[-1], res.smoothed_q[-1]):  # the leg ends with the goal's orientation
        np.testing.assert_allclose(r.fk(q[None])[0, :3, :3], Rotation.from_quat(up).as_matrix(), atol=1e-3)
    cc = CollisionChecker(pm, r)
    assert cc.check_motion(res.raw_q) and cc.check_motion(res.smoothed_q)
    assert res.metrics["length"] < 0.1  # no detour for a 3 cm leg


def test_pre_approach_tool_points_into_the_part():
    """Regression (valve demo): the pre-approach of a contact pose holds the tool axis
    along -d (into the part, the arm on the open side +d). With the axis along +d the
    wrist sat under the TCP, inside the part's neighbourhood, and the legs between
    pre-approaches were boxed in (bi-RRT failed on a 3 cm leg, detours doubled the length)."""
    from maintplan_cli.geometry.poses import pose_matrix
    from maintplan_cli.pathplan.planner import free_along

    occ = np.zeros((30, 30, 30), bool)
    occ[:, :, :3] = True
    pm, r = build_map(occ, [0.0, -0.6, -0.12], 0.04), load_robot("ur5").attach(length=0.1)
    d = np.array([0.0, 0.0, 1.0])
    cand = free_along(r, pm, [0.45, 0.0, 0.3], d)
    q = r.ik(pose_matrix(cand[:3], cand[3:]))
    F = r.frames(q)[0]
    assert F[-1, :3, 2] @ d < -0.99  # TCP z along -d
    assert F[-2, 2, 3] > F[-1, 2, 3] + 0.05  # the flange lies above the TCP, on the open side


def test_ik_branch_test_accepts_wrist_motion_rejects_flips():
    """The Cartesian RRT's IK-branch test (kernels_rrt._jumped): a 1 cm TCP step whose
    lever-arm motion bound is several times 4 cm (the old rule) is a short motion; the
    same TCP reached with the elbow flipped is a jump."""
    from maintplan_cli.pathplan.kernels_rrt import _jumped
    from maintplan_cli.robots.kernels_robot import motion_bound
    from maintplan_cli.robots.pack import CARTESIAN, robot_model

    r = load_robot("ur5")
    T = np.eye(4)
    T[:3, :3] = np.diag([1.0, -1.0, -1.0])  # tool down
    T[:3, 3] = [0.428, -0.012, 0.25]
    qa = r.ik(T)
    M = robot_model(r, CARTESIAN, target=T)
    n = M.A.shape[0]
    F, P = np.empty((n + 2, 4, 4)), np.empty((n + 2, 4, 4))
    Tb = T.copy()
    Tb[0, 3] += 0.01
    qb = r.ik(Tb, qa, orientation=False)
    xa, xb = T[:3, 3].copy(), Tb[:3, 3].copy()
    assert not _jumped(qa, qb, xa, xb, M, F, P, 0.01)
    assert motion_bound(qa, qb, M) > 0.025  # a lever-arm bound: several times the TCP's 1 cm
    seed = qa.copy()
    seed[1:3] = [-0.5, -1.8]  # another elbow branch
    qf = r.ik(T, seed)
    assert np.abs(qf - qa).max() > 0.5 and np.allclose(r.fk(qf)[0, :3, 3], xa, atol=1e-3)
    assert _jumped(qa, qf, xa, xa, M, F, P, 0.01)


def test_arm_and_point_robot_share_one_compiled_rrt(scene):
    """A pose's translation is a strided view; passed as it is, it made numba compile the
    RRT kernel a second time, inside the next query's time limit (a cold-cache flake)."""
    from maintplan_cli.pathplan import kernels_rrt
    from tests.pathplan.helpers import GOAL, START, wall_map

    pm, r = scene
    down = [1.0, 0.0, 0.0, 0.0]
    plan_path(pm, r, [0.35, -0.3, 0.3] + down, [0.35, 0.3, 0.3] + down, PlanOptions(planner="rrt", time_limit=5.0),
              np.random.default_rng(1))
    n = len(kernels_rrt.rrt_chunk.signatures)
    plan_path(wall_map(), load_robot("sphere:0.03"), START, GOAL, PlanOptions(planner="rrt"), np.random.default_rng(3))
    assert len(kernels_rrt.rrt_chunk.signatures) == n
