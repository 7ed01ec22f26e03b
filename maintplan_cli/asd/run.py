"""The asd stage between files: adaptive space division of a voxel map (Algorithm 2), write the asdmap.

``run_asd(request)`` is what ``maintplan asd``, ``maintplan run``, ``maintplan batch``
and ``pathplan`` (given a plain voxel map) call.
"""

from __future__ import annotations

import os
import time
from pathlib import Path

from maintplan_cli.artifacts.asdmap import ASDMap
from maintplan_cli.artifacts.io import read_artifact, refs
from maintplan_cli.artifacts.voxelmap import VoxelMap
from maintplan_cli.asd.division import check_params, divide_grid
from maintplan_cli.asd.lookup import to_asdmap_data
from maintplan_cli.asd.request import AsdRequest
from maintplan_cli.errors import UsageError
from maintplan_cli.mapping.grid import VoxelGrid
from maintplan_cli.runner import SILENT, Log, StageResult, finish


def run_asd(req: AsdRequest, log: Log = SILENT) -> StageResult:
    """Divide the map into octree cells by occupancy; write the asdmap (leaves and their stepsizes)."""
    if req.unknown not in ("occupied", "free"):
        raise UsageError(f"--unknown: {req.unknown!r} is not one of occupied, free")
    check_params(1.0 if req.s_max is None else req.s_max, 0.5 if req.rho_limit is None else req.rho_limit,
                 req.max_depth)
    output = req.output
    t0 = time.perf_counter()
    vm = read_artifact(req.voxelmap, VoxelMap)
    grid = VoxelGrid.from_artifact(vm)
    cells = 2 ** req.max_depth
    if cells > 2 * max(vm.data.shape):
        raise UsageError(f"--max-depth {req.max_depth}: {cells} cells per axis at that depth, finer than the "
                         f"{max(vm.data.shape)} voxels of {req.voxelmap} (use at most "
                         f"{max(0, (2 * max(vm.data.shape)).bit_length() - 1)})")
    t1 = time.perf_counter()
    res = divide_grid(grid, s_max=req.s_max, rho_limit=req.rho_limit, max_depth=req.max_depth, unknown=req.unknown)
    t2 = time.perf_counter()
    base = Path.cwd() if str(output) == "-" else Path(output).resolve().parent
    rel = Path(os.path.relpath(Path(req.voxelmap).resolve(), base)).as_posix()
    art = ASDMap(data=to_asdmap_data(res, rel), inputs=refs(output, req.voxelmap, roles=["voxelmap"]),
                 params={"s_max": res.s_max, "rho_limit": res.rho_limit, "max_depth": req.max_depth,
                         "unknown": req.unknown, "s_max_default": req.s_max is None,
                         "rho_limit_default": req.rho_limit is None, "seed": req.seed},
                 timing={"read_s": round(t1 - t0, 4), "divide_s": round(t2 - t1, 4)})
    per_depth = art.data.leaves_per_depth
    summary = {"output": str(output), "leaves": res.n_leaves, "leaves_per_depth": per_depth,
               "rho_global": res.rho_global, "s_max": res.s_max, "s_min": res.s_min, "rho_limit": res.rho_limit,
               "max_depth": req.max_depth, "plots": []}
    result = finish(output, art, summary, fmt=req.fmt)
    if req.plot is not None:
        from maintplan_cli.asd.plot import plot_division  # matplotlib: only when asked

        summary["plots"] = [str(f) for f in plot_division(res, grid.occupied(req.unknown), req.plot)]
    log.done("asd", f"{res.n_leaves} leaves (per depth {per_depth}), rho_global {res.rho_global:.4f}, "
             f"s_max {res.s_max:.4g} m, s_min {res.s_min:.4g} m, rho_limit {res.rho_limit:.4g} -> {output}")
    return result
