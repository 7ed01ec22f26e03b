"""Block-sum pyramid over the octree cells of Algorithm 2: O(1) occupancy of any cell.

The cells of the division are not aligned to powers of two (a cell spanning voxels
``[lo, hi)`` splits at ``lo + floor((hi - lo) / 2)``), but the split points along each
axis depend only on that axis: the cells of depth ``d`` form a rectilinear grid of
``2^d`` intervals per axis, the same for every cell of the tree. So one pass over the
map counts the occupied voxels of every cell of the deepest level ``L``, and each
coarser level is a 2x2x2 block sum of the next: the pyramid costs one read of the map
plus ``8^L`` additions (DESIGN.md: 10-40x cheaper than an integral volume).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


def axis_boundaries(n: int, depth: int) -> list[np.ndarray]:
    """Split points of the recursive halving of ``[0, n)``, one array per depth.

    Returns
    -------
    list of (2^d + 1,) int64
        Element ``d`` holds the boundaries of the ``2^d`` intervals of depth ``d``;
        intervals may be empty where a length-1 interval was halved (such a cell is
        never divided by Algorithm 2, its empty half only pads the layout).
    """
    levels = [np.array([0, n], dtype=np.int64)]
    for _ in range(depth):
        b = levels[-1]
        lo, hi = b[:-1], b[1:]
        mid = lo + (hi - lo) // 2
        nxt = np.empty(2 * lo.size + 1, dtype=np.int64)
        nxt[0:-1:2] = lo
        nxt[1::2] = mid
        nxt[-1] = n
        levels.append(nxt)
    return levels


def reachable_depth(shape, max_depth: int) -> int:
    """Deepest level a cell can reach: a cell divides only with >= 2 voxels on every axis.

    The longest interval of depth ``d`` along an axis of ``n`` voxels has ``ceil(n / 2^d)``
    voxels, so level ``d + 1`` exists iff ``ceil(n_a / 2^d) >= 2`` on every axis.
    """
    d = 0
    while d < max_depth and all(-(-int(n) // (1 << d)) >= 2 for n in shape):
        d += 1
    return d


@dataclass
class Pyramid:
    """Occupied-voxel counts and voxel totals of every cell of depth 0..L.

    Attributes
    ----------
    bounds : list over axes of list over depths of (2^d + 1,) int64
        Cell boundaries (voxel indices).
    occupied : list over depths of (2^d, 2^d, 2^d) int64
        Occupied voxels per cell.
    """

    shape: tuple[int, int, int]
    bounds: list[list[np.ndarray]]
    occupied: list[np.ndarray]

    @property
    def depth(self) -> int:
        return len(self.occupied) - 1

    def lengths(self, d: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Per-axis interval lengths (voxels) at depth ``d``."""
        return tuple(np.diff(self.bounds[a][d]) for a in range(3))  # type: ignore[return-value]

    def totals(self, d: int) -> np.ndarray:
        """(2^d, 2^d, 2^d) int64: voxels per cell."""
        lx, ly, lz = self.lengths(d)
        return lx[:, None, None] * ly[None, :, None] * lz[None, None, :]

    def rho(self, d: int) -> np.ndarray:
        """(2^d, 2^d, 2^d) float64: occupied / all voxels per cell (0 for padding cells)."""
        tot = self.totals(d)
        with np.errstate(invalid="ignore", divide="ignore"):
            r = self.occupied[d] / tot
        return np.where(tot > 0, r, 0.0)


def build_pyramid(occupied: np.ndarray | None, depth: int, *, grid=None, unknown: str = "occupied") -> Pyramid:
    """Count occupied voxels of the cells of depth ``0..depth`` in one pass over the map.

    Parameters
    ----------
    occupied : (nx, ny, nz) bool, or None to count straight from ``grid``
    depth : int
        Deepest level to count (use :func:`reachable_depth`).
    grid : VoxelGrid, optional
        Count ``grid.occupied(unknown)`` without building it (one pass over log-odds and known).
    """
    from maintplan_cli.asd.kernels_division import block_counts, block_counts_logodds

    if occupied is not None:
        occ = np.ascontiguousarray(occupied, dtype=bool)
        shape = tuple(int(s) for s in occ.shape)
    else:
        shape = grid.shape
    bounds = [axis_boundaries(n, depth) for n in shape]
    fine = [b[depth] for b in bounds]
    # the kernel takes strictly increasing boundaries: drop empty intervals, then scatter back
    uniq = [np.unique(f) for f in fine]
    dense = np.zeros(tuple(u.size - 1 for u in uniq), dtype=np.int64)
    if occupied is not None:
        block_counts(occ.view(np.uint8), uniq[0], uniq[1], uniq[2], dense)
    else:
        block_counts_logodds(grid.log_odds, grid.known, grid.sensor.occ_log, unknown == "occupied",
                             uniq[0], uniq[1], uniq[2], dense)
    full = np.zeros((1 << depth,) * 3, dtype=np.int64)
    nonempty = [np.flatnonzero(np.diff(f) > 0) for f in fine]
    full[np.ix_(*nonempty)] = dense
    levels = [full]
    for _ in range(depth):
        m = levels[-1].shape[0] // 2
        levels.append(levels[-1].reshape(m, 2, m, 2, m, 2).sum(axis=(1, 3, 5)))
    levels.reverse()
    return Pyramid(shape=shape, bounds=bounds, occupied=levels)
