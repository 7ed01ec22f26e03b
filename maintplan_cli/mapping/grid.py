"""The in-memory probabilistic voxel map PVM (paper §III.D.1) and OctoMap's sensor model.

A :class:`VoxelGrid` is a dense axis-aligned grid: per voxel a float32 log-odds value
and a ``known`` flag (4 + 1 = 5 bytes per voxel). Voxel ``[i, j, k]`` spans
``origin + [i, j, k] * resolution`` to ``+ resolution`` (index order x, y, z).

States follow OctoMap: a voxel is *unknown* until observed (or set from CAD or an
import); a known voxel is *occupied* iff its log-odds is >= the occupancy threshold
in log-odds (OctoMap's ``isNodeOccupied`` uses ``>=``), else *free*.

Notes
-----
The log-odds Bayes update of one observation is ``L <- clamp(L + log(p / (1 - p)))``
with ``p = p_hit`` for a hit and ``p = p_miss`` for a pass-through, clamped to
``[logit(clamp_min), logit(clamp_max)]`` (OctoMap, Hornung et al. 2013). All sums are
done in float32, as OctoMap stores them, so voxel states agree bit for bit.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

import numpy as np

from maintplan_cli.errors import InputError

UnknownAs = Literal["occupied", "free"]


def logit(p: float) -> float:
    """log(p / (1 - p)) in double precision, as OctoMap's ``logodds``."""
    return math.log(p / (1.0 - p))


@dataclass(frozen=True)
class Sensor:
    """OctoMap's sensor model (defaults are OctoMap's)."""

    p_hit: float = 0.7
    p_miss: float = 0.4
    clamp_min: float = 0.1192
    clamp_max: float = 0.971
    occupied: float = 0.5

    def __post_init__(self) -> None:
        for name in ("p_hit", "p_miss", "clamp_min", "clamp_max", "occupied"):
            v = getattr(self, name)
            if not (0.0 < v < 1.0):
                raise InputError(f"sensor.{name}: {v} must lie strictly between 0 and 1")
        if self.p_hit <= 0.5 or self.p_miss >= 0.5:
            raise InputError("sensor: p_hit must exceed 0.5 and p_miss be below 0.5")
        if self.clamp_min >= self.clamp_max:
            raise InputError("sensor: clamp_min must be below clamp_max")

    # float32 values, exactly as OctoMap keeps them (float members set from double logodds)
    @property
    def hit_log(self) -> np.float32:
        return np.float32(logit(self.p_hit))

    @property
    def miss_log(self) -> np.float32:
        return np.float32(logit(self.p_miss))

    @property
    def min_log(self) -> np.float32:
        return np.float32(logit(self.clamp_min))

    @property
    def max_log(self) -> np.float32:
        return np.float32(logit(self.clamp_max))

    @property
    def occ_log(self) -> np.float32:
        return np.float32(logit(self.occupied))

    @classmethod
    def from_model(cls, m) -> Sensor:
        """From an ``artifacts.voxelmap.SensorModel``."""
        return cls(p_hit=m.p_hit, p_miss=m.p_miss, clamp_min=m.clamp_min, clamp_max=m.clamp_max, occupied=m.occupied)

    def to_model(self):
        from maintplan_cli.artifacts.voxelmap import SensorModel

        return SensorModel(p_hit=self.p_hit, p_miss=self.p_miss, clamp_min=self.clamp_min,
                           clamp_max=self.clamp_max, occupied=self.occupied)


def check_resolution(resolution: float, where: str = "resolution") -> float:
    r = float(resolution)
    if not math.isfinite(r) or r <= 0:
        raise InputError(f"{where}: {resolution} must be a positive number of metres")
    return r


@dataclass
class VoxelGrid:
    """Dense probabilistic voxel map.

    Attributes
    ----------
    origin : (3,) float
        World position of voxel [0, 0, 0]'s lower corner, m.
    resolution : float
        Voxel edge, m.
    log_odds : (nx, ny, nz) float32
        Log-odds of occupancy; exactly 0 where unknown.
    known : (nx, ny, nz) bool
        Observed at least once, or set from CAD or an import.
    sensor : Sensor
        Sensor model used by updates and by the occupancy threshold.
    """

    origin: np.ndarray
    resolution: float
    log_odds: np.ndarray
    known: np.ndarray
    sensor: Sensor = field(default_factory=Sensor)

    def __post_init__(self) -> None:
        self.origin = np.asarray(self.origin, dtype=float).reshape(3)
        self.resolution = check_resolution(self.resolution)
        self.log_odds = np.ascontiguousarray(self.log_odds, dtype=np.float32)
        self.known = np.ascontiguousarray(self.known, dtype=bool)
        if self.log_odds.ndim != 3 or self.known.shape != self.log_odds.shape:
            raise InputError(f"voxel grid: log_odds {self.log_odds.shape} and known {self.known.shape} must be equal 3-D")
        if min(self.log_odds.shape) <= 0:
            raise InputError(f"voxel grid: shape {list(self.log_odds.shape)} is empty (every axis needs >= 1 voxel)")

    # ------------------------------------------------------------------ construction
    @classmethod
    def empty(cls, box_min, box_max, resolution: float, sensor: Sensor | None = None) -> VoxelGrid:
        """All-unknown grid covering the box ``[box_min, box_max]`` (m); shape = ceil(size / res)."""
        res = check_resolution(resolution)
        lo, hi = np.asarray(box_min, float), np.asarray(box_max, float)
        if lo.shape != (3,) or hi.shape != (3,) or np.any(hi <= lo):
            raise InputError(f"workspace: box {lo.tolist()}..{hi.tolist()} has zero or negative size")
        # 1e-9 guards against 0.3 / 0.01 = 29.999999999999996 giving one voxel too many
        counts = np.maximum(1.0, np.ceil((hi - lo) / res - 1e-9))
        if float(np.prod(counts)) > 2**31:  # in floats: a 1e300 m box overflows an integer cast
            raise InputError(f"workspace {lo.tolist()}..{hi.tolist()} at resolution {res} m needs "
                             f"{[float(f'{c:.3g}') for c in counts]} voxels (> 2^31; coarsen it)")
        shape = counts.astype(int)
        return cls(lo, res, np.zeros(tuple(shape), np.float32), np.zeros(tuple(shape), bool), sensor or Sensor())

    @classmethod
    def from_occupancy(cls, occupied: np.ndarray, origin, resolution: float, sensor: Sensor | None = None) -> VoxelGrid:
        """Fully known grid from a boolean occupancy array (occupied -> clamp max, free -> clamp min)."""
        s = sensor or Sensor()
        occ = np.asarray(occupied).astype(bool)
        lo = np.where(occ, s.max_log, s.min_log).astype(np.float32)
        return cls(np.asarray(origin, float), resolution, lo, np.ones(occ.shape, bool), s)

    @classmethod
    def from_npy(cls, path: str | Path, origin, resolution: float, sensor: Sensor | None = None) -> VoxelGrid:
        """Import an occupancy ``.npy`` (index order x, y, z; 0 = free, any other value = occupied)."""
        from maintplan_cli.mapping.formats import read_npy_grid

        return cls.from_occupancy(read_npy_grid(path), origin, resolution, sensor)

    @classmethod
    def from_artifact(cls, art) -> VoxelGrid:
        """From a ``VoxelMap`` artifact (or its ``data``)."""
        from maintplan_cli.artifacts.arrays import decode_array

        d = getattr(art, "data", art)
        try:
            lo = decode_array(d.log_odds)
            kn = decode_array(d.known)
        except ValueError as exc:
            raise InputError(f"voxelmap: {exc} (regenerate the map)") from None
        if lo.dtype != np.float32 or kn.dtype != np.bool_:
            raise InputError(f"voxelmap: log_odds must be float32 and known bool, got {lo.dtype} and {kn.dtype}")
        if list(lo.shape) != list(d.shape) or list(kn.shape) != list(d.shape):
            raise InputError(f"voxelmap: arrays {list(lo.shape)} do not match shape {d.shape}")
        return cls(np.asarray(d.origin, float), d.resolution, lo, kn, Sensor.from_model(d.sensor))

    @classmethod
    def load(cls, path: str | Path) -> VoxelGrid:
        """Read a ``maintplan.voxelmap`` artifact file."""
        from maintplan_cli.artifacts.io import read_artifact
        from maintplan_cli.artifacts.voxelmap import VoxelMap

        return cls.from_artifact(read_artifact(path, VoxelMap))

    def to_data(self):
        """The ``VoxelMapData`` of this grid (counts filled in)."""
        from maintplan_cli.artifacts.arrays import encode_arrays
        from maintplan_cli.artifacts.voxelmap import VoxelMapData

        lo, kn = encode_arrays(self.log_odds, self.known)
        return VoxelMapData(origin=[float(x) for x in self.origin], resolution=self.resolution,
                            shape=list(self.shape), sensor=self.sensor.to_model(), log_odds=lo, known=kn,
                            counts=self.counts())

    def to_artifact(self, *, inputs=None, params=None):
        """A ``VoxelMap`` artifact (envelope without producer; write it with ``write_artifact``)."""
        from maintplan_cli.artifacts.voxelmap import VoxelMap

        return VoxelMap(data=self.to_data(), inputs=inputs or [], params=params or {})

    # ------------------------------------------------------------------ geometry
    @property
    def shape(self) -> tuple[int, int, int]:
        return tuple(int(s) for s in self.log_odds.shape)  # type: ignore[return-value]

    @property
    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """(min, max) corners of the grid, m."""
        return self.origin.copy(), self.origin + np.asarray(self.shape) * self.resolution

    def index_of(self, points: np.ndarray) -> np.ndarray:
        """(n, 3) int64 voxel indices of (n, 3) points (may lie outside the grid)."""
        p = np.asarray(points, dtype=float).reshape(-1, 3)
        return np.floor((p - self.origin) / self.resolution).astype(np.int64)

    def inside(self, idx: np.ndarray) -> np.ndarray:
        """(n,) bool: which (n, 3) indices lie in the grid."""
        return np.all((idx >= 0) & (idx < np.asarray(self.shape)), axis=1)

    def centers(self, idx: np.ndarray) -> np.ndarray:
        """(n, 3) world centres of voxel indices, m."""
        return self.origin + (np.asarray(idx, float) + 0.5) * self.resolution

    # ------------------------------------------------------------------ states
    def occupied(self, unknown: UnknownAs = "occupied") -> np.ndarray:
        """(nx, ny, nz) bool occupancy; unknown voxels count as ``unknown`` says."""
        occ = self.log_odds >= self.sensor.occ_log
        if unknown == "occupied":
            return occ | ~self.known
        if unknown == "free":
            return occ & self.known
        raise InputError(f"--unknown: {unknown!r} is not one of occupied, free")

    def free(self) -> np.ndarray:
        return self.known & (self.log_odds < self.sensor.occ_log)

    def unknown(self) -> np.ndarray:
        return ~self.known

    def states(self) -> np.ndarray:
        """(nx, ny, nz) uint8: 0 unknown, 1 free, 2 occupied."""
        s = np.where(self.log_odds >= self.sensor.occ_log, np.uint8(2), np.uint8(1))
        s[~self.known] = 0
        return s

    def counts(self) -> dict[str, int]:
        n = int(self.log_odds.size)
        unk = n - int(np.count_nonzero(self.known))
        occ = int(np.count_nonzero(self.known & (self.log_odds >= self.sensor.occ_log)))
        return {"occupied": occ, "free": n - unk - occ, "unknown": unk}

    def make_writable(self) -> None:
        """Copy arrays decoded read-only from an artifact before changing them in place."""
        if not self.log_odds.flags.writeable:
            self.log_odds = self.log_odds.copy()
        if not self.known.flags.writeable:
            self.known = self.known.copy()

    def set_occupied(self, mask: np.ndarray) -> None:
        """Mark voxels certainly occupied (CAD): log-odds at the clamp maximum, known."""
        self.make_writable()
        self.log_odds[mask] = self.sensor.max_log
        self.known[mask] = True

    def set_free(self, mask: np.ndarray) -> None:
        """Mark voxels certainly free: log-odds at the clamp minimum, known."""
        self.make_writable()
        self.log_odds[mask] = self.sensor.min_log
        self.known[mask] = True

    def copy(self) -> VoxelGrid:
        return VoxelGrid(self.origin.copy(), self.resolution, self.log_odds.copy(), self.known.copy(), self.sensor)

    def nbytes(self) -> int:
        """Dense storage in bytes (5 per voxel)."""
        return int(self.log_odds.nbytes + self.known.nbytes)
