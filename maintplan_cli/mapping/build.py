"""``voxelize`` as a library call: combine a scene, meshes, imports and scans into one voxel map.

Which grid: the scene's workspace box and resolution; else an explicit ``box`` and
``resolution``; else the first imported grid (``.npy``/``.binvox``/OctoMap). Imports given
with another grid are resampled at its voxel centres. Then CAD meshes are rasterised
(occupied over everything; with ``cad_free`` the voxels still unknown become free), then
scans are fused in the order given.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from maintplan_cli.errors import InputError, UsageError
from maintplan_cli.mapping.grid import Sensor, VoxelGrid
from maintplan_cli.mapping.scene_map import MapReport, load_mesh_in_unit


@dataclass
class Scan:
    """A point cloud (n, 3) or depth frame (h, w) file with the sensor pose (4, 4) in the world.

    Cloud points are in the sensor frame; with the identity pose they are world points seen
    from the world origin."""

    path: Path
    pose: np.ndarray
    fov_deg: float = 60.0


@dataclass
class MapSpec:
    scene: Path | None = None
    meshes: list[Path] = field(default_factory=list)
    mesh_unit: str | None = None  # --unit mm|cm|m of --mesh files that state none (None: guessed, warned)
    box: tuple[list[float], list[float]] | None = None
    resolution: float | None = None
    npy: Path | None = None
    npy_origin: list[float] | None = None
    binvox: Path | None = None
    bt: Path | None = None
    scans: list[Scan] = field(default_factory=list)
    max_range: float | None = None
    cameras: bool = False
    noise: float = 0.002
    cad_free: bool = True
    assembly: bool = True  # rasterise the scene's placed assembly (off: the map holds only the cell)
    sensor: Sensor = field(default_factory=Sensor)


def resample_into(grid: VoxelGrid, occ: np.ndarray, origin, resolution: float, known: np.ndarray | None = None) -> int:
    """Copy an imported occupancy into ``grid`` at its voxel centres (only ``known`` source
    voxels, all by default); returns the voxels set."""
    ii = np.indices(grid.shape).reshape(3, -1).T
    centres = grid.centers(ii)
    src = np.floor((centres - np.asarray(origin, float)) / resolution).astype(np.int64)
    inside = np.all((src >= 0) & (src < np.asarray(occ.shape)), axis=1)
    if known is not None:
        inside[inside] = known[src[inside, 0], src[inside, 1], src[inside, 2]]
    s, d = src[inside], ii[inside]
    o = occ[s[:, 0], s[:, 1], s[:, 2]]
    mask_occ = np.zeros(grid.shape, bool)
    mask_free = np.zeros(grid.shape, bool)
    mask_occ[d[o, 0], d[o, 1], d[o, 2]] = True
    mask_free[d[~o, 0], d[~o, 1], d[~o, 2]] = True
    grid.set_free(mask_free)
    grid.set_occupied(mask_occ)
    return int(inside.sum())


def build_voxel_map(spec: MapSpec, rng: np.random.Generator | None = None) -> tuple[VoxelGrid, MapReport]:
    """Build the map the spec describes (pure: reads files, prints nothing)."""
    from maintplan_cli.mapping.formats import read_binvox, read_npy_grid
    from maintplan_cli.mapping.grid import check_resolution
    from maintplan_cli.mapping.scene_map import rasterise, scene_meshes, simulate_cameras

    rep = MapReport()
    imports = []
    if spec.npy is not None:
        if spec.npy_origin is None or spec.resolution is None:
            raise UsageError(f"{spec.npy}: --npy needs --origin x,y,z and --resolution r")
        imports.append((read_npy_grid(spec.npy), np.asarray(spec.npy_origin, float),
                        check_resolution(spec.resolution, "--resolution")))
    if spec.binvox is not None:
        imports.append(read_binvox(spec.binvox))
    bt_grid = None
    if spec.bt is not None:
        from maintplan_cli.mapping.octomap_io import read_bt

        bt_grid = read_bt(spec.bt, spec.sensor)
    scene = None
    if spec.scene is not None:
        from maintplan_cli.artifacts.scene import read_scene

        scene = read_scene(spec.scene)
        d = scene.data
        try:
            grid = VoxelGrid.empty(d.workspace.min, d.workspace.max, d.resolution, spec.sensor)
        except InputError as exc:
            raise InputError(f"{spec.scene}: data.workspace: {exc}") from None
    elif spec.box is not None:
        if spec.resolution is None:
            raise UsageError("--box needs --resolution r (m)")
        try:
            grid = VoxelGrid.empty(spec.box[0], spec.box[1], spec.resolution, spec.sensor)
        except InputError as exc:
            raise UsageError(f"--box/--resolution: {exc}") from None
    elif imports:
        occ, org, res = imports.pop(0)
        grid = VoxelGrid.from_occupancy(occ, org, res, spec.sensor)
    elif bt_grid is not None:
        grid, bt_grid = bt_grid, None
    else:
        raise UsageError("no map to build: give --scene, --box with --resolution, --npy, --binvox or --bt")
    meshes = scene_meshes(scene, spec.scene, rep, assembly=spec.assembly) if scene is not None else []
    for p in spec.meshes:
        meshes.append((p.stem, load_mesh_in_unit(p, spec.mesh_unit, rep)))
        rep.files.append(p)
    # imports are kept where they are known; CAD occupies its voxels over them
    for occ, org, res in imports:
        resample_into(grid, occ, org, res)
    if bt_grid is not None:
        resample_into(grid, bt_grid.occupied(unknown="free"), bt_grid.origin, bt_grid.resolution, bt_grid.known)
    if meshes or scene is not None:  # a scene is the CAD model of the cell, even without meshes
        rasterise(grid, meshes, rep, cad_free=spec.cad_free)
    if spec.cameras:
        if scene is None or not scene.data.cameras:
            raise InputError("--simulate-cameras needs a --scene with cameras")
        simulate_cameras(grid, scene.data.cameras, meshes, rep, noise=spec.noise, rng=rng)
    for scan in spec.scans:
        fuse_scan_file(grid, scan, spec.max_range, rep)
    warning = unknown_warning(grid)
    if warning:
        rep.warnings.append(warning)
    return grid, rep


MOSTLY_UNKNOWN = 0.5  # the share of unknown voxels above which a written map is worth a warning


def unknown_warning(grid: VoxelGrid) -> str | None:
    """A one-line warning when most of the map is unknown (planners count unknown voxels as
    occupied by default, so every query in it would be in collision), else None."""
    c = grid.counts()
    n = sum(c.values())
    if c["unknown"] <= MOSTLY_UNKNOWN * n:
        return None
    share = "all" if c["unknown"] == n else f"{100.0 * c['unknown'] / n:.0f}%"
    return (f"the map is {share} unknown ({c['unknown']} of {n} voxels): pathplan and asd count unknown voxels as "
            "occupied; add CAD (--scene, --mesh), clouds (--cloud) or --simulate-cameras, or plan with --unknown free")


def fuse_scan_file(grid: VoxelGrid, scan: Scan, max_range: float | None, rep: MapReport) -> None:
    from maintplan_cli.geometry.poses import check_rigid, transform_points
    from maintplan_cli.mapping.clouds import read_cloud
    from maintplan_cli.mapping.fusion import integrate_depth, integrate_points

    T = check_rigid(scan.pose, f"{scan.path}: sensor pose")
    data = read_cloud(scan.path)
    if data.shape[1] == 3:  # (n, 3) points; any other (h, w) array is a depth frame
        with np.errstate(invalid="ignore"):
            pts = transform_points(T, data)
        st = integrate_points(grid, pts, T[:3, 3], max_range=max_range)
    else:
        st = integrate_depth(grid, data, scan.fov_deg, T, max_range=max_range)
    rep.scans.append({"file": str(scan.path), "points": st.points, "dropped_nan": st.dropped_nan,
                      "occupied_updates": st.occupied_updates, "free_updates": st.free_updates})
    if st.dropped_nan:
        rep.warnings.append(f"{scan.path}: dropped {st.dropped_nan} of {st.points} points with NaN/inf or no return")
