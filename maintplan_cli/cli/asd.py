"""``maintplan asd MAP -o OUT``: adaptive space division of a voxel map (Algorithm 2)."""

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
)


def register(app: typer.Typer) -> None:
    @app.command("asd")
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
        seed: SeedOpt = 0,
        fmt: FormatOpt = None,
        quiet: QuietOpt = False,
        json_: JsonOpt = False,
    ) -> None:
        """Divide the map into octree cells by occupancy; each leaf gets a stepsize s_d = s_max * 0.5^d."""
        with user_errors(quiet):
            import os
            import time

            from maintplan_cli.artifacts.asdmap import ASDMap
            from maintplan_cli.artifacts.io import read_artifact, refs, write_artifact
            from maintplan_cli.artifacts.voxelmap import VoxelMap
            from maintplan_cli.asd.division import check_params, divide_grid
            from maintplan_cli.asd.lookup import to_asdmap_data
            from maintplan_cli.errors import InputError
            from maintplan_cli.mapping.grid import VoxelGrid

            check_format(fmt)
            if unknown not in ("occupied", "free"):
                raise InputError(f"--unknown: {unknown!r} is not one of occupied, free")
            check_params(1.0 if s_max is None else s_max, 0.5 if rho_limit is None else rho_limit, max_depth)
            t0 = time.perf_counter()
            vm = read_artifact(voxelmap, VoxelMap)
            grid = VoxelGrid.from_artifact(vm)
            t1 = time.perf_counter()
            res = divide_grid(grid, s_max=s_max, rho_limit=rho_limit, max_depth=max_depth, unknown=unknown)
            t2 = time.perf_counter()
            base = Path.cwd() if str(output) == "-" else Path(output).resolve().parent
            rel = Path(os.path.relpath(Path(voxelmap).resolve(), base)).as_posix()
            art = ASDMap(data=to_asdmap_data(res, rel), inputs=refs(output, voxelmap, roles=["voxelmap"]),
                         params={"s_max": res.s_max, "rho_limit": res.rho_limit, "max_depth": max_depth,
                                 "unknown": unknown, "s_max_default": s_max is None,
                                 "rho_limit_default": rho_limit is None, "seed": seed},
                         timing={"read_s": round(t1 - t0, 4), "divide_s": round(t2 - t1, 4)})
            write_artifact(output, art, fmt=fmt)
            files = []
            if plot is not None:
                from maintplan_cli.asd.plot import plot_division

                files = [str(f) for f in plot_division(res, grid.occupied(unknown), plot)]
            per_depth = art.data.leaves_per_depth
            info(f"[green]asd[/] {res.n_leaves} leaves (per depth {per_depth}), rho_global {res.rho_global:.4f}, "
                 f"s_max {res.s_max:.4g} m, s_min {res.s_min:.4g} m, rho_limit {res.rho_limit:.4g} -> {output}")
            emit_summary(json_, {"output": str(output), "leaves": res.n_leaves, "leaves_per_depth": per_depth,
                                 "rho_global": res.rho_global, "s_max": res.s_max, "s_min": res.s_min,
                                 "rho_limit": res.rho_limit, "max_depth": max_depth, "plots": files}, output)
