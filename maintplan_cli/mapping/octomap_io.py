"""OctoMap files through the optional ``pyoctomap`` extra: ``.bt`` (binary) and ``.ot`` (full).

A ``.bt`` keeps each known voxel as occupied or free only; importing gives a grid
*known where the tree has nodes* at the tree's resolution, with log-odds at the
clamping bounds (what OctoMap itself reads back). A ``.ot`` keeps every node's float32
log-odds, so it round-trips the map exactly. The grid's origin must lie on the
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
    """Grid of a ``.bt`` or ``.ot`` tree: its leaves' bounding box at its resolution; unseen voxels unknown."""
    oc = _pyoctomap()
    p = Path(path)
    if not p.is_file():
        raise InputError(f"{p}: no such file (check the --octomap path)")
    full = p.suffix.lower() == ".ot"
    tree = oc.OcTree(0.1)
    if full:
        tree = tree.read(str(p))
        if tree is None:
            raise InputError(f"{p}: not a readable OctoMap tree (.ot)")
    elif not tree.readBinary(str(p)):
        raise InputError(f"{p}: not a readable OctoMap binary tree (.bt)")
    res = float(tree.getResolution())
    leaves = [(np.asarray(lf.getCoordinate(), float), float(lf.getSize()),
               np.float32(lf.current_node.getLogOdds()) if full else bool(tree.isNodeOccupied(lf.current_node)))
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
    for c, s, value in leaves:
        a = np.floor((c - s / 2) / res + 1e-6).astype(np.int64) - k_lo
        b = a + max(1, int(round(s / res)))
        if full:
            grid.log_odds[a[0]:b[0], a[1]:b[1], a[2]:b[2]] = value
            grid.known[a[0]:b[0], a[1]:b[1], a[2]:b[2]] = True
        else:
            (occ if value else free)[a[0]:b[0], a[1]:b[1], a[2]:b[2]] = True
    if not full:
        grid.set_free(free)
        grid.set_occupied(occ)
    return grid


def bt_bytes(grid: VoxelGrid, full: bool = False) -> bytes:
    """A ``.bt`` of the grid's known voxels (occupied / free by the grid's threshold), or with
    ``full`` a ``.ot`` holding their exact log-odds."""
    import os
    import tempfile

    oc = _pyoctomap()
    q = grid.origin / grid.resolution
    if np.any(np.abs(q - np.round(q)) > 1e-6):
        raise InputError(f"--export-bt: the map's origin {grid.origin.tolist()} is not a multiple of the resolution "
                         f"{grid.resolution} (OctoMap's voxels are; choose an aligned workspace box)")
    tree = oc.OcTree(grid.resolution)
    if full:
        # a new node starts at log-odds 0, so one update of L sets it to L exactly (float32)
        idx = np.argwhere(grid.known)
        vals = grid.log_odds[grid.known]
        uniq, inv = np.unique(vals, return_inverse=True)
        centres = grid.centers(idx)
        for u, v in enumerate(uniq):
            tree.updateNodes(np.ascontiguousarray(centres[inv == u]), float(v), True)
    else:
        for mask, value in ((grid.free(), False), (grid.occupied(unknown="free"), True)):
            idx = np.argwhere(mask)
            if len(idx):
                tree.updateNodes(np.ascontiguousarray(grid.centers(idx)), value, True)
    tree.updateInnerOccupancy()
    if not full:
        tree.toMaxLikelihood()
    fd, tmp = tempfile.mkstemp(suffix=".ot" if full else ".bt")
    os.close(fd)
    try:
        if not (tree.write(tmp) if full else tree.writeBinary(tmp)):
            raise InputError("--export-bt: OctoMap could not write the tree")
        return Path(tmp).read_bytes()
    finally:
        os.unlink(tmp)
