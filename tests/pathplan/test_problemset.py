"""Problem sets: MoveIt scenes and requests planned in one call, each with its own scene."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from maintplan_cli.errors import InputError


def test_seven_joint_goal_in_collision_is_a_clean_error():
    """A joint-vector goal of a 7-joint arm in collision: an InputError naming the goal (it raised
    UnboundLocalError: the other-IK-branch retry read the TCP pose a joint vector does not have)."""
    from maintplan_cli.pathplan.planner import resolve_state
    from maintplan_cli.pathplan.world import build_map
    from maintplan_cli.robots.load import load_robot

    occ = np.zeros((100, 100, 60), bool)
    occ[:, :, :15] = True  # a floor 30 cm thick: the folded-down arm is inside it
    pm = build_map(occ, [-1.0, -1.0, -0.1], 0.02, s_max=0.16, rho_limit=0.02, max_depth=3)
    robot = load_robot("panda")
    q = np.array([0.0, 1.5, 0.0, -0.2, 0.0, 1.5, 0.0])  # reaching down into the floor
    with pytest.raises(InputError, match="--goal .* is not collision-free: link panda_link"):
        resolve_state(robot, pm, q, "goal", q_hint=robot.home(), branches=True)


DATA = Path(__file__).parent / "data" / "problems"
ROBOTS = Path(__file__).parents[1] / "robots" / "data"


def test_moveit_scene_read_as_written():
    """Both pose spellings, an object pose composed with its primitive poses, a cylinder's
    [height, radius] order, a sphere, an inline mesh."""
    from maintplan_cli.pathplan.moveit import read_motion_request, read_planning_scene

    a = read_planning_scene(DATA / "shelf" / "scene0001.yaml")
    assert [o.name for o in a.obstacles] == ["pillar", "post"]
    pillar, post = a.obstacles
    assert pillar.box == [0.1, 0.1, 0.5] and np.allclose(pillar.pose.quaternion, [0, 0, 0.3826834, 0.9238795])
    assert post.cylinder == [0.05, 0.6]  # radius, length
    assert np.allclose(post.pose.position, [-0.5, 0.0, 0.3])  # object pose . primitive pose
    b = read_planning_scene(DATA / "shelf" / "scene0002.yaml")
    ball, wedge = b.obstacles
    assert ball.sphere == 0.05 and np.allclose(ball.pose.position, [0.63, 0.0, 0.4])
    assert len(wedge.vertices) == 4 and wedge.triangles[0] == [0, 2, 1]
    rq = read_motion_request(DATA / "shelf" / "request0001.yaml")
    qs, qg = rq.vectors(["arm_joint1", "arm_joint2", "arm_joint3"])
    assert qs.tolist() == [0, 0, 0] and qg.tolist() == [1.6, 0.2, 0.3]  # by name, not by order
    with pytest.raises(InputError, match="r.yaml: start_state gives no position for joint wrist"):
        rq.vectors(["arm_joint1", "arm_joint2", "arm_joint3", "wrist"], "r.yaml")


@pytest.mark.parametrize("text, match", [
    ("world:\n  collision_objects:\n    - id: c\n      primitives: [{type: cone2, dimensions: [1, 1]}]\n"
     "      primitive_poses: [{position: [0, 0, 0], orientation: [0, 0, 0, 1]}]\n", "type: 'cone2' is not a primitive"),
    ("world:\n  collision_objects:\n    - id: c\n      primitives: [{type: box, dimensions: [1, 1]}]\n"
     "      primitive_poses: [{position: [0, 0, 0], orientation: [0, 0, 0, 1]}]\n", "a box needs 3 positive numbers"),
    ("world:\n  collision_objects:\n    - id: c\n      primitives: [{type: sphere, dimensions: [1]}]\n",
     "1 primitives but 0 primitive_poses"),
    ("world:\n  collision_objects:\n    - id: c\n      primitives: [{type: sphere, dimensions: [1]}]\n"
     "      primitive_poses: [{position: [0, 0, 0], orientation: [0, 0, 0, 2]}]\n", "quaternion norm is 2"),
    ("world: [1, 2\n", "not valid YAML"),
])
def test_moveit_scene_errors_name_the_field(tmp_path, text, match):
    from maintplan_cli.pathplan.moveit import read_planning_scene

    p = tmp_path / "scene0001.yaml"
    p.write_text(text)
    with pytest.raises(InputError, match=match):
        read_planning_scene(p)


def _run(args, tmp_path):
    from typer.testing import CliRunner

    from maintplan_cli.cli.main import app

    return CliRunner().invoke(app, ["pathplan-set", *map(str, args), "--quiet"])


def test_problem_set_in_one_call(tmp_path):
    """Two problems, each with its own scene: one solved (its path re-checked against its scene
    by python-fcl on spheres placed by yourdfpy), one failing with its reason; the same seed
    gives the same artifact."""
    import json

    fcl = pytest.importorskip("fcl")
    yourdfpy = pytest.importorskip("yourdfpy")
    out, out2 = tmp_path / "paths.json", tmp_path / "again.json"
    args = [DATA, "--robot", ROBOTS / "arm3_spherized.urdf", "--srdf", ROBOTS / "arm3.srdf", "--time-limit", "2"]
    r = _run([*args, "-o", out], tmp_path)
    assert r.exit_code == 0, r.output
    d = json.loads(out.read_text())
    assert d["kind"] == "maintplan.paths"
    ok, bad = d["data"]["paths"]
    assert ok["name"] == "shelf/0001" and ok["metrics"]["success"] and ok["reason"] is None
    assert not bad["metrics"]["success"] and "--start is in collision" in bad["reason"] and bad["raw"] == []
    assert [i["role"] for i in d["inputs"]] == ["scene", "request"] * 2
    Q = np.array(ok["smoothed_joints"])
    assert np.allclose(Q[0], [0, 0, 0]) and np.allclose(Q[-1], [1.6, 0.2, 0.3])
    assert abs(ok["metrics"]["joint_length"] - np.linalg.norm(np.diff(Q, axis=0), axis=1).sum()) < 1e-6

    from maintplan_cli.pathplan.moveit import read_planning_scene

    u = yourdfpy.URDF.load(str(ROBOTS / "arm3_spherized.urdf"), build_scene_graph=True, load_meshes=False)
    obst = []
    for o in read_planning_scene(DATA / "shelf" / "scene0001.yaml").obstacles:
        T = o.pose.matrix()
        g = fcl.Box(*o.box) if o.box else fcl.Cylinder(*o.cylinder)
        obst.append(fcl.CollisionObject(g, fcl.Transform(T[:3, :3], T[:3, 3])))
    dense = np.concatenate([np.linspace(a, b, 60) for a, b in zip(Q[:-1], Q[1:])])
    for q in dense:
        u.update_cfg(dict(zip(["arm_joint1", "arm_joint2", "arm_joint3"], q)))
        for lk in u.robot.links:
            for col in lk.collisions:
                c = u.get_transform(lk.name) @ col.origin
                s = fcl.CollisionObject(fcl.Sphere(col.geometry.sphere.radius), fcl.Transform(c[:3, :3], c[:3, 3]))
                assert not any(fcl.collide(s, ob, fcl.CollisionRequest(), fcl.CollisionResult()) for ob in obst)
    r = _run([*args, "-o", out2], tmp_path)
    assert r.exit_code == 0
    d2 = json.loads(out2.read_text())
    assert d2["data"] == d["data"] and d2["params"] == d["params"]


def test_problem_set_bad_input(tmp_path):
    r = _run([tmp_path / "nowhere", "-o", tmp_path / "o.json"], tmp_path)
    assert r.exit_code == 1 and "--problems" in r.output and "no such file or folder" in r.output
    (tmp_path / "request0001.yaml").write_text("start_state: {}\n")
    r = _run([tmp_path, "-o", tmp_path / "o.json"], tmp_path)
    assert r.exit_code == 1 and "scene0001.yaml is not beside it" in r.output


def test_problem_set_with_a_voxel_map(tmp_path):
    """--map: a voxel map's occupied voxels are obstacles in every problem, besides its scene's:
    a slab where the arm starts turns problem 1 into a failure naming the map."""
    import json

    occ = np.zeros((100, 100, 60), np.uint8)  # -1..1 m x -1..1 m x 0..1.2 m
    occ[70:72, 30:70, 10:40] = 1  # x = 0.40..0.44 m: the outstretched arm of the start passes it
    np.save(tmp_path / "cam.npy", occ)
    (tmp_path / "cam.json").write_text(json.dumps({"name": "cam", "resolution": 0.02, "origin": [-1.0, -1.0, 0.0],
                                                   "shape": [100, 100, 60], "occupied_value": 1}))
    out = tmp_path / "p.json"
    r = _run([DATA / "shelf" / "request0001.yaml", "--robot", ROBOTS / "arm3_spherized.urdf", "--map",
              tmp_path / "cam.json", "-o", out], tmp_path)
    assert r.exit_code == 0, r.output
    d = json.loads(out.read_text())
    (p,) = d["data"]["paths"]
    assert not p["metrics"]["success"] and "voxel map" in p["reason"]
    assert d["data"]["map"] == "cam.json" and d["inputs"][0]["role"] == "map"
