"""scene.glb: the robot's links as nodes with one glTF animation (translation + rotation per link,
LINEAR, at the trajectories' times) whose samples are the robot's forward kinematics."""

from __future__ import annotations

import json
import struct

import numpy as np
from scipy.spatial.transform import Rotation

from maintplan_cli.pipeline.glb import _link_meshes, add_animation


def _read(glb: bytes):
    jlen = struct.unpack_from("<I", glb, 12)[0]
    doc = json.loads(glb[20:20 + jlen])
    rest = glb[20 + jlen:]
    blen = struct.unpack_from("<I", rest, 0)[0]
    assert struct.unpack_from("<I", glb, 8)[0] == len(glb) and blen == doc["buffers"][0]["byteLength"]
    binary = rest[8:8 + blen]

    def accessor(i):
        a = doc["accessors"][i]
        v = doc["bufferViews"][a["bufferView"]]
        n = {"SCALAR": 1, "VEC3": 3, "VEC4": 4}[a["type"]]
        return np.frombuffer(binary, "<f4", a["count"] * n, v["byteOffset"]).reshape(a["count"], n)

    return doc, accessor


def test_robot_links_animated_by_their_forward_kinematics():
    import trimesh

    from maintplan_cli.robots.load import load_robot

    ur5 = load_robot("ur5")
    q0 = ur5.home()
    Q = np.linspace(q0, q0 + np.array([0.6, -0.3, 0.4, 0.2, -0.5, 0.9]), 40)
    times = np.linspace(0.0, 2.0, len(Q))
    F = ur5.frames(Q)
    scene = trimesh.Scene()
    links = []
    for name, mesh, i in _link_meshes(ur5, Q[0]):
        scene.add_geometry(mesh, node_name=name, geom_name=name, transform=F[0, i])
        links.append((name, i))
    glb = add_animation(scene.export(file_type="glb"), {n: F[:, i] for n, i in links}, times)
    doc, accessor = _read(glb)
    (anim,) = doc["animations"]
    assert len(anim["channels"]) == 2 * len(links) >= 10
    names = {i: n["name"] for i, n in enumerate(doc["nodes"])}
    for ch in anim["channels"]:
        s = anim["samplers"][ch["sampler"]]
        assert s["interpolation"] == "LINEAR"
        t = accessor(s["input"])[:, 0]
        np.testing.assert_allclose(t, times, atol=1e-6)
        assert "matrix" not in doc["nodes"][ch["target"]["node"]]
        frame = dict(links)[names[ch["target"]["node"]]]
        out = accessor(s["output"])
        if ch["target"]["path"] == "translation":
            np.testing.assert_allclose(out, F[:, frame, :3, 3], atol=1e-5)
        else:  # unit quaternions (x, y, z, w) of the link's rotation, never the long way round
            np.testing.assert_allclose(np.linalg.norm(out, axis=1), 1, atol=1e-5)
            np.testing.assert_allclose(Rotation.from_quat(out).as_matrix(), F[:, frame, :3, :3], atol=1e-5)
            assert np.all(np.sum(out[1:] * out[:-1], axis=1) >= 0)
    back = trimesh.load(trimesh.util.wrap_as_stream(glb), file_type="glb")  # a standard reader still reads it
    assert {n for n, _ in links} <= set(back.geometry)
