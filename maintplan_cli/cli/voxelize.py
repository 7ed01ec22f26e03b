"""``maintplan voxelize``: a probabilistic voxel map from CAD meshes, depth data and grid imports."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Optional

import typer

from maintplan_cli.cli.common import OutputOpt, stage_command


def register(app: typer.Typer) -> None:
    @stage_command(app, "voxelize", "mapping.run:run_voxelize", "mapping.request:VoxelizeRequest")
    def voxelize_cmd(
        output: OutputOpt,
        scene: Annotated[Optional[Path], typer.Option("--scene", help="Scene file: workspace box, resolution, "
                                                      "static meshes, placed assembly, cameras.")] = None,
        mesh: Annotated[Optional[list[Path]], typer.Option("--mesh", help="Extra CAD mesh in the world frame "
                                                           "(repeatable).")] = None,
        unit: Annotated[Optional[str], typer.Option("--unit", help="Unit mm|cm|m of --mesh files that state none "
                                                    "(default: guessed, with a warning).")] = None,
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
        octomap: Annotated[Optional[Path], typer.Option("--octomap", "--bt", help="Import an OctoMap .bt or .ot "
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
        clamp: Annotated[Optional[str], typer.Option("--clamp", help="Clamping bounds min,max of the log-odds, as "
                                                     "probabilities (as fuse --clamp; default 0.1192,0.971).")] = None,
        clamp_min: Annotated[float, typer.Option("--clamp-min", help="Old spelling of --clamp's min.")] = 0.1192,
        clamp_max: Annotated[float, typer.Option("--clamp-max", help="Old spelling of --clamp's max.")] = 0.971,
        occupancy_threshold: Annotated[float, typer.Option("--occupancy-threshold", help="Occupied iff P >= this.")] = 0.5,
        export_npy: Annotated[Optional[Path], typer.Option("--export-npy", help="Also write the occupancy as .npy "
                                                           "(uint8, 1 occupied).")] = None,
        export_binvox: Annotated[Optional[Path], typer.Option("--export-binvox", help="Also write a .binvox.")] = None,
        export_octomap: Annotated[Optional[Path], typer.Option("--export-octomap", "--export-bt", help="Also write an "
                                                          "OctoMap .bt (occupied/free) or .ot (exact log-odds) of the "
                                                          "known voxels (extra: maintplan[octomap]).")] = None,
        unknown: Annotated[str, typer.Option("--unknown", help="occupied|free: unknown voxels in exports.")] = "occupied",
    ) -> None:
        """Build a probabilistic voxel map (OctoMap sensor model) from a scene, meshes, clouds and imports."""
