"""Two-stage collision checks against the README's validity rule and exact boxes."""

from __future__ import annotations

import numpy as np
from scipy import ndimage

from maintplan_cli.pathplan.world import build_map
from maintplan_cli.robots.collision import CollisionChecker
from maintplan_cli.robots.dh import chain_from_dh
from maintplan_cli.robots.load import load_robot
from tests.pathplan.helpers import ORIGIN, RES, independent_point_check, wall_grid


def test_point_robot_equals_reference_rule():
    occ = wall_grid()
    pm = build_map(occ, ORIGIN, RES)
    cc = CollisionChecker(pm, load_robot("sphere:0.03"))
    P = np.random.default_rng(0).uniform([0, 0, 0], [0.8, 0.6, 0.6], (3000, 3))
    edt = ndimage.distance_transform_edt(occ == 0) * RES  # the README's rule, from scratch
    i, j, k = np.floor((P - ORIGIN) / RES).astype(int).T
    expect = edt[i, j, k] - 0.5 * RES > 0.03
    assert independent_point_check(P[:1], occ, ORIGIN, RES, 0.03) == expect[0]
    np.testing.assert_array_equal(cc.check(P), expect)


def _one_link():
    # a 0.1 m column (the mounted first link), then a 0.3 m link along x at z = 0.1 with
    # 5 cm spheres around a box of half cross-section 3 cm
    return chain_from_dh([[0.0, 0.0, 0.1, 0.0], [0.3, 0.0, 0.0, 0.0]], limits=[[-3, 3]] * 2, radii=[0.05, 0.05],
                         name="stick")


def test_stage2_box_rescues_a_sphere_that_stage1_rejects():
    r = _one_link()
    occ = np.zeros((80, 60, 40), bool)
    origin = np.array([-0.3, -0.3, -0.1])
    # a voxel 4-5 cm beside the link axis: inside a 5 cm sphere, outside the 3 cm box
    i, j, k = np.floor((np.array([0.15, 0.04, 0.1]) - origin) / 0.01).astype(int)
    occ[i, j, k] = True
    pm = build_map(occ, origin, 0.01)
    q = np.zeros((1, 2))
    assert not CollisionChecker(pm, r, stage2=False).check(q)[0]
    assert CollisionChecker(pm, r, stage2=True).check(q)[0]
    occ[i, j - 3, k] = True  # a voxel on the axis: the box hits it too
    pm2 = build_map(occ, origin, 0.01)
    assert not CollisionChecker(pm2, r, stage2=True).check(q)[0]


def test_self_collision_matches_sphere_pairs():
    from maintplan_cli.robots.kernels_robot import sphere_centres
    from maintplan_cli.robots.pack import robot_model, self_collision_pairs

    r = load_robot("ur5").attach(length=0.15)
    pm = build_map(np.zeros((40, 40, 40), bool), [-1.0, -1.0, -0.5], 0.05)
    cc = CollisionChecker(pm, r)
    pairs = self_collision_pairs(r)
    link = r.spheres[:, 6]
    assert len(pairs) and np.all(np.abs(link[pairs[:, 0]] - link[pairs[:, 1]]) >= 2)  # adjacent links excluded
    Q = np.random.default_rng(0).uniform(-3.0, 3.0, (300, 6))
    M = robot_model(r)
    expect = []
    for F in r.frames(Q):
        C = np.empty((len(r.spheres), 3))
        sphere_centres(M, F, C)
        inside = np.all((C >= pm.origin) & (C < pm.origin + 2.0), axis=1).all()
        d = np.linalg.norm(C[pairs[:, 0]] - C[pairs[:, 1]], axis=1)
        expect.append(bool(inside and np.all(d >= r.sphere_r[pairs[:, 0]] + r.sphere_r[pairs[:, 1]])))
    got = cc.check(Q)
    np.testing.assert_array_equal(got, expect)
    assert 0 < got.sum() < len(Q)  # some configurations do fold onto themselves


def test_check_motion_catches_a_wall_between_valid_ends():
    occ = wall_grid(hole=False)
    pm = build_map(occ, ORIGIN, RES)
    cc = CollisionChecker(pm, load_robot("sphere:0.03"))
    a, b = np.array([0.1, 0.3, 0.5]), np.array([0.7, 0.3, 0.5])
    assert cc.check(np.array([a, b])).all()
    assert not cc.check_motion(np.array([a, b]))
