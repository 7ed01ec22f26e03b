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

import numpy as np

from maintplan_cli.artifacts.arrays import EncodedArray, encode_array
from maintplan_cli.artifacts.assembly import AssemblyData
from maintplan_cli.artifacts.common import AXES
from maintplan_cli.artifacts.relgraph import ComponentDoF, DisassemblySpace, Edge, RelGraphData, SpaceSummary
from maintplan_cli.geometry.sphere import AXIS_RAYS, marsaglia_sphere, ray_keys
from maintplan_cli.geometry.tol import DEFAULT, Tolerances
from maintplan_cli.relgraph import classify as cl
from maintplan_cli.relgraph.constraints import (  # noqa: F401  (re-exported for verify, plots, tests)
    _Constraints,
    _unit,
    candidate_rays,
    component_constraints,
    membership,
)
from maintplan_cli.relgraph.subspace import axis_mask, get_sub_space, halfspaces_mask

DEFAULT_SAMPLES = 10_000
_AXIS_KEYS = [tuple(k) for k in ray_keys(AXIS_RAYS).tolist()]
#: allowed random samples beyond which the allowed set is taken as solid (dimension 3)
RANK_SAMPLES = 8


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
    cons = _cons if _cons is not None else component_constraints(assembly)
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
    cons = component_constraints(assembly)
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
    cons = component_constraints(assembly)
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
    """EncodedArray without compression (encoding ``base64``).

    Random unit vectors in float64 do not compress: zlib would save a few per cent and
    cost more time than the rest of Algorithm 1 on a small assembly.
    """
    a = np.ascontiguousarray(arr, dtype="<f8")
    return EncodedArray(encoding="base64", dtype="float64", shape=list(a.shape),
                        data=base64.b64encode(a.tobytes()).decode("ascii"))


def directions_of(data: RelGraphData) -> DirectionIndex:
    """The stored direction set of a relation graph, ready for :func:`analyze_components`."""
    return DirectionIndex(data.directions.to_numpy(), data.n_samples)
