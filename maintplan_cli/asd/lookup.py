"""The result of Algorithm 2 and the O(1) "stepsize at point p" lookup.

The leaves of the division tile the map; their boundaries along each axis form a
rectilinear grid (at most one cell per voxel and per axis). A lookup grid holds the
leaf id of every cell of it, and a per-axis table maps voxel index -> cell index, so a
query is: voxel index of p (one floor), three table reads, one grid read, one read of
the leaf's step: O(1) and fully vectorised over many points.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from maintplan_cli.errors import InputError, UsageError


@dataclass(frozen=True)
class LeafBox:
    """One leaf R_i (a view on the arrays of :class:`ASDResult`)."""

    index_min: tuple[int, int, int]
    index_max: tuple[int, int, int]
    min: tuple[float, float, float]
    max: tuple[float, float, float]
    depth: int
    occupancy: float
    step: float


@dataclass
class ASDResult:
    """Adaptive space division of a voxel map: leaves, stepsizes and the lookup grid.

    Attributes
    ----------
    origin : (3,) float, m;  resolution : float, m;  shape : (3,) int, voxels
    index_min, index_max : (m, 3) int64
        Half-open voxel ranges of the m leaves (depth-first order).
    depth : (m,) int64;  occupancy : (m,) float64 (rho of each leaf);  step : (m,) float64, m
    s_max, rho_limit, max_depth, unknown : the parameters; ``s_min = s_max * 0.5**max_depth``
    rho_global : float, Eq. (11)
    lut : (cx, cy, cz) int32, leaf id per lookup cell;  axis_cell : 3 arrays (n_a,) int32, voxel -> cell
    """

    origin: np.ndarray
    resolution: float
    shape: tuple[int, int, int]
    index_min: np.ndarray
    index_max: np.ndarray
    depth: np.ndarray
    occupancy: np.ndarray
    step: np.ndarray
    s_max: float
    rho_limit: float
    max_depth: int
    unknown: str
    rho_global: float
    lut: np.ndarray = field(repr=False)
    axis_cell: tuple[np.ndarray, np.ndarray, np.ndarray] = field(repr=False)

    # ------------------------------------------------------------------ construction
    @classmethod
    def from_leaves(cls, *, origin, resolution, shape, index_min, index_max, depth, occupancy, s_max, rho_limit,
                    max_depth, unknown="occupied", rho_global, step=None, _cells=None) -> ASDResult:
        """Build the lookup grid from leaf boxes; raises InputError unless they tile the map exactly.

        ``_cells`` (internal, from :func:`divide_octree`): the lookup grid's per-axis
        boundaries and the leaves' cell ranges, ``(bounds, lo, hi)``, when already known.
        """
        from maintplan_cli.asd.kernels_division import paint_boxes

        shape = tuple(int(s) for s in shape)
        imin = np.asarray(index_min, dtype=np.int64).reshape(-1, 3)
        imax = np.asarray(index_max, dtype=np.int64).reshape(-1, 3)
        depth = np.asarray(depth, dtype=np.int64).reshape(-1)
        if len(imin) == 0:
            raise InputError("asdmap: no leaves (the division must tile the map)")
        if np.any(imin < 0) or np.any(imax > np.asarray(shape)) or np.any(imax <= imin):
            raise InputError(f"asdmap: a leaf lies outside the map {list(shape)} or is empty")
        if step is None:
            step = s_max * 0.5 ** depth.astype(np.float64)
        if _cells is None:
            cells = [np.unique(np.concatenate([imin[:, a], imax[:, a], [0, shape[a]]])) for a in range(3)]
            lo = np.stack([np.searchsorted(cells[a], imin[:, a]) for a in range(3)], axis=1).astype(np.int64)
            hi = np.stack([np.searchsorted(cells[a], imax[:, a]) for a in range(3)], axis=1).astype(np.int64)
        else:
            cells, lo, hi = _cells
        # voxel v lies in cell c iff b[c] <= v < b[c+1]
        axis_cell = [(np.searchsorted(b, np.arange(n), side="right") - 1).astype(np.int32)
                     for b, n in zip(cells, shape)]
        lut = np.full(tuple(c.size - 1 for c in cells), -1, dtype=np.int32)
        overlaps = paint_boxes(lut, lo, hi)
        if overlaps or np.any(lut < 0):
            raise InputError(f"asdmap: leaves do not tile the map ({overlaps} cells overlap, "
                             f"{int(np.count_nonzero(lut < 0))} uncovered)")
        return cls(origin=np.asarray(origin, float).reshape(3), resolution=float(resolution), shape=shape,
                   index_min=imin, index_max=imax, depth=depth, occupancy=np.asarray(occupancy, float).reshape(-1),
                   step=np.asarray(step, float).reshape(-1), s_max=float(s_max), rho_limit=float(rho_limit),
                   max_depth=int(max_depth), unknown=unknown, rho_global=float(rho_global), lut=lut,
                   axis_cell=tuple(axis_cell))

    @classmethod
    def from_artifact(cls, art, voxelmap=None) -> ASDResult:
        """From an ``ASDMap`` artifact; ``origin``/``resolution``/``shape`` come from its data,
        or from ``voxelmap`` (a VoxelGrid or VoxelMap) for artifacts written without them."""
        d = getattr(art, "data", art)
        origin, res, shape = d.origin, d.resolution, d.shape
        if origin is None or res is None or shape is None:
            if voxelmap is None:
                raise InputError("asdmap: has no origin/resolution/shape; pass its voxel map")
            vm = getattr(voxelmap, "data", voxelmap)
            origin, res, shape = vm.origin, vm.resolution, vm.shape
        leaves = d.leaves
        return cls.from_leaves(
            origin=origin, resolution=res, shape=shape,
            index_min=[lf.index_min for lf in leaves], index_max=[lf.index_max for lf in leaves],
            depth=[lf.depth for lf in leaves], occupancy=[lf.occupancy for lf in leaves],
            step=[lf.step for lf in leaves], s_max=d.params.s_max, rho_limit=d.params.rho_limit,
            max_depth=d.params.max_depth, unknown=d.params.unknown, rho_global=d.rho_global)

    @classmethod
    def load(cls, path: str | Path) -> ASDResult:
        """Read a ``maintplan.asdmap`` artifact file."""
        from maintplan_cli.artifacts.asdmap import ASDMap
        from maintplan_cli.artifacts.io import read_artifact

        return cls.from_artifact(read_artifact(path, ASDMap))

    # ------------------------------------------------------------------ queries
    @property
    def s_min(self) -> float:
        """The finest stepsize, ``s_max * 0.5**max_depth`` (``--step min``)."""
        return self.s_max * 0.5**self.max_depth

    @property
    def n_leaves(self) -> int:
        return int(self.depth.size)

    @property
    def leaf_min(self) -> np.ndarray:
        """(m, 3) lower corners of the leaves, m."""
        return self.origin + self.index_min * self.resolution

    @property
    def leaf_max(self) -> np.ndarray:
        """(m, 3) upper corners of the leaves, m."""
        return self.origin + self.index_max * self.resolution

    @property
    def leaves(self) -> list[LeafBox]:
        """The leaves as small records (depth-first order)."""
        lo, hi = self.leaf_min, self.leaf_max
        return [LeafBox(tuple(int(v) for v in self.index_min[i]), tuple(int(v) for v in self.index_max[i]),
                        tuple(float(v) for v in lo[i]), tuple(float(v) for v in hi[i]), int(self.depth[i]),
                        float(self.occupancy[i]), float(self.step[i])) for i in range(self.n_leaves)]

    def leaf_at(self, points: np.ndarray) -> np.ndarray:
        """(n,) int64 leaf id of each of the (n, 3) points (m); -1 outside the map."""
        from maintplan_cli.asd.kernels_division import lookup_leaves

        p = np.ascontiguousarray(points, dtype=np.float64).reshape(-1, 3)
        leaf = np.empty(len(p), dtype=np.int64)
        lookup_leaves(p, self.origin, 1.0 / self.resolution, *self.axis_cell, self.lut, leaf)
        return leaf

    def step_at(self, points: np.ndarray) -> np.ndarray:
        """(n,) float64 stepsize s_Delta (m) at each of the (n, 3) points.

        The one edge rule of the stepsize field, the compiled planners' too
        (``robots.kernels_robot.step_at``): a point beyond the map takes the step of the
        map's voxel nearest to it (its index clamped to the grid). O(1) per point through
        the leaf lookup (no full-size grid), vectorised: call it with many points at once.
        """
        p = np.atleast_2d(np.asarray(points, dtype=np.float64))
        idx = np.floor((p - self.origin) / self.resolution)
        idx = np.clip(idx, 0, np.asarray(self.shape) - 1)
        leaf = self.leaf_at(self.origin + (idx + 0.5) * self.resolution)  # the clamped voxel's centre
        return self.step[leaf].astype(np.float64)

    def step_grid(self) -> np.ndarray:
        """(nx, ny, nz) float32: every voxel's stepsize s_Delta (m), its leaf's; the field planners read.

        Built once per result (the leaves tile the map, so every voxel is painted).
        """
        grid = self.__dict__.get("_step_grid")
        if grid is None:
            grid = np.empty(tuple(int(n) for n in self.shape), np.float32)
            for lo, hi, s in zip(self.index_min, self.index_max, self.step):
                grid[lo[0]:hi[0], lo[1]:hi[1], lo[2]:hi[2]] = s
            self.__dict__["_step_grid"] = grid
        return grid

    def fixed_step(self, mode: str | float) -> float:
        """The step (m) of ``--step min|max|<m>``; 0.0 for ``adaptive`` (the per-voxel field).

        ``min`` is the finest leaf step s_min, ``max`` the root's s_max; a number is metres.
        """
        return fixed_step(mode, self.s_min, self.s_max)

    def step_variant(self, mode: str | float) -> np.ndarray:
        """The step grid of ``--step mode``: the adaptive field, or a constant one (float32)."""
        s = self.fixed_step(mode)
        if s == 0.0:
            return self.step_grid()
        cache = self.__dict__.setdefault("_fixed_grids", {})
        if s not in cache:  # a full-size array per fixed step: built once, as benchmarks ask per query
            cache[s] = np.full(tuple(int(n) for n in self.shape), s, np.float32)
        return cache[s]

    def cell_occupancy(self, leaf: int) -> float:
        return float(self.occupancy[leaf])


def fixed_step(mode: str | float, s_min: float, s_max: float) -> float:
    """The step (m) of ``--step min|max|<m>`` for a map with these leaf steps; 0.0 for ``adaptive``.

    InputError for anything else (a step must be a positive number of metres).
    """
    if mode == "adaptive":
        return 0.0
    if mode == "min":
        return float(s_min)
    if mode == "max":
        return float(s_max)
    try:
        s = float(mode)
    except (TypeError, ValueError):
        s = float("nan")
    if not (s > 0 and np.isfinite(s)):
        raise UsageError(f"--step {mode}: use min, max, adaptive or a positive step in m")
    return s


def to_asdmap_data(result: ASDResult, voxelmap_ref: str):
    """The ``ASDMapData`` of a result; ``voxelmap_ref`` is the map's path relative to the artifact."""
    from maintplan_cli.artifacts.asdmap import ASDMapData, ASDParams, Leaf

    lo, hi = result.leaf_min, result.leaf_max
    leaves = [Leaf.model_construct(index_min=result.index_min[i].tolist(), index_max=result.index_max[i].tolist(),
                                   min=lo[i].tolist(), max=hi[i].tolist(), depth=int(result.depth[i]),
                                   occupancy=float(result.occupancy[i]), step=float(result.step[i]))
              for i in range(result.n_leaves)]
    counts = np.bincount(result.depth, minlength=int(result.depth.max()) + 1).tolist()
    return ASDMapData(voxelmap=voxelmap_ref, rho_global=result.rho_global,
                      params=ASDParams(s_max=result.s_max, rho_limit=result.rho_limit, max_depth=result.max_depth,
                                       unknown=result.unknown),
                      s_min=result.s_min, leaves=leaves, origin=[float(v) for v in result.origin],
                      resolution=result.resolution, shape=list(result.shape), leaves_per_depth=counts)
