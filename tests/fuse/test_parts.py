"""Pose fusion on SO(3), the simulator, reachability, frames -> filter input."""

from __future__ import annotations

import json

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from maintplan_cli.artifacts.detections import DetectionsData, FrameColumns
from maintplan_cli.fuse.frames import dense_frames
from maintplan_cli.fuse.posefusion import fuse_pose, mean_pose, moved_symbolic_pose, pose_offset
from maintplan_cli.fuse.simulate import SimOptions, simulate_detections
from tests.fuse import scenes as S


def test_rotation_mean_on_so3_and_weighted_position():
    R0 = Rotation.from_euler("xyz", [0.3, -0.2, 1.1])
    d = Rotation.from_rotvec([0.0, 0.0, 0.2])
    quats = np.array([(R0 * d).as_quat(), (R0 * d.inv()).as_quat(), -R0.as_quat()])  # sign must not matter
    T = mean_pose(np.array([[0, 0, 0], [1, 0, 0], [0, 3, 0]]), quats, [1.0, 1.0, 2.0])
    np.testing.assert_allclose(T[:3, :3], R0.as_matrix(), atol=1e-9)
    np.testing.assert_allclose(T[:3, 3], [0.25, 1.5, 0.0])
    dist, ang = pose_offset(np.eye(4), T)
    assert dist == pytest.approx(np.linalg.norm([0.25, 1.5])) and ang == pytest.approx(R0.magnitude())


def test_fuse_pose_uses_only_supporting_detections():
    pos = np.array([[0.01, 0, 0], [0.5, 0, 0]])
    quat = np.tile([0, 0, 0, 1.0], (2, 1))
    fused = fuse_pose(np.eye(4), (np.array([0, 1]), np.array([0.9, 0.2]), pos, quat))
    assert fused.n == 1 and fused.offset[0] == pytest.approx(0.01)
    assert fused.differs(2e-3, 0.03) and not fused.differs(0.02, 0.03)
    assert fuse_pose(np.eye(4), (np.array([0]), np.array([0.3]), pos[:1], quat[:1])) is None


def test_moved_symbolic_pose_follows_the_component():
    from maintplan_cli.artifacts.mpset import SymbolicPose

    delta = np.eye(4)
    delta[:3, :3] = Rotation.from_euler("z", 90, degrees=True).as_matrix()
    delta[:3, 3] = [0.1, 0, 0]
    sp = SymbolicPose(approach=[1, 0, 0], direction=[1, 0, 0], distance=0.5, target=[1.5, 0, 0])
    moved = moved_symbolic_pose(sp, delta)
    np.testing.assert_allclose(moved.approach, [0.1, 1, 0], atol=1e-12)
    np.testing.assert_allclose(moved.direction, [0, 1, 0], atol=1e-12)
    np.testing.assert_allclose(moved.target, [0.1, 1.5, 0], atol=1e-12)


def test_frames_not_visible_get_no_update_and_visible_undetected_is_a_miss():
    data = DetectionsData.model_validate({"frames": [
        {"t": 0, "detections": [{"component": "a", "p": 0.8}], "visible": ["a", "b"]},
        {"t": 1, "detections": [{"component": "a", "p": 0.7}, {"component": "zz", "p": 0.9}], "visible": ["a"]},
        {"t": 2, "detections": [{"component": "c", "p": 0.6}], "visible": []},
    ]})
    for src in (data, FrameColumns.from_data(data)):
        d = dense_frames(src, ["a", "b", "c"], p_miss=0.3)
        expected = np.array([[0.8, 0.3, np.nan], [0.7, np.nan, np.nan], [np.nan, np.nan, 0.6]])
        np.testing.assert_array_equal(d.P, expected)
        assert d.unknown == {"zz": 1} and d.misses == 1


def test_simulator_is_seeded_and_sees_what_the_camera_sees():
    meshes = {"base": S.BASE, "block": S.BLOCK, "cover": S.COVER}
    ids = list(meshes)

    def sim(seed, **kw):
        data, seen = simulate_detections(meshes, ids, S.TOP, np.random.default_rng(seed), SimOptions(frames=40, **kw))
        return data, seen

    a, seen = sim(7)
    assert seen == ["base", "cover"]  # the cover hides the block from above
    assert json.dumps(a.model_dump(mode="json")) == json.dumps(sim(7)[0].model_dump(mode="json"))
    assert json.dumps(a.model_dump(mode="json")) != json.dumps(sim(8)[0].model_dump(mode="json"))
    assert all(f.visible == ["base", "cover"] for f in a.frames)
    dets = [d for f in a.frames for d in f.detections]
    assert {d.component for d in dets} <= {"base", "cover", "block"}
    n_block = sum(d.component == "block" for d in dets)  # only false positives
    assert n_block <= 8
    none, seen = sim(1, absent=frozenset({"cover"}), false_positive_rate=0.0, miss_rate=0.0)
    assert seen == ids  # without the cover the block shows; the cover's place is seen empty
    assert all({d.component for d in f.detections} == {"base", "block"} for f in none.frames)
    noisy, _ = sim(2, false_positive_rate=1.0, miss_rate=1.0)
    assert all({d.component for d in f.detections} == {"block"} for f in noisy.frames)


def test_reach_workspace_and_ik():
    from maintplan_cli.artifacts.scene import SceneData
    from maintplan_cli.fuse.reach import reach_checker

    scene = SceneData.model_validate({"robot": "ur5", "workspace": {"min": [-1, -1, -0.1], "max": [1, 1, 1]},
                                      "resolution": 0.01})
    reach = reach_checker(scene)
    assert "IK" in reach.describe
    ok, _ = reach([0.45, 0.0, 0.10], [0, 0, 1])
    assert ok
    ok, detail = reach([0.05, 0.0, 0.95], [0, 0, 1])  # inside the box, beyond the arm
    assert not ok and "no IK solution" in detail
    ok, detail = reach([2.0, 0.0, 0.1], [0, 0, 1])
    assert not ok and "outside the scene workspace" in detail


def test_rotation_mean_equals_scipys_and_quaternion_extraction_round_trips():
    from maintplan_cli.fuse.fusion import _quat
    from maintplan_cli.fuse.posefusion import mean_quaternion, quat_matrix

    rng = np.random.default_rng(4)
    for _ in range(20):
        R = Rotation.from_rotvec(rng.normal(size=3)) * Rotation.from_rotvec(rng.normal(scale=0.3, size=(7, 3)))
        w = rng.uniform(0.5, 1.0, size=7)
        q = mean_quaternion(R.as_quat() * rng.choice([-1, 1], size=(7, 1)), w)
        ref = R.mean(weights=w).as_quat()
        assert min(np.abs(q - ref).max(), np.abs(q + ref).max()) < 1e-9
        T = np.eye(4)
        T[:3, :3] = quat_matrix(q)
        np.testing.assert_allclose(quat_matrix(_quat(T)), T[:3, :3], atol=1e-12)
        assert _quat(T)[3] >= 0


def test_embree_and_trimesh_ray_backends_agree():
    from maintplan_cli.fuse.meshes import _ray_hits_trimesh, box, concatenate, ray_hits

    T = np.eye(4)
    T[2, 3] = 3.0
    m, _ = concatenate([box([1, 1, 1]), box([1, 1, 1], T)])
    o = np.array([[0, 0, -5.0], [0.2, 0.1, -5], [3, 3, -5]])
    d = np.tile([0, 0, 1.0], (3, 1))
    lim = np.array([10, 6.9, 10.0])
    a, b = ray_hits(m, o, d, lim), _ray_hits_trimesh(m, o, d, lim)
    key = lambda h: sorted(zip(h[0].tolist(), h[1].tolist()))  # noqa: E731
    assert key(a) == key(b) and len(a[0]) == 6
    np.testing.assert_allclose(np.sort(a[2]), np.sort(b[2]), atol=1e-6)
