"""getSubSpace applied to a whole model: each component's sub-spaces and candidate rays.

For every feature of every connection, both ends get the cell of
``relgraph.subspace`` (``a`` with ``e``, ``b`` with ``-e``); :func:`candidate_rays` lists
the exact rays a component's disassembly space can consist of (Algorithm 1's direction
set is the Marsaglia samples plus the union of these), and :func:`membership` tests
any directions against a component's Eq. (1).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from maintplan_cli.artifacts.assembly import AssemblyData
from maintplan_cli.geometry.sphere import AXIS_RAYS, ray_keys
from maintplan_cli.geometry.tol import DEFAULT, Tolerances
from maintplan_cli.relgraph.subspace import AXIS, HALFSPACE, NONE, SubSpace, axis_mask, get_sub_space, halfspaces_mask


@dataclass
class _Constraints:
    """The sub-spaces acting on one component (its side of every active connection)."""

    subspaces: list[SubSpace] = field(default_factory=list)
    neighbours: list[str] = field(default_factory=list)
    _rays: np.ndarray | None = None
    _keys: list[tuple] | None = None

    def normals(self) -> np.ndarray:
        hs = [s.e for s in self.subspaces if s.kind == HALFSPACE]
        return np.array(hs, dtype=np.float64).reshape(-1, 3)

    def rays(self) -> np.ndarray:
        """Cached distinct :func:`candidate_rays` (first-occurrence order)."""
        if self._rays is None:
            rays = candidate_rays(self)
            keys = ray_keys(rays)
            seen: dict[tuple, int] = {}
            for i, k in enumerate(map(tuple, keys.tolist())):
                seen.setdefault(k, i)
            self._rays = rays[list(seen.values())]
            self._keys = list(seen)
        return self._rays

    def keys(self) -> list[tuple]:
        """Rounded keys of :meth:`rays` (for look-ups in a direction set)."""
        self.rays()
        return self._keys

    def axes(self) -> list[SubSpace]:
        return [s for s in self.subspaces if s.kind == AXIS]

    def screwed(self) -> list[SubSpace]:
        return [s for s in self.subspaces if s.kind == NONE]


def _unit(v, where: str) -> np.ndarray:
    e = np.asarray(v, dtype=np.float64)
    n = float(np.linalg.norm(e))
    if not np.isfinite(n) or n <= 0:
        raise ValueError(f"{where}: zero or non-finite axis")
    return e / n


def _cell(ssr: str, fg: str, blind: bool, _memo: dict = {}) -> tuple[str, bool, bool]:  # noqa: B006
    """(kind, both_ways, rotation) of a getSubSpace cell, computed once per cell."""
    key = (ssr, fg, blind)
    got = _memo.get(key)
    if got is None:
        sub = get_sub_space(ssr, fg, np.zeros(3), np.array([0.0, 0.0, 1.0]), blind=blind)
        got = _memo[key] = (sub.kind, sub.both_ways, sub.rotation)
    return got


def component_constraints(assembly: AssemblyData, skip: set[int] | None = None) -> dict[str, _Constraints]:
    """getSubSpace for every feature of every connection, from both ends."""
    out = {c.id: _Constraints() for c in assembly.components}
    feats = [(ci, fi, f) for ci, con in enumerate(assembly.connections) if not (skip and ci in skip)
             for fi, f in enumerate(con.features)]
    if not feats:
        return out
    axes = np.array([f.axis for _, _, f in feats], dtype=np.float64)
    origins = np.array([f.origin for _, _, f in feats], dtype=np.float64)
    norm = np.sqrt(np.einsum("ij,ij->i", axes, axes))
    bad = ~(np.isfinite(norm) & (norm > 0))
    if bad.any():
        ci, fi, _ = feats[int(np.flatnonzero(bad)[0])]
        raise ValueError(f"connections[{ci}].features[{fi}].axis: zero or non-finite axis")
    axes /= norm[:, None]
    for k, (ci, _, f) in enumerate(feats):
        con = assembly.connections[ci]
        kind, both, rot = _cell(f.ssr, f.fg, f.blind)
        e, o = axes[k], origins[k]
        out[con.a].subspaces.append(SubSpace(kind, e, both, rot, o))
        out[con.b].subspaces.append(SubSpace(kind, -e, both, rot, o))
    for ci, con in enumerate(assembly.connections):
        if skip and ci in skip:
            continue
        out[con.a].neighbours.append(con.b)
        out[con.b].neighbours.append(con.a)
    return out


def candidate_rays(cons: _Constraints) -> np.ndarray:
    """Exact candidate rays of one component: the six axes, every feature axis/normal
    with both signs and the cross products of every pair of its half-space normals.

    Returns
    -------
    rays : (k, 3) float64, unit vectors (may repeat)
    """
    parts = [AXIS_RAYS]
    if cons.subspaces:
        e = np.array([s.e for s in cons.subspaces], dtype=np.float64)
        parts += [e, -e]
    normals = cons.normals()
    if len(normals) >= 2:
        i, j = np.triu_indices(len(normals), k=1)
        cr = _cross(normals[i], normals[j])
        norm = np.sqrt(np.einsum("ij,ij->i", cr, cr))
        ok = norm > 1e-9
        cr = cr[ok] / norm[ok, None]
        parts += [cr, -cr]
    rays = np.concatenate(parts)
    return rays / np.sqrt(np.einsum("ij,ij->i", rays, rays))[:, None]


def _cross(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Row-wise cross product (k, 3) without ``np.cross``'s per-call overhead."""
    return np.stack(
        [u[:, 1] * v[:, 2] - u[:, 2] * v[:, 1], u[:, 2] * v[:, 0] - u[:, 0] * v[:, 2], u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0]],
        axis=1,
    )


def membership(cons: _Constraints, dirs: np.ndarray, tol: Tolerances = DEFAULT) -> np.ndarray:
    """Membership of any ``dirs`` (m, 3) in a component's space under ``tol`` (Eq. 1, exact test).

    Used for directions outside the stored set (the verify sweep's relaxed test, the
    arc of a planar fan in the plots).
    """
    mask = np.ones(len(dirs), dtype=bool)
    normals = [s.e for s in cons.subspaces if s.kind == HALFSPACE]
    if normals:
        mask &= halfspaces_mask(dirs, np.array(normals), tol)
    for s in cons.subspaces:
        if s.kind == AXIS:
            mask &= axis_mask(dirs, s.e, s.both_ways, tol)
        elif s.kind == NONE:
            mask[:] = False
    return mask
