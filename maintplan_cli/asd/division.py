"""Algorithm 2, adaptive space division (ASD), and the O(1) stepsize lookup.

The rule (issue 7, so results can be compared): the root is the whole map; a cell R
is divided into 8 children iff ``rho(R) > rho_limit``, its depth is below
``max_depth`` and it has at least 2 voxels along every axis, where
``rho(R) = occupied voxels in R / all voxels in R``. A cell spanning voxels
``[lo, hi)`` along an axis splits at ``lo + floor((hi - lo) / 2)``. The stepsize of a
leaf of depth ``d`` is ``s_d = 0.5 * s_{d-1}``, ``s_0 = s_max`` (Eq. 14 with the
paper's linear ``g``).

Notes
-----
Counting uses the block-sum pyramid of :mod:`maintplan_cli.asd.pyramid`; the tree is
evaluated level by level on the rectilinear grid of all cells of that depth, so the
division is a few array operations per level. Leaves are listed depth-first
(preorder, Fig. 7), children in the order of their (x, y, z) halves with x slowest.
"""

from __future__ import annotations

import math

import numpy as np

from maintplan_cli.asd.lookup import ASDResult
from maintplan_cli.asd.pyramid import build_pyramid, reachable_depth
from maintplan_cli.errors import InputError

DEFAULT_MAX_DEPTH = 3


def check_params(s_max: float, rho_limit: float, max_depth: int) -> None:
    """Raise InputError (one line) for a parameter outside its domain."""
    if not (isinstance(s_max, (int, float)) and math.isfinite(s_max) and s_max > 0):
        raise InputError(f"--s-max: {s_max} must be a positive number of metres")
    if not (isinstance(rho_limit, (int, float)) and 0.0 <= rho_limit <= 1.0):
        raise InputError(f"--rho-limit: {rho_limit} must lie in [0, 1]")
    if not isinstance(max_depth, (int, np.integer)) or max_depth < 0:
        raise InputError(f"--max-depth: {max_depth} must be an integer >= 0")


def default_s_max(shape, resolution: float, max_depth: int = DEFAULT_MAX_DEPTH) -> float:
    """A stepsize that suits the map: the finest step is 2 voxels, capped at half the smallest extent."""
    s = resolution * 2.0 * (2.0**max_depth)
    cap = 0.5 * min(shape) * resolution
    return float(max(min(s, cap), resolution))


def default_rho_limit(rho_global: float) -> float:
    """Half the global occupancy (Eq. 11), within [0.005, 0.25]: cells busier than the map's
    average divide, and a nearly empty map still refines around its few obstacles."""
    return float(min(0.25, max(0.005, 0.5 * rho_global)))


def divide_octree(
    occupied: np.ndarray,
    origin,
    resolution: float,
    *,
    s_max: float,
    rho_limit: float,
    max_depth: int = DEFAULT_MAX_DEPTH,
    unknown: str = "occupied",
    _grid=None,
    _pyramid=None,
) -> ASDResult:
    """Adaptive space division of a voxel map (Algorithm 2).

    Parameters
    ----------
    occupied : (nx, ny, nz) bool
        Occupancy with unknown voxels already resolved (``VoxelGrid.occupied(unknown)``).
    origin : (3,) float
        World position of voxel [0, 0, 0]'s lower corner, m.
    resolution : float
        Voxel edge, m.
    s_max : float
        Stepsize of the root, m (``s_0``).
    rho_limit : float
        Occupancy above which a cell is divided, in [0, 1].
    max_depth : int
        Deepest level of the tree (the paper uses 3).
    unknown : str
        Only recorded in the result: how unknown voxels were counted.
    _grid : VoxelGrid, optional (internal)
        With ``occupied=None``: count this grid's occupancy on the fly (:func:`divide_grid`).

    Returns
    -------
    ASDResult
        Leaves (arrays), rho_global (Eq. 11) and the stepsize lookup ``step_at``.
    """
    check_params(s_max, rho_limit, max_depth)
    shape = tuple(np.shape(occupied)) if occupied is not None else _grid.shape
    if len(shape) != 3 or min(shape) <= 0:
        raise InputError(f"voxel map: shape {list(shape)} is empty (every axis needs >= 1 voxel)")
    if resolution <= 0:
        raise InputError(f"voxel map: resolution {resolution} must be > 0")
    size = int(np.prod(shape))
    top = reachable_depth(shape, max_depth)
    pyr = _pyramid if _pyramid is not None else build_pyramid(occupied, top, grid=_grid, unknown=unknown)
    if pyr.depth != top:
        raise AssertionError("pyramid depth does not match the reachable depth")

    rows = []  # per depth: (i, j, k) cell indices of the leaves
    active = np.ones((1, 1, 1), dtype=bool)
    for d in range(top + 1):
        lx, ly, lz = pyr.lengths(d)
        rho = pyr.rho(d)
        if d < max_depth:
            splittable = (lx >= 2)[:, None, None] & (ly >= 2)[None, :, None] & (lz >= 2)[None, None, :]
            divide = active & (rho > rho_limit) & splittable
        else:
            divide = np.zeros_like(active)
        rows.append(np.argwhere(active & ~divide))
        if d < top:
            m = divide.shape[0]
            active = np.broadcast_to(divide[:, None, :, None, :, None], (m, 2, m, 2, m, 2)).reshape(2 * m, 2 * m, 2 * m)
        elif divide.any():  # cannot happen: top is the deepest reachable level
            raise AssertionError("a cell at the deepest reachable level was marked for division")

    depth = np.concatenate([np.full(len(r), d, dtype=np.int64) for d, r in enumerate(rows)])
    cell = np.concatenate(rows).astype(np.int64)
    imin = np.empty((len(depth), 3), dtype=np.int64)
    imax = np.empty_like(imin)
    occ_count = np.empty(len(depth), dtype=np.int64)
    start = 0
    for d, r in enumerate(rows):
        sl = slice(start, start + len(r))
        for a in range(3):
            b = pyr.bounds[a][d]
            imin[sl, a] = b[r[:, a]]
            imax[sl, a] = b[r[:, a] + 1]
        occ_count[sl] = pyr.occupied[d][r[:, 0], r[:, 1], r[:, 2]]
        start += len(r)

    # depth-first order: Morton code of each leaf's first fine cell (x bit most significant)
    shift = (top - depth)[:, None]
    fine_lo = cell << shift
    fine_hi = (cell + 1) << shift
    order = np.argsort(_morton(fine_lo), kind="stable")
    depth, imin, imax, occ_count = depth[order], imin[order], imax[order], occ_count[order]
    fine_lo, fine_hi = fine_lo[order], fine_hi[order]
    total = np.prod(imax - imin, axis=1)
    rho_leaf = occ_count / total
    rho_global = float(pyr.occupied[0][0, 0, 0]) / float(size)
    # lookup cells = the non-empty fine intervals; full fine index -> compressed index
    bounds, lo, hi = [], np.empty_like(fine_lo), np.empty_like(fine_hi)
    for a in range(3):
        fb = pyr.bounds[a][top]
        nonempty = np.diff(fb) > 0
        compressed = np.concatenate([[0], np.cumsum(nonempty)])  # index of fine interval t among non-empty ones
        bounds.append(np.concatenate([fb[:-1][nonempty], [fb[-1]]]))
        lo[:, a] = compressed[fine_lo[:, a]]
        hi[:, a] = compressed[fine_hi[:, a]]
    return ASDResult.from_leaves(
        origin=origin, resolution=resolution, shape=shape, index_min=imin, index_max=imax, depth=depth,
        occupancy=rho_leaf, s_max=s_max, rho_limit=rho_limit, max_depth=max_depth, unknown=unknown,
        rho_global=rho_global, _cells=(bounds, lo, hi),
    )


def _spread3(v: np.ndarray) -> np.ndarray:
    """Insert two zero bits between the low 21 bits of ``v`` (magic-number bit interleave)."""
    v = v & 0x1FFFFF
    v = (v | (v << 32)) & 0x1F00000000FFFF
    v = (v | (v << 16)) & 0x1F0000FF0000FF
    v = (v | (v << 8)) & 0x100F00F00F00F00F
    v = (v | (v << 4)) & 0x10C30C30C30C30C3
    v = (v | (v << 2)) & 0x1249249249249249
    return v


def _morton(cells: np.ndarray) -> np.ndarray:
    """(n,) int64 interleaved bits of (n, 3) cell indices, x most significant."""
    c = cells.astype(np.int64)
    return (_spread3(c[:, 0]) << 2) | (_spread3(c[:, 1]) << 1) | _spread3(c[:, 2])


def divide_grid(grid, *, s_max: float | None = None, rho_limit: float | None = None,
                max_depth: int = DEFAULT_MAX_DEPTH, unknown: str = "occupied") -> ASDResult:
    """Algorithm 2 on a :class:`~maintplan_cli.mapping.grid.VoxelGrid`, with the map-suited defaults.

    Counts occupancy straight from the grid's log-odds and known flags in one pass (no
    boolean map is built).
    """
    if unknown not in ("occupied", "free"):
        raise InputError(f"--unknown: {unknown!r} is not one of occupied, free")
    if s_max is None:
        s_max = default_s_max(grid.shape, grid.resolution, max_depth)
    check_params(s_max, 0.0 if rho_limit is None else rho_limit, max_depth)
    # one pass over the map: the pyramid's depth depends on the shape and max_depth only,
    # and its root holds the global occupancy the default rho_limit needs
    pyr = build_pyramid(None, reachable_depth(grid.shape, max_depth), grid=grid, unknown=unknown)
    if rho_limit is None:
        rho_limit = default_rho_limit(int(pyr.occupied[0][0, 0, 0]) / float(np.prod(grid.shape)))
    return divide_octree(None, grid.origin, grid.resolution, s_max=s_max, rho_limit=rho_limit,
                         max_depth=max_depth, unknown=unknown, _grid=grid, _pyramid=pyr)
