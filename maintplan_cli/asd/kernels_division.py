"""Compiled kernel of the adaptive space division: voxel counts per cell of a rectilinear grid.

Kept apart so a faster implementation can replace it (DESIGN.md, kernels in named modules).
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True, nogil=True)
def block_counts(occ: np.ndarray, bx: np.ndarray, by: np.ndarray, bz: np.ndarray, out: np.ndarray) -> None:  # pragma: no cover - compiled
    """Add the occupied voxels of every rectilinear cell to ``out``.

    Parameters
    ----------
    occ : (nx, ny, nz) uint8
        1 where occupied, 0 elsewhere (a bool array viewed as uint8).
    bx, by, bz : (mx + 1,), (my + 1,), (mz + 1,) int64
        Strictly increasing cell boundaries along each axis, from 0 to n.
    out : (mx, my, mz) int64
        Accumulator, zero on entry.

    Notes
    -----
    One pass over the map: the z rows of a (cell x, cell y) block are added into one
    int32 row (vectorised), which is then cut into the z cells once per block.
    """
    mx = bx.shape[0] - 1
    my = by.shape[0] - 1
    mz = bz.shape[0] - 1
    nz = occ.shape[2]
    row = np.zeros(nz, np.int32)
    for ci in range(mx):
        for i in range(bx[ci], bx[ci + 1]):
            for cj in range(my):
                for j in range(by[cj], by[cj + 1]):
                    r = occ[i, j]
                    for k in range(nz):
                        row[k] += r[k]
                for ck in range(mz):
                    s = 0
                    for k in range(bz[ck], bz[ck + 1]):
                        s += row[k]
                    out[ci, cj, ck] += s
                row[:] = 0


@njit(cache=True, nogil=True)
def paint_boxes(lut: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> int:  # pragma: no cover - compiled
    """Write leaf ids into the lookup grid; returns how many cells were painted twice.

    Parameters
    ----------
    lut : (mx, my, mz) int32
        -1 on entry; leaf id per cell of the rectilinear lookup grid on exit.
    lo, hi : (n, 3) int64
        Half-open cell ranges of leaf ``i`` in the lookup grid.
    """
    overlaps = 0
    for n in range(lo.shape[0]):
        for i in range(lo[n, 0], hi[n, 0]):
            for j in range(lo[n, 1], hi[n, 1]):
                for k in range(lo[n, 2], hi[n, 2]):
                    if lut[i, j, k] >= 0:
                        overlaps += 1
                    lut[i, j, k] = n
    return overlaps


@njit(cache=True, nogil=True)
def block_counts_logodds(log_odds: np.ndarray, known: np.ndarray, threshold: np.float32, unknown_occupied: bool,
                         bx: np.ndarray, by: np.ndarray, bz: np.ndarray, out: np.ndarray) -> None:  # pragma: no cover
    """:func:`block_counts` straight from a voxel map: a voxel counts when known and
    ``log_odds >= threshold``, or when unknown and ``unknown_occupied`` (one pass, no bool map).

    Notes
    -----
    The z rows of a (cell x, cell y) block are first added voxel by voxel into one int32
    row (a branch-free, vectorised loop), then the row is cut into the z cells: the
    cut costs once per block instead of once per row, which matters at depth 6 where z
    cells are only a few voxels long.
    """
    mx = bx.shape[0] - 1
    my = by.shape[0] - 1
    mz = bz.shape[0] - 1
    nz = log_odds.shape[2]
    u = np.int32(1 if unknown_occupied else 0)
    row = np.zeros(nz, np.int32)
    for ci in range(mx):
        for i in range(bx[ci], bx[ci + 1]):
            for cj in range(my):
                for j in range(by[cj], by[cj + 1]):
                    lrow = log_odds[i, j]
                    krow = known[i, j]
                    for k in range(nz):
                        kn = np.int32(krow[k])
                        row[k] += kn * np.int32(lrow[k] >= threshold) + (1 - kn) * u
                for ck in range(mz):
                    s = 0
                    for k in range(bz[ck], bz[ck + 1]):
                        s += row[k]
                    out[ci, cj, ck] += s
                row[:] = 0


@njit(cache=True, nogil=True)
def lookup_leaves(points: np.ndarray, origin: np.ndarray, inv_res: float, cx: np.ndarray, cy: np.ndarray,
                  cz: np.ndarray, lut: np.ndarray, out: np.ndarray) -> None:  # pragma: no cover - compiled
    """Leaf id of every point (-1 outside the map): voxel index, per-axis cell, lookup grid."""
    nx = cx.shape[0]
    ny = cy.shape[0]
    nz = cz.shape[0]
    for p in range(points.shape[0]):
        fx = np.floor((points[p, 0] - origin[0]) * inv_res)
        fy = np.floor((points[p, 1] - origin[1]) * inv_res)
        fz = np.floor((points[p, 2] - origin[2]) * inv_res)
        if 0 <= fx < nx and 0 <= fy < ny and 0 <= fz < nz:
            out[p] = lut[cx[int(fx)], cy[int(fy)], cz[int(fz)]]
        else:
            out[p] = -1
