"""Algorithm 1: Sampling-based DoF Analysis (SDA), Eq. (1), and the relation graph G_sdof.

Public entry points (pure, no IO):

* :func:`build_relation_graph` -- Algorithm 1 on a relational model; returns ``RelGraphData``.
* :func:`analyze_components` -- the cheap re-query the manipulation planner calls after
  every primitive: recompute some components of a (modified) assembly over an existing
  direction set.
* :func:`make_direction_set` -- Marsaglia samples followed by the exact candidate rays.

Feature convention: a connection's features are written for component ``a``; the axis
or normal ``e`` points away from ``b`` (a direction ``a`` may leave in); ``b`` uses ``-e``.
A connection removed from the model (a part taken away) simply stops constraining its
neighbours; a twisted-out screw is modelled by turning its ``screwed`` feature into a
``concentric`` one on the same axis, or by dropping that connection.
"""

from __future__ import annotations

import base64
import zlib
from dataclasses import dataclass, field

import numpy as np

from maintplan_cli.artifacts.arrays import EncodedArray, encode_array
from maintplan_cli.artifacts.assembly import AssemblyData
from maintplan_cli.artifacts.common import AXES
from maintplan_cli.artifacts.relgraph import ComponentDoF, DisassemblySpace, Edge, RelGraphData, SpaceSummary
from maintplan_cli.geometry.sphere import AXIS_RAYS, marsaglia_sphere, ray_keys
from maintplan_cli.geometry.tol import DEFAULT, Tolerances
from maintplan_cli.relgraph import classify as cl
from maintplan_cli.relgraph.subspace import AXIS, HALFSPACE, NONE, SubSpace, axis_mask, get_sub_space, halfspaces_mask

DEFAULT_SAMPLES = 10_000
_AXIS_KEYS = [tuple(k) for k in ray_keys(AXIS_RAYS).tolist()]
#: allowed random samples beyond which the allowed set is taken as solid (dimension 3)
RANK_SAMPLES = 8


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


def _constraints(assembly: AssemblyData, skip: set[int] | None = None) -> dict[str, _Constraints]:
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


class DirectionIndex:
    """A stored direction set ``(N, 3)``: ``n_samples`` Marsaglia samples, then exact rays.

    Looks exact rays up by value so re-queries report indices into the stored set.
    """

    def __init__(self, directions: np.ndarray, n_samples: int):
        self.directions = np.asarray(directions, dtype=np.float64)
        self.n_samples = int(n_samples)
        self.samples = self.directions[: self.n_samples]
        keys = ray_keys(self.directions[self.n_samples :]).tolist()
        self._lookup = {tuple(k): self.n_samples + i for i, k in enumerate(keys)}

    def indices_of(self, rays: np.ndarray) -> np.ndarray:
        """Stored indices of exact ``rays`` (k, 3); rays not in the set get -1."""
        return self.indices_of_keys(map(tuple, ray_keys(rays).tolist()))

    def indices_of_keys(self, keys) -> np.ndarray:
        """Stored indices of rays given by their :func:`ray_keys` tuples (-1: not stored)."""
        get = self._lookup.get
        return np.array([get(k, -1) for k in keys], dtype=np.int64)


def make_direction_set(
    assembly: AssemblyData, *, n_samples: int = DEFAULT_SAMPLES, rng: np.random.Generator, _cons=None
) -> DirectionIndex:
    """S = marsagliaSphere(n) followed by the union of every component's candidate rays."""
    samples = marsaglia_sphere(n_samples, rng)
    cons = _cons if _cons is not None else _constraints(assembly)
    first: dict[tuple, np.ndarray] = {}
    for k, r in zip(map(tuple, ray_keys(AXIS_RAYS).tolist()), AXIS_RAYS):
        first.setdefault(k, r)
    for c in cons.values():
        for k, r in zip(c.keys(), c.rays()):
            first.setdefault(k, r)
    uniq = np.array(list(first.values()), dtype=np.float64).reshape(-1, 3)
    return DirectionIndex(np.concatenate([samples, uniq]), n_samples)


def _space(
    cons: _Constraints, index: DirectionIndex, tol: Tolerances, full: bool = True
) -> tuple[ComponentDoF | None, str]:
    """Eq. (1) for one component: intersect its sub-spaces over the direction set."""
    rays = cons.rays()
    normals = cons.normals()
    axes = cons.axes()
    screwed = cons.screwed()
    no_samples = np.zeros(index.n_samples, dtype=bool)
    if screwed:  # no translation at all
        s_mask = no_samples
        r_mask = np.zeros(len(rays), dtype=bool)
    else:
        r_mask = halfspaces_mask(rays, normals, tol)
        for s in axes:
            r_mask &= axis_mask(rays, s.e, s.both_ways, tol)
        if axes:  # an axis has measure zero: no random sample lies on it
            s_mask = no_samples
        elif not full and cl.dimension(rays[r_mask]) == 3:
            s_mask = no_samples  # the exact rays already span a solid cone: sdof needs no samples
        else:
            s_mask = halfspaces_mask(index.samples, normals, tol)
    ok_rays = rays[r_mask]
    n_hit = int(np.count_nonzero(s_mask))
    allowed = np.concatenate([index.samples[s_mask], ok_rays]) if n_hit else ok_rays
    # Random samples inside a set of measure zero (within 1e-6 rad of a plane) are
    # too unlikely for RANK_SAMPLES of them to occur: such a set is a solid cone.
    dim = 3 if n_hit >= RANK_SAMPLES else cl.dimension(allowed)
    conc = [(s.e, s.origin) for s in axes]
    scr = [(s.e, s.origin) for s in screwed]
    sdof, rot_axis, rot_origin = cl.classify(dim, ok_rays, conc, scr, bool(cons.subspaces), tol)
    if not full:
        return None, sdof
    keys = cons.keys()
    ok_keys = [keys[i] for i in np.flatnonzero(r_mask).tolist()]
    idx = np.concatenate([np.flatnonzero(s_mask), index.indices_of_keys(ok_keys)])
    idx = np.unique(idx[idx >= 0]).astype(np.int32)
    n_allowed, mean, half = cl.summarize(allowed)
    ext = cl.extreme_rays(ok_rays, dim, normals, len(axes), tol)
    ok_set = set(ok_keys)
    free_axes = [name for name, k in zip(AXES, _AXIS_KEYS) if k in ok_set]
    space = DisassemblySpace(
        indices=encode_array(idx),
        extreme_rays=[[float(x) for x in r] for r in ext],
        summary=SpaceSummary(n_allowed=n_allowed, mean_direction=mean, half_angle=half, dimension=dim),
    )
    dof = ComponentDoF(
        id="",
        sdof=sdof,
        free_axes=free_axes,
        rotation_axis=None if rot_axis is None else [float(x) for x in rot_axis],
        rotation_origin=None if rot_origin is None else [float(x) for x in rot_origin],
        neighbours=sorted(set(cons.neighbours)),
        space=space,
    )
    return dof, sdof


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


def analyze_components(
    assembly: AssemblyData,
    directions: DirectionIndex | np.ndarray,
    ids: list[str] | None = None,
    *,
    n_samples: int | None = None,
    tol: Tolerances = DEFAULT,
) -> dict[str, ComponentDoF]:
    """Re-query: the disassembly space and sdof of ``ids`` (default all) over a stored set.

    Parameters
    ----------
    assembly : the current model (connections of removed parts dropped, twisted screws'
        ``screwed`` features turned ``concentric`` or dropped)
    directions : a :class:`DirectionIndex`, or the ``(N, 3)`` array of ``RelGraphData.directions``
        together with ``n_samples``
    ids : components to analyse; unknown ids raise KeyError

    Returns
    -------
    dict id -> ComponentDoF, in the order of ``ids``
    """
    if not isinstance(directions, DirectionIndex):
        if n_samples is None:
            raise ValueError("n_samples is required with a plain direction array")
        directions = DirectionIndex(directions, n_samples)
    cons = _constraints(assembly)
    out = {}
    for cid in ids if ids is not None else list(cons):
        dof, _ = _space(cons[cid], directions, tol)
        out[cid] = dof.model_copy(update={"id": cid})
    return out


def build_relation_graph(
    assembly: AssemblyData,
    *,
    n_samples: int = DEFAULT_SAMPLES,
    rng: np.random.Generator,
    tol: Tolerances = DEFAULT,
) -> RelGraphData:
    """Algorithm 1 (SDA): disassembly spaces <W_D,C> and the relation graph G_sdof.

    Parameters
    ----------
    assembly : the relational model G_SSR(C, SSR)
    n_samples : Marsaglia samples n (paper: 10,000)
    rng : generator from ``--seed``
    tol : angular/distance tolerances

    Returns
    -------
    RelGraphData with one ComponentDoF per component (Eq. 1 over all its connections) and
    one Edge per connection whose ``sdof`` is that of ``a`` held by this connection alone.

    Notes
    -----
    The direction set is S plus the exact candidate rays (every feature axis and normal
    with both signs, cross products of pairs of half-space normals, the six coordinate
    axes), so measure-zero spaces (an axis, the fan left by a slot) are represented.
    Each component's Eq. (1) is one boolean mask over the samples per half-space
    (vectorised, O(n) per feature) and an exact test of its own candidate rays.
    """
    cons = _constraints(assembly)
    index = make_direction_set(assembly, n_samples=n_samples, rng=rng, _cons=cons)
    comps = []
    for c in assembly.components:
        dof, _ = _space(cons[c.id], index, tol)
        comps.append(dof.model_copy(update={"id": c.id}))
    edges = []
    memo: dict[tuple, str] = {}
    for ci, con in enumerate(assembly.connections):
        # Eq. (1) of one connection depends on its features up to a common translation
        o0 = con.features[0].origin
        key = tuple(
            (f.ssr, f.fg, f.blind, *f.axis, *(round(a - b, 9) for a, b in zip(f.origin, o0))) for f in con.features
        )
        sdof = memo.get(key)
        if sdof is None:
            single = _Constraints()
            for fi, f in enumerate(con.features):
                e = _unit(f.axis, f"connections[{ci}].features[{fi}].axis")
                single.subspaces.append(get_sub_space(f.ssr, f.fg, f.origin, e, blind=f.blind, sign=1.0))
            _, sdof = _space(single, index, tol, full=False)
            memo[key] = sdof
        edges.append(Edge(a=con.a, b=con.b, features=con.features, sdof=sdof))
    return RelGraphData(
        assembly=assembly,
        n_samples=n_samples,
        directions=_encode_stored(index.directions),
        components=comps,
        connections=edges,
    )


def _encode_stored(arr: np.ndarray) -> EncodedArray:
    """EncodedArray with zlib level 0 (stored blocks).

    Random unit vectors in float64 do not compress (level 1 saves ~7 % and costs
    ~5 ms per 10,000 directions, most of Algorithm 1's time on a small assembly);
    the stream is still plain zlib, so ``to_numpy`` reads it like any other.
    """
    a = np.ascontiguousarray(arr, dtype="<f8")
    payload = base64.b64encode(zlib.compress(a.tobytes(), 0)).decode("ascii")
    return EncodedArray(dtype="float64", shape=list(a.shape), data=payload)


def directions_of(data: RelGraphData) -> DirectionIndex:
    """The stored direction set of a relation graph, ready for :func:`analyze_components`."""
    return DirectionIndex(data.directions.to_numpy(), data.n_samples)
