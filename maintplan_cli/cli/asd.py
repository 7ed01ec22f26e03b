"""``maintplan asd MAP -o OUT``: adaptive space division of a voxel map (Algorithm 2)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Optional

import typer

from maintplan_cli.cli.common import OutputOpt, stage_command


def register(app: typer.Typer) -> None:
    @stage_command(app, "asd", "asd.run:run_asd", "asd.request:AsdRequest")
    def asd_cmd(
        voxelmap: Annotated[Path, typer.Argument(help="A maintplan.voxelmap artifact.")],
        output: OutputOpt,
        s_max: Annotated[Optional[float], typer.Option(
            "--s-max", help="Stepsize of the root, m (default: 2 voxels * 2^max_depth, at most half the map).")] = None,
        rho_limit: Annotated[Optional[float], typer.Option(
            "--rho-limit", help="Divide cells with occupancy above this, in [0, 1] "
            "(default: half the global occupancy, within 0.005..0.25).")] = None,
        max_depth: Annotated[int, typer.Option("--max-depth", help="Deepest tree level (paper: 3).")] = 3,
        unknown: Annotated[str, typer.Option("--unknown", help="occupied|free: how unknown voxels count.")] = "occupied",
        plot: Annotated[Optional[Path], typer.Option("--plot", help="Folder for PNG slices (Fig. 7-8).")] = None,
    ) -> None:
        """Divide the map into octree cells by occupancy; each leaf gets a stepsize s_d = s_max * 0.5^d."""
