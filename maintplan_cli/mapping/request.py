"""The request of the voxelize stage: every option, validated once for the CLI, run config and batch.

Ranges and choices belong on the fields (``Field(gt=0)``, ``Literal[...]``); see :mod:`maintplan_cli.runner`.
This module stays light (pydantic only), so a run config is checked without loading the stage.
"""

from __future__ import annotations

from pathlib import Path
from typing import Optional

from pydantic import Field

from maintplan_cli.runner import StageRequest


class VoxelizeRequest(StageRequest):
    """Options of ``maintplan voxelize`` (OctoMap's sensor model); lengths in m, angles in degrees."""

    flags = {**StageRequest.flags, "octomap": "--octomap", "export_octomap": "--export-octomap"}
    negations = {"cad_free": "--cad-unknown"}

    output: Path
    scene: Optional[Path] = Field(None, description="workspace box, resolution, static meshes, assembly, cameras")
    mesh: Optional[list[Path]] = Field(None, description="extra CAD meshes in the world frame")
    unit: Optional[str] = Field(None, description="unit mm|cm|m of --mesh files that state none (default: guessed)")
    box: Optional[str] = Field(None, description="workspace without a scene: xmin,ymin,zmin,xmax,ymax,zmax, m")
    resolution: Optional[float] = Field(None, gt=0, description="voxel edge, m, for --box/--npy")
    cloud: Optional[list[Path]] = Field(None, description="point clouds or depth frames, fused by ray casting")
    sensor_pose: Optional[list[str]] = Field(None, description="sensor pose per cloud (7 or 16 numbers)")
    fov: float = Field(60.0, gt=0, lt=180, description="horizontal field of view of depth frames, degrees")
    max_range: Optional[float] = Field(None, gt=0, description="rays longer than this only clear, m")
    npy: Optional[Path] = Field(None, description="import an occupancy .npy (x,y,z; 0 free)")
    origin: Optional[str] = Field(None, description="x,y,z of the --npy grid's corner, m")
    binvox: Optional[Path] = Field(None, description="import a .binvox grid")
    octomap: Optional[Path] = Field(None, description="import an OctoMap .bt or .ot")
    simulate_cameras: bool = Field(False, description="render and fuse a synthetic depth frame of every camera")
    noise: float = Field(0.002, ge=0, description="depth noise of simulated cameras, std dev, m")
    assembly: bool = Field(True, description="rasterise the scene's placed assembly")
    cad_free: bool = Field(True, description="voxels outside the CAD meshes are known free")
    p_hit: float = Field(0.7, gt=0.5, lt=1, description="P(occupied | hit)")
    p_miss: float = Field(0.4, gt=0, lt=0.5, description="P(occupied | ray passes)")
    clamp: Optional[str] = Field(None, description="clamping bounds min,max (as fuse --clamp); "
                                 "--clamp-min/--clamp-max are the old spelling")
    clamp_min: float = Field(0.1192, gt=0, lt=1, description="lower clamping probability")
    clamp_max: float = Field(0.971, gt=0, lt=1, description="upper clamping probability")
    occupancy_threshold: float = Field(0.5, gt=0, lt=1, description="occupied iff P >= this")
    export_npy: Optional[Path] = None
    export_binvox: Optional[Path] = None
    export_octomap: Optional[Path] = None
    unknown: str = Field("occupied", description="occupied|free: unknown voxels in exports")
    seed: int = 0
    fmt: Optional[str] = None
