"""``maintplan voxelize``: a probabilistic voxel map from CAD meshes, depth data and grid imports."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Optional

import typer

from maintplan_cli.cli.common import (
    FormatOpt,
    JsonOpt,
    OutputOpt,
    QuietOpt,
    SeedOpt,
    check_format,
    emit_summary,
    info,
    user_errors,
    warn,
)


def _floats(text: Optional[str], n: tuple[int, ...], opt: str) -> Optional[list[float]]:
    from maintplan_cli.errors import InputError

    if text is None:
        return None
    try:
        vals = [float(v) for v in text.replace(" ", "").split(",") if v != ""]
    except ValueError:
        raise InputError(f"{opt}: {text!r} is not a comma-separated list of numbers") from None
    if len(vals) not in n:
        raise InputError(f"{opt}: expected {' or '.join(map(str, n))} numbers, got {len(vals)}")
    import math

    if not all(math.isfinite(v) for v in vals):
        raise InputError(f"{opt}: numbers must be finite")
    return vals


def _pose(text: Optional[str]):
    import numpy as np

    from maintplan_cli.geometry.poses import check_rigid, pose_matrix

    vals = _floats(text, (7, 16), "--sensor-pose")
    if vals is None:
        return np.eye(4)
    if len(vals) == 7:
        from maintplan_cli.errors import InputError

        q = np.asarray(vals[3:])
        if abs(np.linalg.norm(q) - 1.0) > 1e-3:
            raise InputError(f"--sensor-pose: quaternion norm is {np.linalg.norm(q):.4g}, not 1 (not a rigid transform)")
        return pose_matrix(vals[:3], vals[3:])
    return check_rigid(np.asarray(vals).reshape(4, 4), "--sensor-pose")


def register(app: typer.Typer) -> None:
    @app.command("voxelize")
    def voxelize_cmd(
        output: OutputOpt,
        scene: Annotated[Optional[Path], typer.Option("--scene", help="Scene file: workspace box, resolution, "
                                                      "static meshes, placed assembly, cameras.")] = None,
        mesh: Annotated[Optional[list[Path]], typer.Option("--mesh", help="Extra CAD mesh in the world frame "
                                                           "(repeatable).")] = None,
        unit: Annotated[float, typer.Option("--unit", help="Factor from --mesh units to metres.")] = 1.0,
        box: Annotated[Optional[str], typer.Option("--box", help="Workspace without a scene: "
                                                   "xmin,ymin,zmin,xmax,ymax,zmax (m).")] = None,
        resolution: Annotated[Optional[float], typer.Option("--resolution", help="Voxel edge (m) for --box/--npy.")] = None,
        cloud: Annotated[Optional[list[Path]], typer.Option("--cloud", help="Point cloud (.ply/.pcd/.npy (n,3)) or "
                                                            "depth frame (.npy (h,w)), fused by ray casting.")] = None,
        sensor_pose: Annotated[Optional[list[str]], typer.Option(
            "--sensor-pose", help="Sensor pose per --cloud: x,y,z,qx,qy,qz,qw or 16 numbers of a 4x4 (row-major); "
            "one for all or one each.")] = None,
        fov: Annotated[float, typer.Option("--fov", help="Horizontal field of view of depth frames, degrees.")] = 60.0,
        max_range: Annotated[Optional[float], typer.Option("--max-range", help="Rays longer than this only clear "
                                                           "(m; default unlimited).")] = None,
        npy: Annotated[Optional[Path], typer.Option("--npy", help="Import an occupancy .npy (x,y,z; 0 free).")] = None,
        origin: Annotated[Optional[str], typer.Option("--origin", help="x,y,z of the --npy grid's corner (m).")] = None,
        binvox: Annotated[Optional[Path], typer.Option("--binvox", help="Import a .binvox grid.")] = None,
        bt: Annotated[Optional[Path], typer.Option("--octomap", "--bt", help="Import an OctoMap .bt or .ot "
                                                   "(extra: maintplan[octomap]).")] = None,
        simulate_cameras: Annotated[bool, typer.Option("--simulate-cameras", help="Render and fuse a synthetic depth "
                                                       "frame of every scene camera.")] = False,
        noise: Annotated[float, typer.Option("--noise", help="Depth noise of simulated cameras, std dev (m).")] = 0.002,
        assembly: Annotated[bool, typer.Option("--assembly/--no-assembly", help="Rasterise the scene's placed "
                                               "assembly (off: only the cell, e.g. to plan up to contact).")] = True,
        cad_free: Annotated[bool, typer.Option("--cad-free/--cad-unknown", help="Voxels outside the CAD meshes are "
                                               "known free (else unknown until seen).")] = True,
        p_hit: Annotated[float, typer.Option("--p-hit", help="Sensor model: P(occupied | hit) (OctoMap's).")] = 0.7,
        p_miss: Annotated[float, typer.Option("--p-miss", help="P(occupied | ray passes).")] = 0.4,
        clamp_min: Annotated[float, typer.Option("--clamp-min", help="Lower clamping probability.")] = 0.1192,
        clamp_max: Annotated[float, typer.Option("--clamp-max", help="Upper clamping probability.")] = 0.971,
        threshold: Annotated[float, typer.Option("--occupancy-threshold", help="Occupied iff P >= this.")] = 0.5,
        export_npy: Annotated[Optional[Path], typer.Option("--export-npy", help="Also write the occupancy as .npy "
                                                           "(uint8, 1 occupied).")] = None,
        export_binvox: Annotated[Optional[Path], typer.Option("--export-binvox", help="Also write a .binvox.")] = None,
        export_bt: Annotated[Optional[Path], typer.Option("--export-octomap", "--export-bt", help="Also write an "
                                                          "OctoMap .bt (occupied/free) or .ot (exact log-odds) of the "
                                                          "known voxels (extra: maintplan[octomap]).")] = None,
        unknown: Annotated[str, typer.Option("--unknown", help="occupied|free: unknown voxels in exports.")] = "occupied",
        seed: SeedOpt = 0,
        fmt: FormatOpt = None,
        quiet: QuietOpt = False,
        json_: JsonOpt = False,
    ) -> None:
        """Build a probabilistic voxel map (OctoMap sensor model) from a scene, meshes, clouds and imports."""
        with user_errors(quiet):
            import time

            import numpy as np

            from maintplan_cli.artifacts.io import atomic_write_bytes, refs, write_artifact
            from maintplan_cli.errors import InputError, UsageError
            from maintplan_cli.mapping.build import MapSpec, Scan, build_voxel_map
            from maintplan_cli.mapping.formats import binvox_bytes, write_npy_grid
            from maintplan_cli.mapping.grid import Sensor, check_resolution

            check_format(fmt)
            t0 = time.perf_counter()
            if unknown not in ("occupied", "free"):
                raise UsageError(f"--unknown: {unknown!r} is not one of occupied, free")
            if resolution is not None:
                check_resolution(resolution, "--resolution")
            b = _floats(box, (6,), "--box")
            clouds = list(cloud or [])
            poses = list(sensor_pose or [])
            if poses and len(poses) not in (1, len(clouds)):
                raise UsageError(f"--sensor-pose: give one for all clouds or one per --cloud ({len(clouds)})")
            if clouds and not poses:
                raise InputError("--cloud needs --sensor-pose (where the sensor was; x,y,z,qx,qy,qz,qw)")
            mats = [_pose(p) for p in poses]
            scans = [Scan(c, mats[i if len(mats) > 1 else 0], fov) for i, c in enumerate(clouds)]
            spec = MapSpec(scene=scene, meshes=list(mesh or []), mesh_unit=unit,
                           box=(b[:3], b[3:]) if b else None, resolution=resolution, npy=npy,
                           npy_origin=_floats(origin, (3,), "--origin"), binvox=binvox, bt=bt, scans=scans,
                           max_range=max_range, cameras=simulate_cameras, noise=noise, cad_free=cad_free,
                           assembly=assembly,
                           sensor=Sensor(p_hit, p_miss, clamp_min, clamp_max, threshold))
            grid, rep = build_voxel_map(spec, np.random.default_rng(seed))
            for w in rep.warnings:
                warn(w)
            paths = [scene, *spec.meshes, *clouds, npy, binvox, bt]
            roles = ["scene", *["mesh"] * len(spec.meshes), *["cloud"] * len(clouds), "npy", "binvox", "bt"]
            extra = [f for f in dict.fromkeys(rep.files) if f not in paths]
            inputs = refs(output, *paths, *extra, roles=roles + ["mesh"] * len(extra))
            params = {"seed": seed, "resolution": grid.resolution, "origin": [float(v) for v in grid.origin],
                      "max_range": max_range, "simulate_cameras": simulate_cameras, "noise": noise,
                      "cad_free": cad_free, "assembly": assembly, "mesh_unit": unit, "fov_deg": fov, "meshes": rep.meshes,
                      "scans": rep.scans}
            art = grid.to_artifact(inputs=inputs, params=params)
            art = art.model_copy(update={"timing": {"voxelize_s": round(time.perf_counter() - t0, 4)}})
            forbid = [p for p in paths if p is not None]
            occ = grid.occupied(unknown)
            if export_npy is not None:
                atomic_write_bytes(export_npy, write_npy_grid(export_npy, occ), forbid=forbid)
            if export_binvox is not None:
                atomic_write_bytes(export_binvox, binvox_bytes(occ, grid.origin, grid.resolution), forbid=forbid)
            if export_bt is not None:
                from maintplan_cli.mapping.octomap_io import bt_bytes

                atomic_write_bytes(export_bt, bt_bytes(grid, full=export_bt.suffix.lower() == ".ot"), forbid=forbid)
            write_artifact(output, art, fmt=fmt)
            c = grid.counts()
            info(f"[green]voxel map[/] {list(grid.shape)} at {grid.resolution} m: {c['occupied']} occupied, "
                 f"{c['free']} free, {c['unknown']} unknown -> {output}")
            emit_summary(json_, {"output": str(output), "shape": list(grid.shape), "resolution": grid.resolution,
                                 "origin": [float(v) for v in grid.origin], "counts": c, "warnings": rep.warnings,
                                 "scans": rep.scans}, output)
