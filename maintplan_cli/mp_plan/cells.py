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

from dataclasses import dataclass

import numpy as np

from maintplan_cli.artifacts.assembly import Feature
from maintplan_cli.geometry.sphere import AXIS_RAYS, RAY_DECIMALS
from maintplan_cli.geometry.tol import Tolerances
from maintplan_cli.mp_plan.rewrite import unscrew_features
from maintplan_cli.relgraph.subspace import axis_cos, halfspace_eps

HALF, AXIS, SCREW = 0, 1, 2


@dataclass(slots=True)
class Cell:
    """One getSubSpace cell of a component (``e`` unit, signed for it; ``o`` in m)."""

    kind: int  # HALF, AXIS or SCREW
    e: np.ndarray
    o: np.ndarray
    both: bool  # AXIS: -e allowed too
    rays: int  # bitset of the candidate rays it allows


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


def _cross_rows(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    return np.stack([x[:, 1] * y[:, 2] - x[:, 2] * y[:, 1], x[:, 2] * y[:, 0] - x[:, 0] * y[:, 2],
                     x[:, 0] * y[:, 1] - x[:, 1] * y[:, 0]], axis=1)


def first_rows(keys: np.ndarray) -> list[int]:
    """Row indices of the first occurrence of each distinct row of ``keys``, in order."""
    seen: dict[tuple, int] = {}
    for i, k in enumerate(map(tuple, keys.tolist())):
        seen.setdefault(k, i)
    return list(seen.values())


def candidate_rays(features: list[Feature]) -> np.ndarray:
    """(r, 3) distinct exact rays of a component's original features (first occurrences)."""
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


def _pack(ok: np.ndarray) -> list[int]:
    """Columns of a (r, m) bool matrix as m Python int bitsets (bit i = row i)."""
    if ok.shape[1] == 0:
        return []
    packed = np.packbits(ok.T, axis=1, bitorder="little")
    return [int.from_bytes(row, "little") for row in map(bytes, packed)]


def compile_component(sides: list, tol: Tolerances) -> Compiled:
    """Compile the cells of one component from its sides (``query.Side`` objects).

    Parameters
    ----------
    sides : the component's connections seen from it (``features``, ``sign``, ``screwed``)
    tol : the relation graph's tolerances
    """
    original = [f for s in sides for f in s.features]
    rays = candidate_rays(original)
    variants: list[tuple[tuple[int, bool], list[Feature], float]] = []
    for k, s in enumerate(sides):
        variants.append(((k, False), s.features, s.sign))
        if s.screwed:
            variants.append(((k, True), unscrew_features(s.features), s.sign))
    feats = [f for _, fs, _ in variants for f in fs]
    if not feats:
        return Compiled(rays, [], {v[0]: () for v in variants}, {v[0]: 0 for v in variants},
                        {v[0]: (1 << len(rays)) - 1 for v in variants}, 0, 0, 0)
    signs = np.array([sg for _, fs, sg in variants for _ in fs], dtype=np.float64)
    E = np.array([f.axis for f in feats], dtype=np.float64)
    E = E / np.linalg.norm(E, axis=1)[:, None] * signs[:, None]
    origins = np.array([f.origin for f in feats], dtype=np.float64)
    kinds = [HALF if f.ssr == "congruent" else AXIS if f.ssr == "concentric" else SCREW for f in feats]
    both = [f.ssr == "concentric" and f.fg in ("line", "circle") and not f.blind for f in feats]
    # distinct cells: a half-space is its normal; an axis or screw also its line and sense
    ek = (np.round(E, RAY_DECIMALS) + 0.0).tolist()
    ok_ = (np.round(origins, RAY_DECIMALS) + 0.0).tolist()
    index: dict[tuple, int] = {}
    rows: list[int] = []
    feat_cell = []
    for i, kd in enumerate(kinds):
        key = (kd, *ek[i]) if kd == HALF else (kd, both[i], *ek[i], *ok_[i])
        c = index.get(key)
        if c is None:
            c = index[key] = len(rows)
            rows.append(i)
        feat_cell.append(c)
    Ec = E[rows]
    kc = np.array([kinds[i] for i in rows])
    bc = np.array([both[i] for i in rows])
    dots = rays @ Ec.T
    cos_t = axis_cos(tol)
    ok = np.where(kc == HALF, dots >= -halfspace_eps(tol),
                  np.where(bc, np.abs(dots) >= cos_t, dots >= cos_t) & (kc == AXIS))
    masks = _pack(ok)
    cells = [Cell(kinds[i], E[i], origins[i], both[i], m) for i, m in zip(rows, masks)]
    full = (1 << len(rays)) - 1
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
    return Compiled(rays, cells, side_cells, side_bits, side_rays, *kind_bits)
