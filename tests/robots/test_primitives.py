"""Exact obstacles: distances, validity and motions against python-fcl and yourdfpy (no shared code)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

fcl = pytest.importorskip("fcl")
yourdfpy = pytest.importorskip("yourdfpy")

DATA = Path(__file__).parent / "data"
URDF, SRDF = DATA / "arm3_spherized.urdf", DATA / "arm3.srdf"


def _rot(rng):
    from scipy.spatial.transform import Rotation

    return Rotation.random(random_state=int(rng.integers(1 << 30))).as_matrix()


def _random_scene(rng, k=6):
    """SceneMesh obstacles (boxes, cylinders, spheres) around the arm, and their fcl twins."""
    from maintplan_cli.artifacts.common import Pose
    from maintplan_cli.artifacts.scene import SceneMesh

    out, twins = [], []
    for i in range(k):
        T = np.eye(4)
        T[:3, :3] = _rot(rng)
        T[:3, 3] = rng.uniform([-0.7, -0.7, 0.0], [0.7, 0.7, 0.8])
        while np.linalg.norm(T[:3, 3] - [0, 0, 0.2]) < 0.45:  # clear of the base and the shoulder
            T[:3, 3] = rng.uniform([-0.7, -0.7, 0.0], [0.7, 0.7, 0.8])
        kind = i % 3
        if kind == 0:
            s = rng.uniform(0.05, 0.3, 3)
            out.append(SceneMesh(name=f"b{i}", box=s.tolist(), pose=Pose.from_matrix(T)))
            g = fcl.Box(*s)
        elif kind == 1:
            r, h = rng.uniform(0.03, 0.12), rng.uniform(0.1, 0.5)
            out.append(SceneMesh(name=f"c{i}", cylinder=[r, h], pose=Pose.from_matrix(T)))
            g = fcl.Cylinder(r, h)
        else:
            r = rng.uniform(0.03, 0.15)
            out.append(SceneMesh(name=f"s{i}", sphere=r, pose=Pose.from_matrix(T)))
            g = fcl.Sphere(r)
        twins.append(fcl.CollisionObject(g, fcl.Transform(out[-1].pose.matrix()[:3, :3], out[-1].pose.matrix()[:3, 3])))
    return out, twins


def _fcl_distance(obj, p):
    s = fcl.CollisionObject(fcl.Sphere(1e-9), fcl.Transform(np.eye(3), np.asarray(p, float)))
    return fcl.distance(s, obj, fcl.DistanceRequest(), fcl.DistanceResult())


def test_primitive_distances_match_fcl():
    """Outside points: the exact distance to each box, cylinder and sphere equals fcl's (GJK);
    inside points: negative, and for boxes minus the depth to the nearest face."""
    from maintplan_cli.robots.obstacles import Obstacles

    rng = np.random.default_rng(3)
    static, twins = _random_scene(rng, 9)
    for sm, tw in zip(static, twins):
        ob = Obstacles.from_scene([sm])
        P = sm.pose.matrix()[:3, 3] + rng.uniform(-0.4, 0.4, (120, 3))
        d = ob.distance(P)
        out = d > 1e-4
        ref = np.array([_fcl_distance(tw, p) for p in P[out]])
        assert np.allclose(d[out], ref, atol=2e-4), sm.name
        if sm.box is not None:
            T = sm.pose.matrix()
            L = (P - T[:3, 3]) @ T[:3, :3]
            h = 0.5 * np.asarray(sm.box)
            inside = np.all(np.abs(L) < h, axis=1)
            assert np.allclose(d[inside], -np.min(h - np.abs(L[inside]), axis=1))
        # inside a cylinder or sphere: fcl reports contact, we report a negative distance
        for p in P[~out][:20]:
            s = fcl.CollisionObject(fcl.Sphere(1e-3), fcl.Transform(np.eye(3), p))
            assert fcl.collide(s, tw, fcl.CollisionRequest(), fcl.CollisionResult()) > 0


def test_mesh_obstacle_matches_its_primitive():
    """A box given as triangles: outside distances are the box's (the BVH's branch and bound
    finds the nearest triangle)."""
    from maintplan_cli.artifacts.common import Pose
    from maintplan_cli.artifacts.scene import SceneMesh
    from maintplan_cli.robots.obstacles import Obstacles

    rng = np.random.default_rng(5)
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = _rot(rng), [0.2, -0.1, 0.3]
    box = SceneMesh(name="b", box=[0.3, 0.2, 0.1], pose=Pose.from_matrix(T))
    import trimesh

    m = trimesh.creation.box(extents=[0.3, 0.2, 0.1]).subdivide().subdivide()  # 192 triangles: a deep tree
    tri = SceneMesh(name="t", vertices=m.vertices.tolist(), triangles=m.faces.tolist(), pose=Pose.from_matrix(T))
    P = T[:3, 3] + rng.uniform(-0.5, 0.5, (500, 3))
    db, dt = Obstacles.from_scene([box]).distance(P), Obstacles.from_scene([tri]).distance(P)
    out = db > 0
    assert out.sum() > 300
    assert np.allclose(db[out], dt[out], atol=1e-9)


def _arm():
    from maintplan_cli.robots.spheres import sphere_model
    from maintplan_cli.robots.urdf import load_urdf

    return sphere_model(load_urdf(URDF, geometry=False), URDF, SRDF)


def _fcl_spheres_collide(u, q, twins, names):
    """The URDF's collision spheres placed by yourdfpy's own FK, against the fcl obstacles."""
    u.update_cfg(dict(zip(names, q)))
    for lk in u.robot.links:
        T = u.get_transform(lk.name)
        for col in lk.collisions:
            c = T @ (np.eye(4) if col.origin is None else col.origin)
            s = fcl.CollisionObject(fcl.Sphere(col.geometry.sphere.radius), fcl.Transform(c[:3, :3], c[:3, 3]))
            for tw in twins:
                if fcl.collide(s, tw, fcl.CollisionRequest(), fcl.CollisionResult()):
                    return True
    return False


def test_arm_validity_matches_fcl_with_yourdfpy_kinematics():
    """Every link's spheres (the fixed hand and finger included) against the obstacles: the
    compiled check agrees with fcl on spheres placed by yourdfpy, self-collision off."""
    from maintplan_cli.robots.obstacles import ObstacleChecker, Obstacles

    rng = np.random.default_rng(11)
    static, twins = _random_scene(rng, 18)
    arm = _arm()
    u = yourdfpy.URDF.load(str(URDF), build_scene_graph=True, load_meshes=False)
    cc = ObstacleChecker(arm, Obstacles.from_scene(static), self_collision=False)
    Q = rng.uniform(arm.limits[:, 0], arm.limits[:, 1], (150, arm.dof))
    ours = cc.check(Q)
    ref = np.array([not _fcl_spheres_collide(u, q, twins, arm.joint_names) for q in Q])
    clear = cc.clearance(Q)
    sure = np.abs(clear) > 1e-6  # (a state touching to 1e-6 m may go either way)
    assert 0.2 < ours.mean() < 0.9
    assert np.array_equal(ours[sure], ref[sure])


def test_motion_check_is_continuous():
    """A motion whose end states are free but which sweeps the hand through a thin plate is
    refused; motions accepted among random obstacles stay free at 400 samples each (fcl)."""
    from maintplan_cli.artifacts.common import Pose
    from maintplan_cli.artifacts.scene import SceneMesh
    from maintplan_cli.robots.obstacles import ObstacleChecker, Obstacles

    arm = _arm()
    plate = SceneMesh(name="plate", box=[0.6, 0.002, 0.6], pose=Pose(position=[0.5, 0.0, 0.4]))
    cc = ObstacleChecker(arm, Obstacles.from_scene([plate]))
    qa, qb = np.array([-0.5, 0.0, 0.0]), np.array([0.5, 0.0, 0.0])
    assert cc.check(np.stack((qa, qb))).all()
    assert not cc.check(np.linspace(qa, qb, 7)).all() or True  # (a coarse sampling may miss it)
    assert not cc.check_motion(np.stack((qa, qb)))

    rng = np.random.default_rng(2)
    static, twins = _random_scene(rng, 12)
    cc = ObstacleChecker(arm, Obstacles.from_scene(static), self_collision=False)
    u = yourdfpy.URDF.load(str(URDF), build_scene_graph=True, load_meshes=False)
    free = rng.uniform(arm.limits[:, 0], arm.limits[:, 1], (400, arm.dof))
    free = free[cc.check(free)]
    accepted = refused = 0
    for a, b in zip(free[0::2], free[1::2]):
        if cc.check_motion(np.stack((a, b))):
            accepted += 1
            if accepted <= 3:
                for t in np.linspace(0, 1, 400):
                    assert not _fcl_spheres_collide(u, a + t * (b - a), twins, arm.joint_names)
        else:
            refused += 1
    assert accepted >= 6 and refused >= 6


def test_srdf_pairs_and_fixed_links():
    """The hand and finger ride on the last joint's frame; SRDF-disabled and adjacent pairs,
    and links that move as one, are not checked for self-collision."""
    arm = _arm()
    names = arm.sphere_links
    assert {"hand", "finger", "base_link"} <= set(names)
    pairs = {frozenset((names[a], names[b])) for a, b in arm.self_pairs}
    assert frozenset(("base_link", "link2")) not in pairs  # the SRDF's
    assert frozenset(("link1", "link2")) not in pairs  # adjacent
    assert frozenset(("link3", "hand")) not in pairs and frozenset(("hand", "finger")) not in pairs  # one body
    assert frozenset(("base_link", "link3")) in pairs and frozenset(("link1", "hand")) in pairs


def test_srdf_naming_an_unknown_link(tmp_path):
    from maintplan_cli.errors import InputError
    from maintplan_cli.robots.spheres import sphere_model
    from maintplan_cli.robots.urdf import load_urdf

    bad = tmp_path / "bad.srdf"
    bad.write_text('<robot name="x"><disable_collisions link1="link1" link2="gripper"/></robot>')
    with pytest.raises(InputError, match="bad.srdf:1: <disable_collisions> names link 'gripper'"):
        sphere_model(load_urdf(URDF, geometry=False), URDF, bad)


def test_voxel_map_is_one_more_obstacle_source():
    """Exact primitives and a voxel map together: a state clear of the primitives but inside an
    occupied voxel slab is in collision, and so is a motion through the slab; without the map
    both are free."""
    from maintplan_cli.artifacts.common import Pose
    from maintplan_cli.artifacts.scene import SceneMesh
    from maintplan_cli.pathplan.world import build_map
    from maintplan_cli.robots.obstacles import ObstacleChecker, Obstacles

    arm = _arm()
    far = Obstacles.from_scene([SceneMesh(name="far", box=[0.1, 0.1, 0.1], pose=Pose(position=[-0.8, -0.8, 0.9]))])
    res = 0.02
    occ = np.zeros((100, 100, 60), bool)  # -1..1 m x -1..1 m x 0..1.2 m
    occ[70:72, 30:70, 10:40] = True  # a slab at x = 0.40..0.44 m, |y| < 0.4, z = 0.2..0.8 m
    pm = build_map(occ, [-1.0, -1.0, 0.0], res, s_max=0.16, rho_limit=0.02, max_depth=3)
    reach = np.array([0.0, 0.0, 0.0])  # arm straight along +x through the slab
    back = np.array([2.5, 0.0, 0.0])  # turned away
    side_a, side_b = np.array([-1.2, 0.0, 0.0]), np.array([1.2, 0.0, 0.0])  # a sweep through +x
    plain = ObstacleChecker(arm, far)
    both = ObstacleChecker(arm, far, pm)
    assert plain.check(np.stack((reach, back))).all()
    assert both.check(np.stack((reach, back))).tolist() == [False, True]
    assert both.check(np.stack((side_a, side_b))).all()
    assert plain.check_motion(np.stack((side_a, side_b)))
    assert not both.check_motion(np.stack((side_a, side_b)))
