"""The map a planner sees: occupancy, the distance field and the local stepsize per voxel.

``PlanningMap`` is built once per map (its build time is ``t_pre``): the Euclidean
distance field of the occupied voxels (scipy's EDT, stage 1 of the collision check),
the clearance ``edt - 0.5 res`` of the validity rule of ../shared/data/scenes/README.md,
and a per-voxel stepsize grid painted from the ASD leaves (Algorithm 2, from
:func:`maintplan_cli.asd.division.divide_octree` or an asdmap artifact), so the
compiled planners read "stepsize at p" with one array access.
"""

from __future__ import annotations

import json
import time
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np
from scipy import ndimage

from maintplan_cli.asd.lookup import fixed_step
from maintplan_cli.errors import InputError


@dataclass
class PlanningMap:
    """Occupancy (bool, x-y-z order), origin (m), resolution (m) and derived fields.

    Attributes
    ----------
    clear : (nx, ny, nz) float32, ``edt_m - 0.5 res``: a sphere of radius r centred in a
        voxel is free iff ``clear > r``.
    step : (nx, ny, nz) float32, the local exploration stepsize s_Delta (m): the ASD
        result's field (``leaves.step_grid()``, or ``leaves.step_variant(step_mode)``).
    s_min, s_max : the finest and the root stepsize (m); ``step_mode`` min|max|adaptive|<m>.
    note : how the division was made when the map was not an asdmap (said to the user).
    """

    occupied: np.ndarray
    origin: np.ndarray
    resolution: float
    clear: np.ndarray = field(repr=False, default=None)
    step: np.ndarray = field(repr=False, default=None)
    s_min: float = 0.0
    s_max: float = 0.0
    max_depth: int = 0
    step_mode: str = "adaptive"
    t_pre: float = 0.0
    source: str = ""
    leaves: object = field(repr=False, default=None)
    adaptive: np.ndarray = field(repr=False, default=None)
    unknown: np.ndarray | None = field(repr=False, default=None)  # unknown voxels counted as occupied, if any
    note: str = ""

    @property
    def shape(self) -> tuple[int, int, int]:
        return tuple(int(s) for s in self.occupied.shape)

    @property
    def occ_u8(self) -> np.ndarray:
        if getattr(self, "_occ8", None) is None or self._occ8.shape != self.occupied.shape:
            self._occ8 = np.ascontiguousarray(self.occupied, dtype=np.uint8)
        return self._occ8

    @property
    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        return self.origin.copy(), self.origin + np.asarray(self.shape) * self.resolution

    def bounds_cached(self) -> tuple[np.ndarray, np.ndarray]:
        """:attr:`bounds` computed once per map, for the planners' per-query setup: read only."""
        b = self.__dict__.get("_bounds")
        if b is None:
            b = self.__dict__["_bounds"] = self.bounds
        return b

    def voxel_of(self, points) -> np.ndarray:
        return np.floor((np.atleast_2d(points) - self.origin) / self.resolution).astype(np.int64)

    def clearance(self, points) -> np.ndarray:
        """(n,) clearance (m) at the points; -inf outside the map."""
        idx = self.voxel_of(points)
        ok = np.all((idx >= 0) & (idx < np.asarray(self.shape)), axis=1)
        out = np.full(len(idx), -np.inf)
        out[ok] = self.clear[idx[ok, 0], idx[ok, 1], idx[ok, 2]]
        return out

    def with_step(self, mode: str | float) -> PlanningMap:
        """The same map with ``--step min|max|adaptive`` or a fixed step in metres (ASD's variants)."""
        if mode == "adaptive":
            return self if self.step_mode == "adaptive" else replace(self, step=self.adaptive, step_mode="adaptive")
        s = fixed_step(mode, self.s_min, self.s_max)
        cache = self.__dict__.setdefault("_fixed_maps", {})  # a benchmark or --pairwise asks per query
        key = (str(mode), s)
        if key not in cache:
            cache[key] = replace(self, step=self.leaves.step_variant(mode), step_mode=str(mode))
        return cache[key]

    @property
    def fixed_step(self) -> float:
        """The step of a constant-step map (0 for adaptive), in float64 as given.

        (The float32 grid's 0.03999999910593033 put lattice points that should lie on a voxel
        face, 0.4 m at 2 cm voxels, inside the voxel below.)
        """
        return fixed_step(self.step_mode, self.s_min, self.s_max)


def build_map(occupied, origin, resolution, *, s_max: float | None = None, rho_limit: float | None = None,
              max_depth: int = 3, leaves=None, source: str = "") -> PlanningMap:
    """Distance field + ASD stepsize grid for an occupancy grid (timed as ``t_pre``)."""
    from maintplan_cli.asd.division import default_rho_limit, default_s_max, divide_octree

    t0 = time.perf_counter()
    occ = np.ascontiguousarray(np.asarray(occupied).astype(bool))
    if occ.ndim != 3 or min(occ.shape) < 1:
        raise InputError(f"{source or 'map'}: occupancy must be a non-empty 3-D grid, got shape {list(occ.shape)}")
    res = float(resolution)
    if occ.any():
        edt = ndimage.distance_transform_edt(~occ).astype(np.float32) * np.float32(res)
    else:  # scipy's EDT is undefined without a background voxel: nothing is near anything
        edt = np.full(occ.shape, 1e6, np.float32)
    clear = np.ascontiguousarray(edt - np.float32(0.5 * res))
    if leaves is None:
        s_max = default_s_max(occ.shape, res, max_depth) if s_max is None else float(s_max)
        rho = float(occ.mean())
        rho_limit = default_rho_limit(rho) if rho_limit is None else float(rho_limit)
        leaves = divide_octree(occ, origin, res, s_max=s_max, rho_limit=rho_limit, max_depth=max_depth)
    step = leaves.step_grid()
    pm = PlanningMap(occupied=occ, origin=np.asarray(origin, float).reshape(3), resolution=res, clear=clear,
                     step=step, s_min=float(leaves.s_min), s_max=float(leaves.s_max), max_depth=int(leaves.max_depth),
                     source=source, leaves=leaves, adaptive=step)
    pm.t_pre = time.perf_counter() - t0
    return pm


def load_reference_problem(path: str | Path, **kw) -> tuple[PlanningMap, dict]:
    """A ../shared/data/scenes problem: ``name.json`` (+ ``name.npy`` beside it), as written."""
    p = Path(path)
    meta = json.loads(p.read_text())
    if "q_start" in meta:  # the UR5 problem names its scene
        scene = p.with_name(meta["scene"] + ".json")
        base = json.loads(scene.read_text())
        base.update(problem=meta)
        meta = base
        p = scene
    grid = np.load(p.with_suffix(".npy"))
    occ = grid == meta.get("occupied_value", 1)
    pm = build_map(occ, meta["origin"], meta["resolution"], source=str(p), **kw)
    return pm, meta


def load_map(path: str | Path, *, unknown: str = "occupied", **kw) -> PlanningMap:
    """An asdmap artifact (its leaves and its voxel map), a voxelmap artifact, or a
    reference problem ``.json``/``.npy`` pair."""
    from maintplan_cli.artifacts.io import load_document

    p = Path(path)
    if p.suffix == ".npy":
        p = p.with_suffix(".json")
    if not p.exists():
        raise InputError(f"{p}: map file not found")
    doc = load_document(p)
    kind = doc.get("kind") if isinstance(doc, dict) else None
    if kind is None and isinstance(doc, dict) and "origin" in doc and "resolution" in doc:
        return load_reference_problem(p, **kw)[0]
    if kind == "maintplan.voxelmap":
        from maintplan_cli.mapping.grid import VoxelGrid

        g = VoxelGrid.load(p)
        if kw:  # a caller's own division parameters (benchmarks)
            pm = build_map(g.occupied(unknown), g.origin, g.resolution, source=str(p), **kw)
        else:  # the asd stage's own division, with the stage's defaults, as `maintplan asd` would write it
            from maintplan_cli.asd.division import divide_grid
            from maintplan_cli.asd.request import AsdRequest

            depth = AsdRequest.model_fields["max_depth"].default
            leaves = divide_grid(g, max_depth=depth, unknown=unknown)
            pm = build_map(g.occupied(unknown), g.origin, g.resolution, leaves=leaves, source=str(p))
            pm.note = (f"{p.name} is a voxel map: divided by asd with the stage's defaults (max_depth {depth}, "
                       f"s_max {leaves.s_max:.4g} m, rho_limit {leaves.rho_limit:.4g}); run `maintplan asd` "
                       "to choose them")
        pm.unknown = _unknown_as_occupied(g, unknown)
        return pm
    if kind == "maintplan.asdmap":
        from maintplan_cli.artifacts.asdmap import ASDMap
        from maintplan_cli.artifacts.io import read_artifact, resolve_input
        from maintplan_cli.asd.lookup import ASDResult
        from maintplan_cli.mapping.grid import VoxelGrid

        art = read_artifact(p, ASDMap)
        vm_path = (p.resolve().parent / art.data.voxelmap).resolve()
        for ref in art.inputs:
            if ref.path == art.data.voxelmap:
                vm_path = resolve_input(p, ref)
        if not vm_path.is_file():
            raise InputError(f"{p}: data.voxelmap: its voxel map {art.data.voxelmap!r} was not found")
        g = VoxelGrid.load(vm_path)
        leaves = ASDResult.from_artifact(art, g)
        kw.pop("s_max", None), kw.pop("rho_limit", None), kw.pop("max_depth", None)
        how = leaves.unknown if unknown == "occupied" else unknown
        pm = build_map(g.occupied(how), g.origin, g.resolution, leaves=leaves, source=str(p))
        pm.unknown = _unknown_as_occupied(g, how)
        return pm
    raise InputError(f"{p}: expected a maintplan.asdmap or maintplan.voxelmap artifact (got kind {kind!r})")


def _unknown_as_occupied(grid, unknown: str) -> np.ndarray | None:
    """The voxels a map counts as occupied only because they are unknown (None when none are)."""
    if unknown != "occupied" or grid.known.all():
        return None
    return ~grid.known


def unknown_collision_hint(pmap: PlanningMap, robot, q, *, clearance: float = 0.0, self_collision: bool = True) -> str:
    """A hint for an 'in collision' message when the unknown voxels are why: the state is free
    in the same map with its unknown voxels free. Empty when they are not (or there are none).

    Only on the error path: it builds a second distance field (a fraction of a second at 1M voxels).
    """
    if pmap.unknown is None or not pmap.unknown.any():
        return ""
    from maintplan_cli.robots.collision import CollisionChecker

    known_only = build_map(pmap.occupied & ~pmap.unknown, pmap.origin, pmap.resolution, leaves=pmap.leaves,
                           source=pmap.source)
    cc = CollisionChecker(known_only, robot, clearance=clearance, self_collision=self_collision)
    if not cc.check(np.asarray(q, float)[None])[0]:
        return ""
    share = 100.0 * pmap.unknown.mean()
    return (f"; the voxels in the way are unknown ({share:.0f}% of the map is), counted as occupied "
            "(--unknown occupied): map them (voxelize --cloud / --simulate-cameras) or plan with --unknown free")
