"""The voxelize stage between files: a probabilistic voxel map from a scene, meshes, clouds and imports.

``run_voxelize(request)`` is what ``maintplan voxelize``, ``maintplan run`` and
``maintplan batch`` call.
"""

from __future__ import annotations

import math
import time
from pathlib import Path
from typing import Optional

import numpy as np

from maintplan_cli.artifacts.io import atomic_write_bytes, refs
from maintplan_cli.errors import InputError, UsageError
from maintplan_cli.geometry.poses import check_rigid, pose_matrix
from maintplan_cli.mapping.build import MapSpec, Scan, build_voxel_map
from maintplan_cli.mapping.formats import binvox_bytes, write_npy_grid
from maintplan_cli.mapping.grid import Sensor, check_resolution
from maintplan_cli.mapping.octomap_io import bt_bytes
from maintplan_cli.mapping.request import VoxelizeRequest
from maintplan_cli.runner import SILENT, Log, StageResult, finish


def parse_floats(text: Optional[str], n: tuple[int, ...], opt: str) -> Optional[list[float]]:
    """Comma-separated finite numbers, as many as one of ``n``; InputError naming ``opt`` otherwise."""
    if text is None:
        return None
    try:
        vals = [float(v) for v in text.replace(" ", "").split(",") if v != ""]
    except ValueError:
        raise InputError(f"{opt}: {text!r} is not a comma-separated list of numbers") from None
    if len(vals) not in n:
        raise InputError(f"{opt}: expected {' or '.join(map(str, n))} numbers, got {len(vals)}")
    if not all(math.isfinite(v) for v in vals):
        raise InputError(f"{opt}: numbers must be finite")
    return vals


def parse_pose(text: Optional[str]) -> np.ndarray:
    """A sensor pose: x,y,z,qx,qy,qz,qw or the 16 numbers of a 4x4 (row-major); identity for None."""
    vals = parse_floats(text, (7, 16), "--sensor-pose")
    if vals is None:
        return np.eye(4)
    if len(vals) == 7:
        q = np.asarray(vals[3:])
        if abs(np.linalg.norm(q) - 1.0) > 1e-3:
            raise UsageError(f"--sensor-pose: quaternion norm is {np.linalg.norm(q):.4g}, not 1 (not a rigid transform)")
        return pose_matrix(vals[:3], vals[3:])
    return check_rigid(np.asarray(vals).reshape(4, 4), "--sensor-pose")


def run_voxelize(req: VoxelizeRequest, log: Log = SILENT) -> StageResult:
    """Build the voxel map, write it (and the requested exports)."""
    t0 = time.perf_counter()
    if req.unknown not in ("occupied", "free"):
        raise UsageError(f"--unknown: {req.unknown!r} is not one of occupied, free")
    from maintplan_cli.geometry.units import check_unit_option

    check_unit_option(req.unit)
    check_exports(req)  # before any work: a missing extra or a bad export name must not cost the map
    if req.resolution is not None:
        check_resolution(req.resolution, "--resolution")
    b = parse_floats(req.box, (6,), "--box")
    clouds = list(req.cloud or [])
    poses = list(req.sensor_pose or [])
    if poses and len(poses) not in (1, len(clouds)):
        raise UsageError(f"--sensor-pose: give one for all clouds or one per --cloud ({len(clouds)})")
    if clouds and not poses:
        raise UsageError("--cloud needs --sensor-pose (where the sensor was; x,y,z,qx,qy,qz,qw)")
    mats = [parse_pose(p) for p in poses]
    scans = [Scan(c, mats[i if len(mats) > 1 else 0], req.fov) for i, c in enumerate(clouds)]
    spec = MapSpec(scene=req.scene, meshes=list(req.mesh or []), mesh_unit=req.unit,
                   box=(b[:3], b[3:]) if b else None, resolution=req.resolution, npy=req.npy,
                   npy_origin=parse_floats(req.origin, (3,), "--origin"), binvox=req.binvox, bt=req.octomap,
                   scans=scans, max_range=req.max_range, cameras=req.simulate_cameras, noise=req.noise,
                   cad_free=req.cad_free, assembly=req.assembly,
                   sensor=Sensor(req.p_hit, req.p_miss, *clamp_bounds(req), req.occupancy_threshold))
    grid, rep = build_voxel_map(spec, np.random.default_rng(req.seed))
    for w in rep.warnings:
        log.warn(w)
    paths = [req.scene, *spec.meshes, *clouds, req.npy, req.binvox, req.octomap]
    roles = ["scene", *["mesh"] * len(spec.meshes), *["cloud"] * len(clouds), "npy", "binvox", "bt"]
    extra = [f for f in dict.fromkeys(rep.files) if f not in paths]
    inputs = refs(req.output, *paths, *extra, roles=roles + ["mesh"] * len(extra))
    params = {"seed": req.seed, "resolution": grid.resolution, "origin": [float(v) for v in grid.origin],
              "max_range": req.max_range, "simulate_cameras": req.simulate_cameras, "noise": req.noise,
              "cad_free": req.cad_free, "assembly": req.assembly, "mesh_unit": req.unit, "fov_deg": req.fov,
              "meshes": rep.meshes, "scans": rep.scans}
    art = grid.to_artifact(inputs=inputs, params=params)
    art = art.model_copy(update={"timing": {"voxelize_s": round(time.perf_counter() - t0, 4)}})
    forbid = [p for p in paths if p is not None]
    occ = grid.occupied(req.unknown)
    # every export encoded first, then all written: a failure leaves none of them behind
    exports = []
    if req.export_npy is not None:
        exports.append((req.export_npy, write_npy_grid(req.export_npy, occ)))
    if req.export_binvox is not None:
        exports.append((req.export_binvox, binvox_bytes(occ, grid.origin, grid.resolution)))
    if req.export_octomap is not None:
        exports.append((req.export_octomap, bt_bytes(grid, full=req.export_octomap.suffix.lower() == ".ot")))
    write_all(exports, forbid)
    c = grid.counts()
    summary = {"output": str(req.output), "shape": list(grid.shape), "resolution": grid.resolution,
               "origin": [float(v) for v in grid.origin], "counts": c, "warnings": rep.warnings, "scans": rep.scans}
    return finish(req.output, art, summary, fmt=req.fmt, log=log, label="voxel map",
                  message=f"{list(grid.shape)} at {grid.resolution} m: {c['occupied']} occupied, "
                          f"{c['free']} free, {c['unknown']} unknown -> {req.output}")


def clamp_bounds(req: VoxelizeRequest) -> tuple[float, float]:
    """(min, max) clamping probabilities: --clamp min,max, else --clamp-min / --clamp-max."""
    if req.clamp is None:
        return req.clamp_min, req.clamp_max
    lo, hi = parse_floats(req.clamp, (2,), "--clamp")
    return lo, hi


EXPORT_SUFFIXES = {"export_npy": (".npy",), "export_binvox": (".binvox",), "export_octomap": (".bt", ".ot")}


def check_exports(req: VoxelizeRequest) -> None:
    """Export names and the optional OctoMap extra, checked before the map is built."""
    for name, suffixes in EXPORT_SUFFIXES.items():
        path = getattr(req, name)
        if path is not None and path.suffix.lower() not in suffixes:
            raise InputError(f"{req.flag(name)} {path}: give a file name ending in {' or '.join(suffixes)}")
    if req.octomap is not None or req.export_octomap is not None:
        from maintplan_cli.mapping.octomap_io import require_pyoctomap

        require_pyoctomap("--octomap" if req.octomap is not None else "--export-octomap")


def write_all(files: list[tuple[Path, bytes]], forbid: list[Path]) -> None:
    """Write every (path, bytes) atomically; on a failure remove the ones this call wrote."""
    done: list[Path] = []
    try:
        for path, payload in files:
            atomic_write_bytes(path, payload, forbid=forbid)
            done.append(Path(path))
    except BaseException:
        for path in done:
            path.unlink(missing_ok=True)
        raise
