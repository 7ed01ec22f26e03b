"""Mesh helpers: primitives in assembled pose, booleans, loading with unit conversion.

Everything is in metres once loaded (``DESIGN.md``: SI at the edge). Loading errors
become one-line ``InputError`` messages that name the file.
"""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np

from maintplan_cli.errors import InputError
from maintplan_cli.geometry.units import UNITS, guess_unit  # noqa: F401  (re-exported: stable API)

#: facets of a cylinder: 48 keeps the chord error of a 4 mm screw under 2 µm (well
#: under the 10 µm distance tolerance) while a whole sample assembly stays small.
CYLINDER_SECTIONS = 48


MESH_SUFFIXES = (".stl", ".obj", ".glb", ".gltf", ".ply", ".off")
STEP_SUFFIXES = (".step", ".stp")


def step_supported() -> bool:
    """STEP files load through OpenCASCADE (``OCP``) when the ``step`` extra is installed."""
    import importlib.util

    return importlib.util.find_spec("OCP") is not None


#: what to do when a STEP file is met without the ``step`` extra
STEP_FIX = "install the step extra (pip install 'maintplan[step]') or export the part as STL/OBJ/GLB"


def box(lo, hi):
    """Axis-aligned box between corners ``lo`` and ``hi`` (m)."""
    import trimesh

    return trimesh.creation.box(bounds=np.array([lo, hi], dtype=float))


def cylinder_z(x: float, y: float, z0: float, z1: float, r: float, sections: int = CYLINDER_SECTIONS):
    """Solid cylinder of radius ``r`` along +z from ``z0`` to ``z1`` through (x, y)."""
    import trimesh

    T = np.eye(4)
    T[:3, 3] = [x, y, 0.5 * (z0 + z1)]
    return trimesh.creation.cylinder(radius=r, height=z1 - z0, sections=sections, transform=T)


def tube_z(x: float, y: float, z0: float, z1: float, r_in: float, r_out: float, sections: int = CYLINDER_SECTIONS):
    """Hollow tube (annulus) along +z from ``z0`` to ``z1``."""
    import trimesh

    T = np.eye(4)
    T[:3, 3] = [x, y, 0.5 * (z0 + z1)]
    return trimesh.creation.annulus(r_min=r_in, r_max=r_out, height=z1 - z0, sections=sections, transform=T)


def union(*meshes):
    """Boolean union (manifold engine)."""
    import trimesh

    if len(meshes) == 1:
        return meshes[0]
    return trimesh.boolean.union(list(meshes), engine="manifold")


def difference(a, *cutters):
    """``a`` minus every cutter (manifold engine)."""
    import trimesh

    return trimesh.boolean.difference([a, *cutters], engine="manifold")


def load_mesh(path: str | Path, scale: float = 1.0, where: str | None = None):
    """Load one mesh file as a single ``trimesh.Trimesh`` scaled to metres.

    Scenes (GLB/OBJ with several objects) are flattened in their own frames;
    ``file.step#instance`` is one instance of a STEP assembly (metres, its placement
    applied; the ``step`` extra). Raises
    InputError naming the file when it does not load or holds no triangles.
    """
    import trimesh

    text = str(path)
    if "#" in text and Path(text.split("#", 1)[0]).suffix.lower() in STEP_SUFFIXES:
        # ``assembly.step#instance``: one instance of a STEP assembly, tessellated by OCP
        file, inst = text.split("#", 1)
        if not step_supported():
            raise InputError(f"{where or file}: a STEP instance, and reading STEP needs OpenCASCADE: {STEP_FIX}")
        from maintplan_cli.cad.model import step_instance_mesh

        mesh = step_instance_mesh(Path(file), inst)
        if scale != 1.0:
            mesh.apply_scale(scale)
        return mesh
    p = Path(path)
    label = where or str(p)
    if not p.is_file():
        raise InputError(f"{label}: mesh file not found (check the path; mesh paths are relative to the model)")
    try:
        with warnings.catch_warnings(), np.errstate(all="ignore"):  # a corrupt file's casts: the checks below say why
            warnings.simplefilter("ignore")
            loaded = trimesh.load(str(p), force="mesh", process=False)
    except Exception as exc:  # any parser error of any format
        msg = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise InputError(f"{label}: mesh does not load ({msg}); export it again as STL/OBJ/PLY/GLB") from None
    if not isinstance(loaded, trimesh.Trimesh) or len(loaded.faces) == 0:
        raise InputError(f"{label}: mesh is empty (no triangles); export the part again")
    if not np.all(np.isfinite(loaded.vertices)):
        raise InputError(f"{label}: mesh has non-finite vertex coordinates")
    if not (np.isfinite(scale) and scale > 0):
        raise InputError(f"{label}: unit factor {scale} must be a finite number > 0")
    vertices = np.asarray(loaded.vertices, dtype=float) * scale
    far = float(np.abs(vertices).max()) if len(vertices) else 0.0
    if far > MAX_COORDINATE:
        raise InputError(f"{label}: a vertex lies {far:.3g} m from the origin, beyond {MAX_COORDINATE:g} m "
                         "(wrong unit or a corrupt file?)")
    mesh = trimesh.Trimesh(vertices=vertices, faces=loaded.faces, process=True)
    if len(mesh.faces) == 0 or not mesh.area > 0.0:
        raise InputError(f"{label}: every triangle has zero area (a degenerate mesh); export the part again")
    return mesh


# no part or scene mesh is this far from the origin, m (a coordinate beyond it is a unit or file error)
MAX_COORDINATE = 1e4


def posed(mesh, pose_matrix: np.ndarray | None):
    """A copy of ``mesh`` moved by the (4, 4) pose (None: unchanged)."""
    if pose_matrix is None:
        return mesh
    m = mesh.copy()
    m.apply_transform(pose_matrix)
    return m
