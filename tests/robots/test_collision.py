"""Exact collision checks against brute-force box distances (tests.robots.reference)."""

from __future__ import annotations

import numpy as np
import pytest

from maintplan_cli.errors import InputError
from maintplan_cli.pathplan.world import build_map
from maintplan_cli.robots.collision import CollisionChecker
from maintplan_cli.robots.load import load_robot
from tests.pathplan.helpers import ORIGIN, RES, wall_grid
from tests.robots.reference import VoxelBoxes, densify


@pytest.mark.parametrize("margin", [0.0, 0.007])
def test_point_robot_equals_the_exact_rule(margin):
    """Free iff the exact distance to every occupied box exceeds r + margin; points near the
    boxes (most of them in the distance field's uncertain band) included."""
    occ = wall_grid()
    pm = build_map(occ, ORIGIN, RES)
    cc = CollisionChecker(pm, load_robot("sphere:0.03"), clearance=margin)
    rng = np.random.default_rng(0)
    P = rng.uniform([0, 0, 0], [0.8, 0.6, 0.6], (3000, 3))
    ref = VoxelBoxes(occ, ORIGIN, RES)
    d = ref.clearance(P)
    keep = np.abs(d - 0.03 - margin) > 1e-9  # no ties at the threshold
    got = cc.check(P[keep])
    np.testing.assert_array_equal(got, d[keep] > 0.03 + margin)
    band = np.abs(d - 0.03 - margin) < 2 * RES
    assert band.sum() > 100  # the uncertain band was exercised
    # the old point rule (edt[voxel(p)] - res/2 > r) let some of these through
    from scipy import ndimage

    edt = ndimage.distance_transform_edt(occ == 0) * RES
    i, j, k = np.floor((P - ORIGIN) / RES).astype(int).T
    old = edt[i, j, k] - 0.5 * RES > 0.03 + margin
    assert np.any(old & (d <= 0.03 + margin))


def test_clearance_is_the_exact_distance():
    occ = wall_grid()
    pm = build_map(occ, ORIGIN, RES)
    cc = CollisionChecker(pm, load_robot("sphere:0.03"))
    P = np.random.default_rng(1).uniform([0.25, 0.0, 0.0], [0.55, 0.6, 0.6], (300, 3))
    d = VoxelBoxes(occ, ORIGIN, RES).clearance(P)
    got = cc.clearance(P)
    near = d < 0.09
    np.testing.assert_allclose(got[near], d[near] - 0.03, atol=1e-9)
    assert np.all(got[~near] <= d[~near] - 0.03 + 1e-9)  # a lower bound far away


def test_negative_clearance_is_bad_input():
    pm = build_map(wall_grid(), ORIGIN, RES)
    with pytest.raises(InputError, match="--clearance"):
        CollisionChecker(pm, load_robot("sphere:0.03"), clearance=-0.01)


def test_point_motion_is_exact_against_dense_sampling():
    """Random straight motions near the wall and the pillar: a motion the checker passes stays
    clear at every 0.5 mm sample; one whose samples enter the margin is rejected."""
    occ = wall_grid()
    pm = build_map(occ, ORIGIN, RES)
    cc = CollisionChecker(pm, load_robot("sphere:0.03"))
    ref = VoxelBoxes(occ, ORIGIN, RES)
    rng = np.random.default_rng(2)
    n_ok = n_bad = 0
    for _ in range(400):
        a = rng.uniform([0.05, 0.05, 0.05], [0.75, 0.55, 0.55])
        b = a + rng.normal(0, 0.08, 3)
        if not cc.check(np.array([a, b])).all():
            continue
        dmin = ref.clearance(densify(np.array([a, b]), 0.0005)).min()
        ok = cc.check_motion(np.array([a, b]))
        if ok:
            assert dmin > 0.03
            n_ok += 1
        elif dmin < 0.03 - 1e-4:
            n_bad += 1
        else:  # rejected, yet the samples stay clear: only a pass within the sampling's error
            assert dmin < 0.03 + 1e-4
    assert n_ok > 50 and n_bad >= 5


def test_explain_names_link_depth_and_place():
    r = load_robot("ur5")
    occ = np.zeros((100, 100, 60), bool)
    origin = np.array([-1.0, -1.0, -0.1])
    pm0 = build_map(occ, origin, 0.02)
    q = np.array([0.0, -1.2, 1.5, -1.9, -1.57, 0.0])
    F = r.frames(q)[0]
    c = F[4][:3, 3]  # the wrist: a voxel 1 cm beside the wrist_1 sphere centre (r = 4.5 cm)
    i, j, k = np.floor((c + [0.01, 0, 0] - origin) / 0.02).astype(int)
    occ[i, j, k] = True
    pm = build_map(occ, origin, 0.02)
    cc = CollisionChecker(pm, r)
    assert CollisionChecker(pm0, r).check(q[None])[0]
    assert not cc.check(q[None])[0]
    msg = cc.explain(q)
    assert msg.startswith("link ") and "mm inside occupied voxels near (" in msg, msg
    assert any(name in msg for name in ("wrist_1_link", "forearm_link", "wrist_2_link")), msg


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
        d = np.linalg.norm(C[pairs[:, 0]] - C[pairs[:, 1]], axis=1)  # (an arm's bodies may leave the map)
        expect.append(bool(np.all(d > r.sphere_r[pairs[:, 0]] + r.sphere_r[pairs[:, 1]])))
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


def test_bench_peer_checker_is_the_exact_rule():
    """The OMPL peer's checker of make bench (tests.bench.bench_pathplan.exact_checker) decides
    like the brute-force reference, near the boxes too."""
    from tests.bench.bench_pathplan import exact_checker

    occ = wall_grid()
    pm = build_map(occ, ORIGIN, RES)
    valid = exact_checker(pm, 0.03)[0]
    P = np.random.default_rng(3).uniform([0.1, 0.0, 0.0], [0.5, 0.6, 0.6], (1500, 3))
    d = VoxelBoxes(occ, ORIGIN, RES).clearance(P)
    keep = np.abs(d - 0.03) > 1e-9
    np.testing.assert_array_equal([valid(p) for p in P[keep]], d[keep] > 0.03)
