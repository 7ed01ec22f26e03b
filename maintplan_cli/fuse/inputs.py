"""Where fuse and the simulator find their geometry: the assembly behind an MP set, the scene camera.

An MP set records its relation graph in ``inputs`` and the relation graph its assembly
model, so ``fuse`` follows those references (checking their hashes) unless
``--assembly`` names the model. A scene camera is given in the world frame and is
brought into the assembly frame through the scene's assembly placement.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from maintplan_cli.errors import InputError
from maintplan_cli.fuse.visibility import CameraModel

#: how many ``inputs`` hops (mpset -> relgraph -> assembly) are followed at most.
MAX_HOPS = 3


@dataclass
class Geometry:
    """The assembly model, its meshes (assembly frame, CAD pose) and CAD poses."""

    path: Path
    assembly: object
    meshes: dict
    cad_poses: dict[str, np.ndarray]
    attributes: dict[str, dict]

    @property
    def ids(self) -> list[str]:
        return [c.id for c in self.assembly.components]


def kind_of(path: Path) -> str | None:
    """The ``kind`` of a JSON/YAML artifact file; None for other files or ones that do not parse."""
    if path.suffix.lower() not in (".json", ".yaml", ".yml") or not path.is_file():
        return None
    from maintplan_cli.artifacts.io import load_document

    try:
        doc = load_document(path)
    except InputError:
        return None
    return doc.get("kind") if isinstance(doc, dict) else None


def find_assembly(artifact_path: str | Path, inputs) -> Path | None:
    """The ``maintplan.assembly`` file among an artifact's inputs, followed up to MAX_HOPS deep."""
    from maintplan_cli.artifacts.io import read_artifact, resolve_input

    frontier = [(Path(artifact_path), list(inputs))]
    for _ in range(MAX_HOPS):
        nxt = []
        for owner, refs in frontier:
            for ref in refs:
                if ref.path == "-":
                    continue
                p = resolve_input(owner, ref)
                kind = kind_of(p)
                if kind == "maintplan.assembly":
                    return p
                if kind is not None and kind.startswith("maintplan."):
                    nxt.append((p, read_artifact(p).inputs))
        frontier = nxt
    return None


def load_geometry(path: str | Path, rng: np.random.Generator | None = None) -> Geometry:
    """Read an assembly model (relgraph's reader) and its meshes in metres, assembly frame, CAD pose.

    ``rng`` (from the request's seed) samples the surfaces when ``path`` is a mesh folder or STEP file.

    Meshes load through :func:`maintplan_cli.fuse.meshes.load` (numpy for STL).
    """
    from maintplan_cli.fuse.meshes import load
    from maintplan_cli.relgraph.io import load_model

    model = load_model(Path(path), rng=rng)
    asm = model.assembly
    poses = {c.id: (c.pose.matrix() if c.pose is not None else np.eye(4)) for c in asm.components}
    attrs = {c.id: dict(c.attributes) for c in asm.components}
    meshes = {}
    for i, c in enumerate(asm.components):
        if c.mesh is not None:
            m = load(model.base_dir / c.mesh, asm.unit_to_m, where=f"components[{i}].mesh {c.mesh}")
            meshes[c.id] = m if c.pose is None else m.transformed(poses[c.id])
    return Geometry(Path(path), asm, meshes, poses, attrs)


def scene_camera(scene, name: str | None = None) -> CameraModel | None:
    """The scene's camera (by name, else the first) in the assembly frame, or None."""
    cams = list(scene.cameras)
    if not cams:
        return None
    cam = cams[0]
    if name is not None:
        match = [c for c in cams if c.name == name]
        if not match:
            raise InputError(f"scene: no camera named {name!r} (cameras: {', '.join(c.name for c in cams)})")
        cam = match[0]
    place = scene.assembly.pose.matrix() if scene.assembly is not None else np.eye(4)
    T = np.linalg.inv(place) @ cam.pose.matrix()
    return CameraModel(T, cam.fov_deg, cam.max_range)


def parse_vec(text: str, n: int, what: str) -> np.ndarray:
    """'x,y,z' -> (n,) float; InputError naming the option otherwise."""
    try:
        v = np.array([float(s) for s in str(text).split(",")])
    except ValueError:
        raise InputError(f"{what} {text!r}: expected {n} comma-separated numbers") from None
    if v.shape != (n,) or not np.all(np.isfinite(v)):
        raise InputError(f"{what} {text!r}: expected {n} finite comma-separated numbers")
    return v


def scene_obstacles(scene, scene_path: str | Path) -> dict:
    """The scene's static meshes (boxes or mesh files) as ``scene:<name>`` -> TriMesh, assembly frame."""
    from maintplan_cli.fuse.meshes import TriMesh, box, load

    place = scene.assembly.pose.matrix() if scene.assembly is not None else np.eye(4)
    to_asm = np.linalg.inv(place)
    out = {}
    for i, sm in enumerate(scene.static):
        if sm.box is not None:
            mesh = box(sm.box)
        elif sm.mesh is None:  # a cylinder, sphere or inline mesh
            t = sm.primitive_trimesh()
            mesh = TriMesh(np.asarray(t.vertices, float), np.asarray(t.faces, np.int64))
        elif sm.mesh is not None:
            mesh = load(Path(scene_path).parent / sm.mesh, sm.unit_to_m, where=f"{scene_path}: static[{i}].mesh")
        else:
            continue
        out[f"scene:{sm.name}"] = mesh.transformed(to_asm @ sm.pose.matrix())
    return out
