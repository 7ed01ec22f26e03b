"""OctoMap files through the optional ``pyoctomap`` extra: ``.bt`` (binary) and ``.ot`` (full).

A ``.bt`` keeps each known voxel as occupied or free only; importing gives a grid
*known where the tree has nodes* at the tree's resolution, with log-odds at the
clamping bounds (what OctoMap itself reads back). A ``.ot`` keeps every node's float32
log-odds, so it round-trips the map exactly. The grid's origin must lie on the
resolution lattice, as OctoMap's keys do, for an export to keep voxels one to one.

Round trips are exact (tests/mapping/test_octomap.py): a fully known map (an ``.npy``
import, a scene's CAD map) comes back from ``.bt`` with the same shape, origin, occupancy
and log-odds bit for bit; from ``.ot`` any map whose known voxels span its box does. The
tree gets the map's sensor model (clamping bounds, threshold), so nothing is re-clamped.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from maintplan_cli.errors import InputError
from maintplan_cli.mapping.grid import Sensor, VoxelGrid


def require_pyoctomap(option: str = "OctoMap .bt/.ot files"):
    """The ``pyoctomap`` module, or an InputError naming ``option`` and the extra to install."""
    try:
        import pyoctomap
    except ImportError:
        raise InputError(f"{option}: OctoMap files need the optional extra: pip install 'maintplan[octomap]'") from None
    return pyoctomap


_pyoctomap = require_pyoctomap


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
    # a leaf's lower corner lies on the resolution lattice (OctoMap's keys); its float32
    # coordinates are off by up to ~1e-7 relative, so round to the lattice, never floor/ceil
    # (at 0.01 m a corner at 0.8 m is 80.000005 voxels: ceil gave one voxel too many)
    cells, sizes, values = [], [], []
    for lf in tree.begin_leafs():
        cells.append(lf.getCoordinate())
        sizes.append(lf.getSize())
        values.append(lf.current_node.getLogOdds() if full else tree.isNodeOccupied(lf.current_node))
    if not cells:
        raise InputError(f"{p}: the tree has no nodes (an empty map)")
    size = np.rint(np.asarray(sizes, float) / res).astype(np.int64)  # voxels per edge, a power of 2
    a = np.rint(np.asarray(cells, float) / res - size[:, None] / 2).astype(np.int64)
    k_lo = a.min(axis=0)
    b = a + size[:, None]
    grid = VoxelGrid.empty(k_lo * res, b.max(axis=0) * res, res, sensor)
    a, b = a - k_lo, b - k_lo
    if full:
        vals = np.asarray(values, np.float32)
    else:
        occ = np.asarray(values, bool)
        s = grid.sensor
        vals = np.where(occ, s.max_log, s.min_log).astype(np.float32)  # what OctoMap reads back
    one = size == 1
    idx = a[one]
    grid.log_odds[idx[:, 0], idx[:, 1], idx[:, 2]] = vals[one]
    grid.known[idx[:, 0], idx[:, 1], idx[:, 2]] = True
    for i in np.flatnonzero(~one):  # pruned inner nodes: a cube of identical voxels
        (x0, y0, z0), (x1, y1, z1) = a[i], b[i]
        grid.log_odds[x0:x1, y0:y1, z0:z1] = vals[i]
        grid.known[x0:x1, y0:y1, z0:z1] = True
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
    # the map's own sensor model: OctoMap clamps every update to the tree's bounds and reads
    # occupancy by its threshold (its defaults are ours, but a map may have its own)
    s = grid.sensor
    tree.setClampingThresMin(s.clamp_min)
    tree.setClampingThresMax(s.clamp_max)
    tree.setOccupancyThres(s.occupied)
    tree.setProbHit(s.p_hit)
    tree.setProbMiss(s.p_miss)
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
