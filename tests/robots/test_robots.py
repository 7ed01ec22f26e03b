"""Robots: published DH forward kinematics, IK round trips, DH YAML and URDF loading."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from maintplan_cli.errors import InputError
from maintplan_cli.robots.load import load_robot
from maintplan_cli.robots.robot import rot_z


def test_ur5_and_panda_zero_pose():
    T = load_robot("ur5").fk(np.zeros((1, 6)))[0]
    # standard DH UR5 at q = 0: x = a2 + a3, y = -(d4 + d6), z = d1 - d5
    np.testing.assert_allclose(T[:3, 3], [-0.81725, -0.19145, -0.005491], atol=1e-6)
    P = load_robot("panda").fk(np.zeros((1, 7)))[0]
    np.testing.assert_allclose(P[:3, 3], [0.088, 0.0, 0.926], atol=1e-6)  # Franka's flange at q = 0


@pytest.mark.parametrize("spec", ["ur5", "panda"])
def test_ik_round_trip_warm_started(spec):
    r = load_robot(spec)
    rng = np.random.default_rng(0)
    lo, hi = r.limits[:, 0], r.limits[:, 1]
    for _ in range(3):
        q = np.clip(rng.uniform(-1.5, 1.5, r.dof), lo + 0.1, hi - 0.1)
        T = r.fk(q)[0]
        q0 = np.clip(q + rng.normal(0, 0.1, r.dof), lo, hi)
        qi = r.ik(T, q0)
        np.testing.assert_allclose(r.fk(qi)[0][:3, 3], T[:3, 3], atol=2e-4)


def test_ik_unreachable_is_an_input_error():
    r = load_robot("ur5")
    T = np.eye(4)
    T[:3, 3] = [3.0, 0, 0]
    with pytest.raises(InputError, match="no IK solution"):
        r.ik(T, orientation=False)


def test_unreachable_query_end_is_named():
    from maintplan_cli.pathplan.planner import resolve_state
    from tests.pathplan.helpers import wall_map

    with pytest.raises(InputError, match=r"^--goal \(0\.79, 0\.59, 0\.59\): robot ur5: no IK solution"):
        resolve_state(load_robot("ur5"), wall_map(), [0.79, 0.59, 0.59], "goal")


def test_vectorised_fk_matches_single():
    r = load_robot("ur5")
    Q = np.random.default_rng(1).uniform(-3, 3, (50, 6))
    batch = r.fk(Q)
    np.testing.assert_allclose(batch[7], r.fk(Q[7])[0])


def test_dh_yaml_loads_and_bad_rows_name_the_line(tmp_path: Path):
    good = tmp_path / "arm.yaml"
    good.write_text("name: arm\nconvention: modified\ndh:\n  - [0, 0, 0.3, 0, -3, 3]\n  - [0.4, 0, 0, 0, -3, 3, 0.04]\n"
                    "tool_length: 0.1\n")
    r = load_robot(str(good))
    assert r.dof == 2 and r.name == "arm"
    np.testing.assert_allclose(r.fk(np.zeros((1, 2)))[0][:3, 3], [0.4, 0, 0.4], atol=1e-9)
    bad = tmp_path / "bad.yaml"
    bad.write_text("convention: standard\ndh:\n  - [0, 0, 0.3, 0, -3, 3]\n  - [0.4, 0, 0, 0, -3]\n")
    with pytest.raises(InputError, match=r"bad.yaml:4: dh row 2 has 5 columns"):
        load_robot(str(bad))


def _erd_urdf(name: str) -> Path:
    pytest.importorskip("yourdfpy")
    import sys

    for base in map(Path, sys.path):
        p = base / "cmeel.prefix" / "share" / "example-robot-data" / "robots" / name
        if p.exists():
            return p
    pytest.skip("example-robot-data not installed")


def test_urdf_ur5_matches_dh_up_to_the_base_turn():
    u = load_robot(str(_erd_urdf("ur_description/urdf/ur5_robot.urdf")))
    d = load_robot("ur5")
    Q = np.random.default_rng(2).uniform(-2, 2, (5, 6))
    # ROS's UR description turns base_link by pi about z relative to the DH base
    np.testing.assert_allclose(u.fk(Q)[:, :3, 3], (rot_z(np.pi)[:3, :3] @ d.fk(Q)[:, :3, 3].T).T, atol=1e-6, rtol=0)
    assert len(u.spheres) > 6 and len(np.unique(u.spheres[:, 6])) == 6


_JOINT = "<robot name='x'>\n<link name='a'/>\n<link name='b'/>\n<joint name='j' type='{t}'>\n<parent link='a'/>\n" \
         "<child link='{c}'/>\n<axis xyz='{ax}'/>\n<limit lower='-1' upper='1' effort='1' velocity='1'/>\n</joint>\n</robot>\n"


@pytest.mark.parametrize(("text", "message"), [
    ("<robot name='x'><link name='a'/><joint name='j' type='revolute'>\n<parent link='a'/>",
     r"broken.urdf:2:19: not well-formed XML: Premature end of data"),
    (_JOINT.format(t="revolute", c="zz", ax="0 0 1"), r"broken.urdf:6: <child link=\"zz\"> of joint 'j': no <link>"),
    (_JOINT.format(t="revolute", c="b", ax="0 0 q"), r"broken.urdf:7: <axis xyz=\"0 0 q\">: expected 3 numbers"),
    (_JOINT.format(t="hinge", c="b", ax="0 0 1"), r"broken.urdf:4: <joint name=\"j\">: type 'hinge' is not a URDF"),
])
def test_bad_urdf_names_its_line_and_element(tmp_path: Path, capfd, text, message):
    pytest.importorskip("yourdfpy")
    p = tmp_path / "broken.urdf"
    p.write_text(text)
    with pytest.raises(InputError, match=message):
        load_robot(str(p))
    assert capfd.readouterr().err == ""  # nothing from the URDF parser's own logging



@pytest.mark.parametrize("name", ["ur_description/urdf/ur5_robot.urdf", "panda_description/urdf/panda.urdf"])
def test_urdf_link_spheres_and_box_contain_its_collision_geometry(name):
    """Stage 1 clears a link whose spheres are free, so they must cover it: sampled surface
    points of every moving link's collision geometry lie in its spheres and in its box."""
    import trimesh
    import yourdfpy

    from maintplan_cli.robots.urdf import _fit, _link_points

    path = _erd_urdf(name)
    urdf = yourdfpy.URDF.load(str(path), load_meshes=False, build_scene_graph=False)
    fitted = 0
    for link in urdf.robot.links:
        P = _link_points(link, path.parent)
        if P is None:
            continue
        C, R, pose, half = _fit(P)
        S = trimesh.sample.sample_surface(trimesh.convex.convex_hull(P), 3000, seed=0)[0]
        S = np.vstack((S, P))
        d = np.linalg.norm(S[:, None, :] - C[None], axis=2)
        assert np.all((d <= R[None]).any(axis=1)), f"{link.name}: geometry outside its spheres"
        inv = np.linalg.inv(pose)
        assert np.all(np.abs(S @ inv[:3, :3].T + inv[:3, 3]) <= half + 1e-6), f"{link.name}: outside its box"
        fitted += 1
    assert fitted >= 6
    r = load_robot(str(path))
    assert len(np.unique(r.spheres[:, 6])) >= 6


def test_urdf_primitives_become_polyhedra_that_contain_them():
    """A cylinder or sphere element is replaced by a polyhedron around it, never inside it."""
    from types import SimpleNamespace as NS

    from maintplan_cli.robots.urdf import _primitive

    cyl = _primitive(NS(box=None, cylinder=NS(radius=0.05, length=0.2), sphere=None))
    sph = _primitive(NS(box=None, cylinder=None, sphere=NS(radius=0.04)))
    t = np.linspace(0, 2 * np.pi, 721)
    rim = np.c_[0.05 * np.cos(t), 0.05 * np.sin(t), np.zeros_like(t)]
    u = np.random.default_rng(0).normal(size=(2000, 3))
    ball = 0.04 * u / np.linalg.norm(u, axis=1, keepdims=True)
    for mesh, pts in ((cyl, rim), (sph, ball)):
        # inside every face plane (the polyhedra are convex)
        off = np.einsum("fj,fj->f", mesh.face_normals, mesh.triangles[:, 0])
        assert np.all(pts @ mesh.face_normals.T <= off + 1e-9)


@pytest.mark.parametrize("name", ["ur5", "panda"])
def test_dh_link_spheres_contain_the_declared_cylinders(name):
    """Every point of each link's declared cylinder (radius 0.75 r along its segment, links 2..n)
    lies inside one of that link's spheres, at random configurations."""
    from maintplan_cli.robots import dh

    r = load_robot(name)
    radii = dict(ur5=dh.UR5_RADII, panda=dh.PANDA_RADII)[name]
    rng = np.random.default_rng(0)
    link = r.spheres[:, 6].astype(int)
    for q in rng.uniform(r.limits[:, 0], r.limits[:, 1], (5, r.dof)):
        F = r.frames(q)[0]
        C = np.array([(1 - t) * F[int(f) - 1][:3, 3] + t * F[int(f)][:3, 3] for _, f, t, *_ in r.spheres])
        for i in range(2, r.dof + 1):
            a, b = F[i - 1][:3, 3], F[i][:3, 3]
            u = b - a
            if np.linalg.norm(u) < 1e-9:
                continue
            e1 = np.cross(u, [0, 0, 1.0] if abs(u[2]) < 0.9 * np.linalg.norm(u) else [1.0, 0, 0])
            e1 /= np.linalg.norm(e1)
            e2 = np.cross(u / np.linalg.norm(u), e1)
            t, phi = rng.uniform(0, 1, 400), rng.uniform(0, 2 * np.pi, 400)
            rho = 0.75 * radii[i - 1] * np.sqrt(rng.uniform(0, 1, 400))
            rho[:100] = 0.75 * radii[i - 1]  # the surface too
            P = a + t[:, None] * u + rho[:, None] * (np.cos(phi)[:, None] * e1 + np.sin(phi)[:, None] * e2)
            own = link == i
            d = np.linalg.norm(P[:, None] - C[own][None], axis=2) - r.sphere_r[own][None]
            assert np.all(d.min(axis=1) <= 1e-9), (name, i, float(d.min(axis=1).max()))
