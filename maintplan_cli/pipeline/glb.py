"""scene.glb: the run's 3D scene (static meshes, the placed assembly, the paths, the robot and its
motion as a glTF animation) via trimesh.

World frame = robot base frame, z up, metres (glTF viewers show +y up; the file keeps
maintplan's frame and says so in its node names only, no axis swap, so coordinates
read back exactly).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from maintplan_cli.pipeline.config import MESH_SUFFIXES
from maintplan_cli.pipeline.stages import RunContext

_COLOURS = {"static": [170, 170, 170, 255], "assembly": [70, 130, 180, 255], "target": [214, 39, 40, 255]}


def _load_mesh(path: Path, scale: float):
    import trimesh

    mesh = trimesh.load(str(path), force="mesh")
    if scale != 1.0:
        mesh.apply_scale(scale)
    return mesh


def _coloured(mesh, rgba):
    mesh = mesh.copy()
    mesh.visual.face_colors = np.tile(np.asarray(rgba, dtype=np.uint8), (len(mesh.faces), 1))
    return mesh


def _assembly_meshes(ctx: RunContext, found: dict[str, Any]):
    """(id, mesh in the assembly frame) for every component with geometry."""
    src = ctx.src(ctx.data.assembly)
    if src.is_dir():
        for p in sorted(src.iterdir()):
            if p.is_file() and p.suffix.lower() in MESH_SUFFIXES and p.suffix.lower() not in (".step", ".stp"):
                yield p.stem, _load_mesh(p, 1.0)
        return
    rg = found.get("relgraph")
    if rg is None:
        from maintplan_cli.artifacts.assembly import Assembly
        from maintplan_cli.artifacts.io import read_artifact

        asm = read_artifact(src, Assembly).data
    else:
        asm = rg.data.assembly
    for c in asm.components:
        if not c.mesh:
            continue
        p = (src.parent / c.mesh).resolve()
        if not p.exists():
            continue
        mesh = _load_mesh(p, asm.unit_to_m)
        if c.pose is not None:
            mesh.apply_transform(c.pose.matrix())
        yield c.id, mesh


def scene_glb(ctx: RunContext, found: dict[str, Any]) -> tuple[bytes, int]:
    """The GLB bytes and the number of nodes written."""
    import trimesh

    scene = trimesh.Scene()
    placement = np.eye(4)
    if ctx.data.scene:
        from maintplan_cli.artifacts.io import read_artifact
        from maintplan_cli.artifacts.scene import Scene

        sc_path = ctx.src(ctx.data.scene)
        sc = read_artifact(sc_path, Scene).data
        for m in sc.static:
            if m.mesh is None:  # a box, cylinder, sphere or inline mesh
                mesh = m.primitive_trimesh()
            elif m.mesh is not None and (sc_path.parent / m.mesh).exists():
                mesh = _load_mesh(sc_path.parent / m.mesh, m.unit_to_m)
            else:
                continue
            mesh.apply_transform(m.pose.matrix())
            scene.add_geometry(_coloured(mesh, _COLOURS["static"]), node_name=f"static:{m.name}",
                               geom_name=f"static:{m.name}")
        if sc.assembly is not None:
            placement = sc.assembly.pose.matrix()
    for cid, mesh in _assembly_meshes(ctx, found):
        mesh.apply_transform(placement)
        colour = _COLOURS["target"] if cid == ctx.data.target else _COLOURS["assembly"]
        scene.add_geometry(_coloured(mesh, colour), node_name=f"component:{cid}", geom_name=f"component:{cid}")
    paths = found.get("pathplan")
    if paths is not None:
        for i, p in enumerate(paths.data.paths):
            pts = np.asarray(p.smoothed or p.raw, dtype=float)
            if len(pts) < 2:
                continue
            scene.add_geometry(trimesh.load_path(pts), node_name=f"path:{i}:{p.name}", geom_name=f"path:{i}:{p.name}")
    motion = None
    if paths is not None:
        from maintplan_cli.pipeline.report import _robot

        robot = _robot(ctx, paths)
        motion = robot_motion(paths, robot)
    links = []
    if motion is not None:
        times, qs = motion
        F = robot.frames(qs)  # (k, n+2, 4, 4) world frames along the whole motion
        for name, mesh, i in _link_meshes(robot, qs[0]):
            scene.add_geometry(mesh, node_name=name, geom_name=name, transform=F[0, i])
            links.append((name, i))
    if len(scene.geometry) == 0:
        # an empty scene is still a valid GLB: a marker at the origin keeps viewers happy
        scene.add_geometry(trimesh.creation.axis(origin_size=0.01), node_name="origin", geom_name="origin")
    payload = scene.export(file_type="glb")
    if links:  # the robot moves along its trajectories: one glTF animation a viewer plays
        payload = add_animation(payload, {name: F[:, i] for name, i in links}, times)
    return payload, len(scene.geometry)


# ---------------------------------------------------------------------------- robot animation
#: link radius drawn for an arm (m): a picture of the links, not their collision model
LINK_RADIUS = 0.03


def _link_meshes(robot, q0) -> list[tuple[str, Any, int]]:
    """(node name, mesh in its frame, frame index): a cylinder from each frame's origin to the next."""
    import trimesh

    F = robot.frames(np.asarray(q0, float)[None])[0]
    out = []
    for i in range(len(F) - 1):
        p = np.linalg.inv(F[i]) @ np.append(F[i + 1][:3, 3], 1.0)
        if np.linalg.norm(p[:3]) < 1e-6:
            continue
        mesh = trimesh.creation.cylinder(radius=LINK_RADIUS, segment=[[0.0, 0.0, 0.0], p[:3]], sections=12)
        out.append((f"robot:link{i}", _coloured(mesh, [60, 60, 60, 255]), i))
    return out


def robot_motion(paths, robot) -> tuple[np.ndarray, np.ndarray] | None:
    """(times (k,), configurations (k, dof)) of the whole motion: every path's trajectory points
    one after another (its time_from_start offset by the paths before it)."""
    times, qs, offset = [], [], 0.0
    for p in paths.data.paths:
        if p.trajectory is None or not p.trajectory.points:
            continue
        for pt in p.trajectory.points:
            t = pt.time_from_start
            times.append(offset + t.sec + t.nanosec * 1e-9)
            qs.append(pt.positions)
        offset = times[-1] + 1e-3  # the next motion starts a millisecond later (strictly increasing times)
    if len(times) < 2 or robot is None or robot.is_point or len(qs[0]) != robot.dof:
        return None
    return np.asarray(times, float), np.asarray(qs, float)


def add_animation(glb: bytes, frames: dict[str, np.ndarray], times: np.ndarray, name: str = "motion") -> bytes:
    """The GLB with one glTF animation: nodes named in ``frames`` (node name -> (k, 4, 4) world
    poses at ``times``) get translation and rotation channels (LINEAR), their matrix replaced by TRS."""
    import json
    import struct

    from scipy.spatial.transform import Rotation

    magic, version, _ = struct.unpack_from("<III", glb, 0)
    jlen, jtype = struct.unpack_from("<II", glb, 12)
    doc = json.loads(glb[20:20 + jlen])
    rest = glb[20 + jlen:]
    blen, btype = struct.unpack_from("<II", rest, 0)
    binary = bytearray(rest[8:8 + blen])
    index = {n.get("name"): i for i, n in enumerate(doc["nodes"])}

    def put(arr: np.ndarray, kind: str) -> int:
        while len(binary) % 4:
            binary.append(0)
        data = np.ascontiguousarray(arr, dtype="<f4")
        doc.setdefault("bufferViews", []).append({"buffer": 0, "byteOffset": len(binary), "byteLength": data.nbytes})
        binary.extend(data.tobytes())
        acc = {"bufferView": len(doc["bufferViews"]) - 1, "componentType": 5126, "count": int(len(data)),
               "type": kind}
        if kind == "SCALAR":
            acc["min"], acc["max"] = [float(data.min())], [float(data.max())]
        doc.setdefault("accessors", []).append(acc)
        return len(doc["accessors"]) - 1

    t_acc = put(np.asarray(times, float), "SCALAR")
    samplers, channels = [], []
    for node_name, poses in frames.items():
        node = doc["nodes"][index[node_name]]
        node.pop("matrix", None)
        node["translation"] = [float(v) for v in poses[0][:3, 3]]
        quats = Rotation.from_matrix(poses[:, :3, :3]).as_quat()  # x, y, z, w: glTF's order
        for k in range(1, len(quats)):  # the short way round between samples
            if np.dot(quats[k], quats[k - 1]) < 0:
                quats[k] = -quats[k]
        node["rotation"] = [float(v) for v in quats[0]]
        for path, values, kind in (("translation", poses[:, :3, 3], "VEC3"), ("rotation", quats, "VEC4")):
            samplers.append({"input": t_acc, "output": put(values, kind), "interpolation": "LINEAR"})
            channels.append({"sampler": len(samplers) - 1, "target": {"node": index[node_name], "path": path}})
    doc.setdefault("animations", []).append({"name": name, "samplers": samplers, "channels": channels})
    while len(binary) % 4:
        binary.append(0)
    doc["buffers"][0]["byteLength"] = len(binary)
    text = json.dumps(doc, separators=(",", ":")).encode()
    text += b" " * (-len(text) % 4)
    body = struct.pack("<II", len(text), 0x4E4F534A) + text + struct.pack("<II", len(binary), 0x004E4942) + bytes(binary)
    return struct.pack("<III", magic, version, 12 + len(body)) + body
