"""The compiled relational model of one component: getSubSpace cells as packed bitsets.

Compiled once per component of a relation graph (lazily, the first time the planner
asks about it) and never again: everything a re-query needs that does not depend on
which neighbours are still there.

* the component's exact **candidate rays** (the six axes, every feature axis with both
  signs, the cross products of pairs of its congruent normals), as in
  ``relgraph.sda.candidate_rays``;
* its distinct **cells** (Algorithm 1, line 6, ``relgraph.subspace.get_sub_space``):
  half-space ``{d . e >= 0}``, axis ``+-e`` (one way when blind or for a plane/point),
  screwed (no translation), ``e`` signed for the component; each cell carries the
  candidate rays it allows as a Python ``int`` bitset (bit i = ray i), tested with the
  relation graph's tolerances (``d . e >= -sin(tol)``, ``|d . e| >= cos(tol)``);
* per **side** (one connection seen from this component), once as modelled and once
  with its screw twisted out (``rewrite.unscrew_features``): the tuple of its cells in
  feature order, their bitset over the cells, and the AND of their ray bitsets.

A re-query then ORs a few cell bitsets and ANDs a few ray bitsets (machine words of
Python ints) instead of recomputing dot products: ``query.RelationQuery`` does that.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from maintplan_cli.artifacts.assembly import Feature
from maintplan_cli.geometry.sphere import AXIS_RAYS, RAY_DECIMALS
from maintplan_cli.geometry.tol import Tolerances
from maintplan_cli.mp_plan.rewrite import unscrew_features
from maintplan_cli.relgraph.subspace import axis_cos, halfspace_eps

HALF, AXIS, SCREW = 0, 1, 2


class Cell:
    """One getSubSpace cell of a component (``e`` unit, signed for it; ``o`` in m).

    ``e`` and ``o`` are numpy vectors made on first use from the plain floats ``et``,
    ``ot`` (most cells are only ever tested through their bitsets).
    """

    __slots__ = ("kind", "_e", "_o", "both", "rays", "et", "ot")

    def __init__(self, kind: int, e, o, both: bool, rays: int, et: tuple, ot: tuple):
        self.kind = kind  # HALF, AXIS or SCREW
        self._e, self._o = e, o
        self.both = both  # AXIS: -e allowed too
        self.rays = rays  # bitset of the candidate rays it allows
        self.et, self.ot = et, ot

    @property
    def e(self) -> np.ndarray:
        if self._e is None:
            self._e = np.array(self.et, dtype=np.float64)
        return self._e

    @property
    def o(self) -> np.ndarray:
        if self._o is None:
            self._o = np.array(self.ot, dtype=np.float64)
        return self._o


@dataclass(slots=True)
class Compiled:
    """The compiled cells of one component (see the module docstring)."""

    rays: np.ndarray  # (r, 3) candidate rays
    cells: list[Cell]
    side_cells: dict[tuple[int, bool], tuple[int, ...]]  # (side, unscrewed) -> cell ids
    side_bits: dict[tuple[int, bool], int]  # (side, unscrewed) -> bitset over cells
    side_rays: dict[tuple[int, bool], int]  # (side, unscrewed) -> bitset over rays
    half_bits: int  # cells that are half-spaces
    axis_bits: int
    screw_bits: int
    ray_tuples: list[tuple[float, float, float]] = field(default_factory=list)

    def ray_indices(self, bits: int) -> list[int]:
        """Indices of the set bits of a ray bitset, ascending."""
        out, i = [], 0
        while bits:
            low = bits & -bits
            i = low.bit_length() - 1
            out.append(i)
            bits ^= low
        return out

    def ray_array(self, bits: int) -> np.ndarray:
        """(k, 3) the rays of a ray bitset, in candidate order."""
        return self.rays[self.ray_indices(bits)]

    def ray_bool(self, bits: int) -> np.ndarray:
        """(r,) bool over the candidate rays."""
        out = np.zeros(len(self.rays), dtype=bool)
        out[self.ray_indices(bits)] = True
        return out


#: components whose (candidate rays x feature cells) exceed this are compiled with
#: numpy; below it plain floats are faster than numpy's per-call overhead. Both paths
#: evaluate the same expressions in the same order (``tests/mp_plan/test_cells.py``).
VECTORISE_ABOVE = 4096
_AXES = [tuple(float(x) for x in r) for r in AXIS_RAYS]
_SCALE = 10.0**RAY_DECIMALS


def _key(v) -> tuple[int, int, int]:
    """``ray_keys`` of one vector as integers: numpy rounds as rint(x 10^d) / 10^d, so two
    vectors have equal ``ray_keys`` exactly when these are equal."""
    return round(v[0] * _SCALE), round(v[1] * _SCALE), round(v[2] * _SCALE)


def _unit(v) -> tuple[float, float, float]:
    x, y, z = float(v[0]), float(v[1]), float(v[2])
    n = math.sqrt(x * x + y * y + z * z)
    return x / n, y / n, z / n


def _cross_rows(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    return np.stack([x[:, 1] * y[:, 2] - x[:, 2] * y[:, 1], x[:, 2] * y[:, 0] - x[:, 0] * y[:, 2],
                     x[:, 0] * y[:, 1] - x[:, 1] * y[:, 0]], axis=1)


def first_rows(keys) -> list[int]:
    """Row indices of the first occurrence of each distinct row of ``keys``, in order."""
    seen: dict[tuple, int] = {}
    rows = keys.tolist() if isinstance(keys, np.ndarray) else keys
    for i, k in enumerate(map(tuple, rows)):
        seen.setdefault(k, i)
    return list(seen.values())


def candidate_rays(features: list[Feature]) -> np.ndarray:
    """(r, 3) distinct exact rays of a component's original features (first occurrences):
    the six axes, every axis with both signs, the unit cross products of every pair of
    congruent normals with both signs (``relgraph.sda.candidate_rays``' set and order)."""
    parts = [AXIS_RAYS]
    if features:
        a = np.array([f.axis for f in features], dtype=np.float64)
        a = a / np.linalg.norm(a, axis=1)[:, None]
        parts += [a, -a]
        n = a[[f.ssr == "congruent" for f in features]]
        if len(n) >= 2:
            i, j = np.triu_indices(len(n), k=1)
            cr = _cross_rows(n[i], n[j])
            norm = np.linalg.norm(cr, axis=1)
            ok = norm > 1e-9
            cr = cr[ok] / norm[ok, None]
            parts += [cr, -cr]
    rays = np.concatenate(parts)
    return rays[first_rows(np.round(rays, RAY_DECIMALS) + 0.0)]


def candidate_rays_scalar(features: list[Feature]) -> list[tuple[float, float, float]]:
    """:func:`candidate_rays` in plain floats (for small components)."""
    a = [_unit(f.axis) for f in features]
    rays = _AXES + a + [(-x, -y, -z) for x, y, z in a]
    n = [u for u, f in zip(a, features) if f.ssr == "congruent"]
    cr = []
    for i, (x0, y0, z0) in enumerate(n):
        for x1, y1, z1 in n[i + 1:]:
            c = (y0 * z1 - z0 * y1, z0 * x1 - x0 * z1, x0 * y1 - y0 * x1)
            norm = math.sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2])
            if norm > 1e-9:
                cr.append((c[0] / norm, c[1] / norm, c[2] / norm))
    rays += cr + [(-x, -y, -z) for x, y, z in cr]
    # first occurrences by rounded key; an exact repeat (the common case: a feature axis
    # that is a coordinate axis) is never a first occurrence, so it skips the rounding
    raw: set = set()
    keys: set = set()
    out = []
    for r in rays:
        if r in raw:
            continue
        raw.add(r)
        k = _key(r)
        if k not in keys:
            keys.add(k)
            out.append(r)
    return out


def _pack(ok: np.ndarray) -> list[int]:
    """Columns of a (r, m) bool matrix as m Python int bitsets (bit i = row i)."""
    if ok.shape[1] == 0:
        return []
    packed = np.packbits(ok.T, axis=1, bitorder="little")
    return [int.from_bytes(row, "little") for row in map(bytes, packed)]


def _masks_scalar(rays, cells_e, kinds, both, tol: Tolerances) -> list[int]:
    eps, cos_t = halfspace_eps(tol), axis_cos(tol)
    out = []
    for (ex, ey, ez), kd, bw in zip(cells_e, kinds, both):
        m, bit = 0, 1
        if kd != SCREW:
            for x, y, z in rays:
                d = x * ex + y * ey + z * ez
                if (d >= -eps) if kd == HALF else (d >= cos_t or (bw and d <= -cos_t)):
                    m |= bit
                bit <<= 1
        out.append(m)
    return out


def _masks_vector(rays: np.ndarray, E: np.ndarray, kinds, both, tol: Tolerances) -> list[int]:
    kc, bc = np.array(kinds), np.array(both, dtype=bool)
    dots = rays @ E.T
    cos_t = axis_cos(tol)
    ok = np.where(kc == HALF, dots >= -halfspace_eps(tol),
                  np.where(bc, np.abs(dots) >= cos_t, dots >= cos_t) & (kc == AXIS))
    return _pack(ok)


def compile_component(sides: list, tol: Tolerances, *, vectorise: bool | None = None,
                      unscrewed: dict | None = None) -> Compiled:
    """Compile the cells of one component from its sides (``query.Side`` objects).

    Parameters
    ----------
    sides : the component's connections seen from it (``features``, ``sign``, ``screwed``)
    tol : the relation graph's tolerances
    vectorise : numpy (True) or plain floats (False); default by size (VECTORISE_ABOVE)
    unscrewed : connection index -> its features twisted out (shared by both ends; filled here)
    """
    original = [f for s in sides for f in s.features]
    variants: list[tuple[tuple[int, bool], list[Feature], float]] = []
    for k, s in enumerate(sides):
        variants.append(((k, False), s.features, s.sign))
        if s.screwed:
            if unscrewed is None:
                twisted = unscrew_features(s.features)
            else:
                twisted = unscrewed.get(s.conn)
                if twisted is None:
                    twisted = unscrewed[s.conn] = unscrew_features(s.features)
            variants.append(((k, True), twisted, s.sign))
    feats = [f for _, fs, _ in variants for f in fs]
    n_cong = sum(f.ssr == "congruent" for f in original)
    if vectorise is None:
        vectorise = (6 + 2 * len(original) + n_cong * (n_cong - 1)) * max(1, len(feats)) > VECTORISE_ABOVE
    if vectorise:
        rays = candidate_rays(original)
        ray_list = [tuple(r) for r in rays.tolist()]
    else:
        ray_list = candidate_rays_scalar(original)
        rays = np.array(ray_list, dtype=np.float64)
    full = (1 << len(ray_list)) - 1
    if not feats:
        keys = [v[0] for v in variants]
        return Compiled(rays, [], dict.fromkeys(keys, ()), dict.fromkeys(keys, 0), dict.fromkeys(keys, full),
                        0, 0, 0, ray_list)
    signs = [sg for _, fs, sg in variants for _ in fs]
    if vectorise:
        E = np.array([f.axis for f in feats], dtype=np.float64)
        E = E / np.linalg.norm(E, axis=1)[:, None] * np.array(signs)[:, None]
        e_list = [tuple(r) for r in E.tolist()]
        e_keys = (np.round(E, RAY_DECIMALS) + 0.0).tolist()
        o_keys = (np.round(np.array([f.origin for f in feats], dtype=np.float64), RAY_DECIMALS) + 0.0).tolist()
    else:
        e_list = [(x * sg, y * sg, z * sg) for (x, y, z), sg in zip(map(_unit, (f.axis for f in feats)), signs)]
        memo: dict[tuple, tuple] = {}
        e_keys = [memo[e] if e in memo else memo.setdefault(e, _key(e)) for e in e_list]
        o_keys = [memo[o] if o in memo else memo.setdefault(o, _key(o)) for o in (tuple(f.origin) for f in feats)]
    kinds = [HALF if f.ssr == "congruent" else AXIS if f.ssr == "concentric" else SCREW for f in feats]
    both = [f.ssr == "concentric" and f.fg in ("line", "circle") and not f.blind for f in feats]
    # distinct cells: a half-space is its normal; an axis or screw also its line and sense
    index: dict[tuple, int] = {}
    rows: list[int] = []
    feat_cell = []
    for i, kd in enumerate(kinds):
        key = (kd, *e_keys[i]) if kd == HALF else (kd, both[i], *e_keys[i], *o_keys[i])
        c = index.get(key)
        if c is None:
            c = index[key] = len(rows)
            rows.append(i)
        feat_cell.append(c)
    ce = [e_list[i] for i in rows]
    ck, cb = [kinds[i] for i in rows], [both[i] for i in rows]
    masks = (_masks_vector(rays, np.array(ce, dtype=np.float64), ck, cb, tol) if vectorise
             else _masks_scalar(ray_list, ce, ck, cb, tol))
    ot = [tuple(float(x) for x in feats[i].origin) for i in rows]
    cells = [Cell(k, None, None, b, m, e, ot[j]) for j, (k, b, m, e) in enumerate(zip(ck, cb, masks, ce))]
    side_cells, side_bits, side_rays = {}, {}, {}
    pos = 0
    for key, fs, _ in variants:
        ids = tuple(dict.fromkeys(feat_cell[pos: pos + len(fs)]))
        pos += len(fs)
        bits, rb = 0, full
        for c in ids:
            bits |= 1 << c
            rb &= masks[c]
        side_cells[key], side_bits[key], side_rays[key] = ids, bits, rb
    kind_bits = [0, 0, 0]
    for c, cell in enumerate(cells):
        kind_bits[cell.kind] |= 1 << c
    return Compiled(rays, cells, side_cells, side_bits, side_rays, *kind_bits, ray_list)
