"""scene.glb: the run's 3D scene (static meshes, the placed assembly, the paths) via trimesh.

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
    if len(scene.geometry) == 0:
        # an empty scene is still a valid GLB: a marker at the origin keeps viewers happy
        scene.add_geometry(trimesh.creation.axis(origin_size=0.01), node_name="origin", geom_name="origin")
    return scene.export(file_type="glb"), len(scene.geometry)
