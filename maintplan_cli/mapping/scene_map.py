"""From a scene file to a voxel map: static meshes, the placed assembly, simulated cameras.

The scene names its meshes relative to the scene file; the assembly model names its
component meshes relative to the model file; the assembly is placed in the world by
``assembly.pose`` (component pose first, then the placement).
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from maintplan_cli.errors import InputError
from maintplan_cli.mapping.grid import Sensor, VoxelGrid

MESH_SUFFIXES = (".stl", ".obj", ".ply", ".off", ".glb", ".gltf", ".3mf", ".dae")


@dataclass
class MapReport:
    """What went into the map (for params, the summary and warnings)."""

    meshes: list[str] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)
    files: list[Path] = field(default_factory=list)  # mesh files read (recorded as inputs)
    scans: list[dict] = field(default_factory=list)


def load_mesh(path: Path, unit_to_m: float = 1.0):
    """A trimesh mesh from a file, scaled to metres; InputError naming the file."""
    import trimesh

    if "#" in str(path):  # one instance of a STEP assembly (``asm.step#screw_1``)
        from maintplan_cli.geometry.meshes import load_mesh as load_any

        return load_any(path, unit_to_m)
    if not path.is_file():
        raise InputError(f"{path}: mesh file not found (paths are relative to the file that names them)")
    try:
        with warnings.catch_warnings(), np.errstate(all="ignore"):  # a corrupt file's casts: the checks below say why
            warnings.simplefilter("ignore")
            # unprocessed: processing drops the faces of a NaN vertex, which must be refused instead
            mesh = trimesh.load(str(path), force="mesh", process=False)
    except Exception as exc:  # trimesh raises many kinds
        raise InputError(f"{path}: cannot read mesh ({type(exc).__name__}: {exc})") from None
    if not isinstance(mesh, trimesh.Trimesh) or len(mesh.faces) == 0:
        raise InputError(f"{path}: has no triangles")
    if unit_to_m != 1.0:
        mesh.apply_scale(unit_to_m)
    from maintplan_cli.geometry.meshes import MAX_COORDINATE

    if not np.isfinite(mesh.vertices).all():
        raise InputError(f"{path}: mesh has non-finite vertex coordinates")
    far = float(np.abs(mesh.vertices).max())
    if far > MAX_COORDINATE:
        raise InputError(f"{path}: a vertex lies {far:.3g} m from the origin, beyond {MAX_COORDINATE:g} m "
                         "(wrong unit or a corrupt file?)")
    mesh = trimesh.Trimesh(vertices=mesh.vertices, faces=mesh.faces, process=True)  # merged, as trimesh.load did
    if not mesh.area > 0.0:
        raise InputError(f"{path}: every triangle has zero area (a degenerate mesh); export it again")
    return mesh


def load_mesh_in_unit(path: Path, unit: str | None, rep: MapReport | None = None, folder: Path | None = None):
    """A mesh file scaled to metres in the unit the file (or ``folder``'s assembly.json)
    states, else ``unit`` (mm|cm|m), else a guess, which goes to ``rep.warnings``."""
    import numpy as np

    from maintplan_cli.geometry.units import resolve_unit

    mesh = load_mesh(path, 1.0)
    choice = resolve_unit([Path(path)], folder, unit, lambda: float(np.max(mesh.extents)))
    if choice.source == "guess" and rep is not None:
        rep.warnings.append(f"{path}: {choice.reason}")
    if choice.to_m != 1.0:
        mesh.apply_scale(choice.to_m)
    return mesh


def scene_meshes(scene, scene_path: str | Path, report: MapReport | None = None, *,
                 assembly: bool = True) -> list[tuple[str, object]]:
    """World-frame meshes of a scene: ``[(name, trimesh.Trimesh)]``, static first, then assembly
    parts (unless ``assembly`` is False)."""
    from maintplan_cli.artifacts.io import read_artifact

    rep = report if report is not None else MapReport()
    d = getattr(scene, "data", scene)
    base = Path(scene_path).resolve().parent
    out = []
    for sm in d.static:
        if sm.mesh is not None:
            p = base / sm.mesh
            mesh = load_mesh(p, sm.unit_to_m)
            rep.files.append(p)
        else:  # a box, cylinder, sphere or inline mesh (the scene model checked its sizes)
            mesh = sm.primitive_trimesh()
        mesh.apply_transform(sm.pose.matrix())
        out.append((sm.name, mesh))
    if d.assembly is not None and assembly:
        model = base / d.assembly.model
        place = d.assembly.pose.matrix()
        if model.is_dir():
            files = sorted(f for f in model.iterdir() if f.suffix.lower() in MESH_SUFFIXES)
            if not files:
                raise InputError(f"{model}: assembly folder holds no mesh files ({', '.join(MESH_SUFFIXES)})")
            parts = [(f.stem, f, None, np.eye(4)) for f in files]
        else:
            from maintplan_cli.artifacts.assembly import Assembly

            asm = read_artifact(model, Assembly)
            rep.files.append(model)
            parts = [(c.id, model.parent / c.mesh, asm.data.unit_to_m, c.pose.matrix() if c.pose else np.eye(4))
                     for c in asm.data.components if c.mesh]
        for name, f, unit, T in parts:
            # a mesh folder: the unit its files or assembly.json state, else a guess
            mesh = load_mesh(f, unit) if unit is not None else load_mesh_in_unit(f, None, rep, folder=model)
            rep.files.append(f)
            mesh.apply_transform(place @ T)
            out.append((f"assembly:{name}", mesh))
    return out


def _check_inside(name: str, mesh, lo: np.ndarray, hi: np.ndarray, rep: MapReport) -> bool:
    b = mesh.bounds
    if np.any(b[0] >= hi) or np.any(b[1] <= lo):
        rep.warnings.append(f"mesh {name} lies outside the workspace box (ignored)")
        return False
    if np.any(b[0] < lo - 1e-9) or np.any(b[1] > hi + 1e-9):
        rep.warnings.append(f"mesh {name} extends outside the workspace box (clipped)")
    return True


def rasterise(grid: VoxelGrid, meshes, report: MapReport, *, cad_free: bool = True) -> np.ndarray:
    """Mark the meshes' voxels occupied in ``grid``; with ``cad_free`` the other voxels that are still
    unknown become known free (an import or a scan already in the grid is kept)."""
    from maintplan_cli.mapping.voxelize_mesh import voxelize_mesh

    lo, hi = grid.bounds
    occ = np.zeros(grid.shape, dtype=bool)
    for name, mesh in meshes:
        report.meshes.append(name)
        if _check_inside(name, mesh, lo, hi, report):
            occ |= voxelize_mesh(mesh, grid.origin, grid.resolution, grid.shape)
    if cad_free:
        grid.set_free(~occ & ~grid.known)
    grid.set_occupied(occ)
    return occ


def build_scene_map(scene, scene_path: str | Path, *, sensor: Sensor | None = None, cad_free: bool = True,
                    cameras: bool = False, noise: float = 0.002, rng: np.random.Generator | None = None,
                    report: MapReport | None = None, assembly: bool = True) -> tuple[VoxelGrid, MapReport]:
    """Voxel map of a scene: its workspace box at its resolution, the CAD meshes rasterised and,
    with ``cameras``, a synthetic depth frame of every scene camera fused in."""
    d = getattr(scene, "data", scene)
    rep = report if report is not None else MapReport()
    grid = VoxelGrid.empty(d.workspace.min, d.workspace.max, d.resolution, sensor)
    meshes = scene_meshes(scene, scene_path, rep, assembly=assembly)
    rasterise(grid, meshes, rep, cad_free=cad_free)
    if cameras:
        simulate_cameras(grid, d.cameras, meshes, rep, noise=noise, rng=rng)
    return grid, rep


def simulate_cameras(grid: VoxelGrid, cameras, meshes, rep: MapReport, *, noise: float,
                     rng: np.random.Generator | None) -> None:
    """Render each camera's depth frame from the meshes and fuse it into ``grid``."""
    import trimesh

    from maintplan_cli.mapping.depth_camera import render_depth
    from maintplan_cli.mapping.fusion import integrate_depth

    if not meshes:
        return
    world = trimesh.util.concatenate([m for _, m in meshes])
    for cam in cameras:
        T = cam.pose.matrix()
        depth = render_depth(world, T, width=cam.width, height=cam.height, fov_deg=cam.fov_deg,
                             max_range=cam.max_range, noise=noise, rng=rng)
        st = integrate_depth(grid, depth, cam.fov_deg, T, max_range=cam.max_range)
        rep.scans.append({"camera": cam.name, "points": st.points, "no_return": st.dropped_nan,
                          "occupied_updates": st.occupied_updates, "free_updates": st.free_updates})
