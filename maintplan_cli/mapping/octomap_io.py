"""OctoMap ``.bt`` files (binary, max-likelihood trees) through the optional ``pyoctomap`` extra.

A ``.bt`` keeps each known voxel as occupied or free only; importing gives a fully
*known where the tree has nodes* grid at the tree's resolution, with log-odds at the
clamping bounds (what OctoMap itself reads back). The grid's origin must lie on the
resolution lattice, as OctoMap's keys do, for an export to keep voxels one to one.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from maintplan_cli.errors import InputError
from maintplan_cli.mapping.grid import Sensor, VoxelGrid


def _pyoctomap():
    try:
        import pyoctomap
    except ImportError:
        raise InputError("OctoMap .bt files need the optional extra: pip install 'maintplan[octomap]'") from None
    return pyoctomap


def read_bt(path: str | Path, sensor: Sensor | None = None) -> VoxelGrid:
    """Grid of a ``.bt`` tree: its leaves' bounding box at its resolution; unseen voxels unknown."""
    oc = _pyoctomap()
    p = Path(path)
    if not p.is_file():
        raise InputError(f"{p}: no such file (check the --bt path)")
    tree = oc.OcTree(0.1)
    if not tree.readBinary(str(p)):
        raise InputError(f"{p}: not a readable OctoMap binary tree (.bt)")
    res = float(tree.getResolution())
    leaves = [(np.asarray(lf.getCoordinate(), float), float(lf.getSize()), bool(tree.isNodeOccupied(lf.current_node)))
              for lf in tree.begin_leafs()]
    if not leaves:
        raise InputError(f"{p}: the tree has no nodes (an empty map)")
    lo = np.min([c - s / 2 for c, s, _ in leaves], axis=0)
    hi = np.max([c + s / 2 for c, s, _ in leaves], axis=0)
    k_lo = np.floor(lo / res + 1e-6).astype(np.int64)
    k_hi = np.ceil(hi / res - 1e-6).astype(np.int64)
    grid = VoxelGrid.empty(k_lo * res, k_hi * res, res, sensor)
    occ = np.zeros(grid.shape, bool)
    free = np.zeros(grid.shape, bool)
    for c, s, is_occ in leaves:
        a = np.floor((c - s / 2) / res + 1e-6).astype(np.int64) - k_lo
        b = a + max(1, int(round(s / res)))
        (occ if is_occ else free)[a[0]:b[0], a[1]:b[1], a[2]:b[2]] = True
    grid.set_free(free)
    grid.set_occupied(occ)
    return grid


def bt_bytes(grid: VoxelGrid) -> bytes:
    """A ``.bt`` of the grid's known voxels (occupied / free by the grid's threshold)."""
    import os
    import tempfile

    oc = _pyoctomap()
    q = grid.origin / grid.resolution
    if np.any(np.abs(q - np.round(q)) > 1e-6):
        raise InputError(f"--export-bt: the map's origin {grid.origin.tolist()} is not a multiple of the resolution "
                         f"{grid.resolution} (OctoMap's voxels are; choose an aligned workspace box)")
    tree = oc.OcTree(grid.resolution)
    for mask, value in ((grid.free(), False), (grid.occupied(unknown="free"), True)):
        idx = np.argwhere(mask)
        if len(idx):
            tree.updateNodes(np.ascontiguousarray(grid.centers(idx)), value, True)
    tree.updateInnerOccupancy()
    tree.toMaxLikelihood()
    fd, tmp = tempfile.mkstemp(suffix=".bt")
    os.close(fd)
    try:
        if not tree.writeBinary(tmp):
            raise InputError("--export-bt: OctoMap could not write the tree")
        return Path(tmp).read_bytes()
    finally:
        os.unlink(tmp)
