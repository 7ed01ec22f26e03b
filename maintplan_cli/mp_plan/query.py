"""The planner's re-query of the relation analysis (the pre-processor query of §III.A.1).

After every primitive the relational model changes: a ``pull`` removes the component
and with it its connections; a ``twist`` that unscrews a part rewrites its ``screwed``
features as ``concentric`` ones on the same axis. :class:`RelationQuery` answers, for
a component in such a modified model, Eq. (1) and the sdof rule of the relation graph
stage: the cells of ``relgraph.subspace.get_sub_space`` (vectorised over a component's
features, with that module's tolerance tests), ``relgraph.classify.dimension`` and
``classify``, over the relation graph's stored direction set.

It caches, per component side (one connection seen from one end), the boolean masks
over the direction set, so a re-query is an AND of a few masks: O(n) per side, not a
rebuild of the whole model. The same per-side masks tell which neighbours block which
directions (:meth:`RelationQuery.blocker_sets`), which the planner needs to choose the
parts to remove first. ``tests/mp_plan/test_query.py`` checks the answers against
``relgraph.sda.analyze_components`` on rebuilt models.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from maintplan_cli.artifacts.assembly import AssemblyData, Component, Feature
from maintplan_cli.geometry.sphere import AXIS_RAYS, ray_keys
from maintplan_cli.geometry.tol import DEFAULT, Tolerances
from maintplan_cli.mp_plan.rewrite import rewrite_unscrewed, unscrew_features  # noqa: F401 - re-exported
from maintplan_cli.relgraph import classify as cl
from maintplan_cli.relgraph.subspace import (
    axis_cos,
    halfspace_eps,
    halfspaces_mask,
)

#: allowed random samples used for the rank test: a set that any sample hits is a
#: solid cone (rank 3), which a few hundred of its samples already show; the exact
#: rays are always all included.
RANK_SAMPLES = 512

#: a probe direction at least this far (sine of the angle) inside every half-space
#: proves a solid cone that the relation graph's 10,000 samples certainly hit (a cap
#: of 0.1 rad holds ~25 of them), so the sample masks are skipped; thinner cones fall
#: back to the samples, as the relation graph does.
SOLID_MARGIN = float(np.sin(0.1))


@dataclass(slots=True)
class Side:
    """One connection seen from one of its components."""

    partner: str
    conn: int
    features: list[Feature]
    sign: float  # +1: the component is the connection's ``a``; -1: it is ``b``
    screwed: bool  # the connection has a screwed feature


@dataclass
class SideGeom:
    """getSubSpace of one side over the component's candidate rays."""

    rays: np.ndarray  # (r,) bool over the component's candidate rays
    normals: np.ndarray  # (h, 3) half-space normals, signed for the component
    axes: list[tuple[np.ndarray, np.ndarray]]  # concentric (e, o)
    screwed: list[tuple[np.ndarray, np.ndarray]]  # screwed (e, o)
    axis_both: list[bool] = field(default_factory=list)  # per axis: both ways allowed
    samples: np.ndarray | None = None  # (n,) bool over the samples, computed on demand


@dataclass
class State:
    """Removed and unscrewed components of the model during planning."""

    removed: set[str] = field(default_factory=set)
    unscrewed: set[str] = field(default_factory=set)

    def copy(self) -> State:
        return State(set(self.removed), set(self.unscrewed))


@dataclass
class Answer:
    """Eq. (1) and the sdof of one component in one state."""

    sdof: str
    rays: np.ndarray  # (k, 3) allowed exact candidate rays
    normals: np.ndarray  # (h, 3) active half-space normals
    confined: bool  # an axis or screwed feature holds it: no random sample is allowed
    rotation_axis: np.ndarray | None
    rotation_origin: np.ndarray | None
    active: list[str]  # present neighbours


def unit(v) -> np.ndarray:
    e = np.asarray(v, dtype=np.float64)
    return e / np.linalg.norm(e)


def _cross(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Row-wise cross product with broadcasting (np.cross costs ~20x more on small arrays)."""
    x, y = np.broadcast_arrays(np.atleast_2d(x), np.atleast_2d(y))
    return np.stack([x[:, 1] * y[:, 2] - x[:, 2] * y[:, 1], x[:, 2] * y[:, 0] - x[:, 0] * y[:, 2],
                     x[:, 0] * y[:, 1] - x[:, 1] * y[:, 0]], axis=1)


def dedupe_rays(rays: np.ndarray) -> np.ndarray:
    """Distinct rays, first occurrences in order (a set of rounded keys: np.unique with
    axis=0 costs ~100 us on a few dozen rays)."""
    seen, keep = set(), []
    for i, k in enumerate(map(tuple, ray_keys(rays).tolist())):
        if k not in seen:
            seen.add(k)
            keep.append(i)
    return rays[keep]


class RelationQuery:
    """Re-query of sdof and disassembly space for components of a modified model.

    Parameters
    ----------
    assembly : the relational model of the relation graph
    directions : (N, 3) float, the relation graph's stored direction set
    n_samples : how many of them are Marsaglia samples (the rest are exact rays)
    tol : tolerances (the relation graph's)
    """

    def __init__(self, assembly: AssemblyData, directions: np.ndarray, n_samples: int, tol: Tolerances = DEFAULT):
        self.assembly = assembly
        self.tol = tol
        self.directions = np.asarray(directions, dtype=np.float64)
        self.n_samples = int(n_samples)
        self.samples = self.directions[: self.n_samples]
        self.comps: dict[str, Component] = {c.id: c for c in assembly.components}
        self.sides: dict[str, list[Side]] = {c.id: [] for c in assembly.components}
        for ci, con in enumerate(assembly.connections):
            feats = con.features
            scr = any(f.ssr == "screwed" for f in feats)
            self.sides[con.a].append(Side(con.b, ci, feats, 1.0, scr))
            self.sides[con.b].append(Side(con.a, ci, feats, -1.0, scr))
        self.neighbours = {cid: sorted({s.partner for s in ss}) for cid, ss in self.sides.items()}
        self._rays: dict[str, np.ndarray] = {}
        self._geom: dict[tuple[str, int, bool], SideGeom] = {}
        self._cache: dict[tuple, Answer] = {}
        self.n_queries = 0

    # ------------------------------------------------------------------ one side
    def candidate_rays(self, cid: str) -> np.ndarray:
        """(r, 3) exact rays of a component: the six axes, its feature axes (both signs),
        cross products of pairs of its planar normals, over all its original sides."""
        got = self._rays.get(cid)
        if got is not None:
            return got
        feats = [f for s in self.sides[cid] for f in s.features]
        parts = [AXIS_RAYS]
        if feats:
            a = np.array([f.axis for f in feats], dtype=np.float64)
            a = a / np.linalg.norm(a, axis=1)[:, None]
            parts += [a, -a]
            n = a[[f.ssr == "congruent" for f in feats]]
            if len(n) >= 2:
                i, j = np.triu_indices(len(n), k=1)
                cr = _cross(n[i], n[j])
                norm = np.linalg.norm(cr, axis=1)
                ok = norm > 1e-9
                cr = cr[ok] / norm[ok, None]
                parts += [cr, -cr]
        rays = dedupe_rays(np.concatenate(parts))
        self._rays[cid] = rays
        return rays

    def side_features(self, cid: str, k: int, unscrewed: bool) -> list[Feature]:
        feats = self.sides[cid][k].features
        return unscrew_features(feats) if unscrewed else feats

    def side_geom(self, cid: str, k: int, unscrewed: bool) -> SideGeom:
        """getSubSpace of side ``k`` of ``cid`` (``unscrewed``: its screw twisted out)."""
        key = (cid, k, unscrewed)
        got = self._geom.get(key)
        if got is None:
            if unscrewed:
                self._build(cid, [k], True)
            else:
                self._build(cid, list(range(len(self.sides[cid]))), False)
            got = self._geom[key]
        return got

    def _build(self, cid: str, ks: list[int], unscrewed: bool) -> None:
        """Side geometries of ``ks``: the getSubSpace cells of all their features at once.

        The cells are those of ``relgraph.subspace.get_sub_space`` (congruent: the
        half-space of ``e``; concentric line/circle: the axis, one way when ``blind``;
        concentric plane/point: ``+e``; screwed: no translation), ``e`` signed for the
        component, tested with its tolerances: ``d . e >= -sin(tol)`` for half-spaces,
        ``|d . e| >= cos(tol)`` (one way: ``d . e >= cos(tol)``) for axes.
        """
        rays = self.candidate_rays(cid)
        feats, owner, signs = [], [], []
        for k in ks:
            fs = self.side_features(cid, k, unscrewed)
            feats += fs
            owner += [k] * len(fs)
            signs += [self.sides[cid][k].sign] * len(fs)
        E = np.array([f.axis for f in feats], dtype=np.float64).reshape(-1, 3)
        E = E / np.linalg.norm(E, axis=1)[:, None] * np.array(signs)[:, None]
        org = np.array([f.origin for f in feats], dtype=np.float64).reshape(-1, 3)
        kind = np.array([0 if f.ssr == "congruent" else 1 if f.ssr == "concentric" else 2 for f in feats], dtype=int)
        both = np.array([f.ssr == "concentric" and f.fg in ("line", "circle") and not f.blind for f in feats])
        dots = rays @ E.T
        cos_t = axis_cos(self.tol)
        ok = np.where(kind == 0, dots >= -halfspace_eps(self.tol),
                      np.where(both, np.abs(dots) >= cos_t, dots >= cos_t) & (kind == 1))
        owner_arr = np.array(owner, dtype=int)
        for k in ks:
            cols = owner_arr == k
            idx = np.flatnonzero(cols)
            self._geom[(cid, k, unscrewed)] = SideGeom(
                ok[:, cols].all(axis=1),
                E[cols & (kind == 0)],
                [(E[i], org[i]) for i in idx if kind[i] == 1],
                [(E[i], org[i]) for i in idx if kind[i] == 2],
                [bool(both[i]) for i in idx if kind[i] == 1],
            )

    def side_samples(self, cid: str, k: int, unscrewed: bool) -> np.ndarray:
        """(n,) bool: the samples side ``k`` allows (none when an axis or screw holds it)."""
        g = self.side_geom(cid, k, unscrewed)
        if g.samples is None:
            if g.axes or g.screwed:
                g.samples = np.zeros(self.n_samples, dtype=bool)
            else:
                g.samples = halfspaces_mask(self.samples, g.normals, self.tol)
        return g.samples

    def active_sides(self, cid: str, state: State) -> list[tuple[int, bool]]:
        out = []
        for k, s in enumerate(self.sides[cid]):
            if s.partner in state.removed:
                continue
            out.append((k, s.screwed and (cid in state.unscrewed or s.partner in state.unscrewed)))
        return out

    # ------------------------------------------------------------------ Eq. (1) + sdof
    def dimension(self, normals: np.ndarray, ok_rays: np.ndarray, confined: bool) -> int:
        """Rank of the allowed set, as the relation graph computes it.

        Notes
        -----
        With an axis or screwed feature no sample is allowed: the rank of the allowed
        rays. With half-spaces only, probes decide whether the cone has an interior
        without the 10,000-sample mask: a pointed cone's extreme rays are cross products
        of its normals (candidate rays), so the sum of the allowed rays is inside when
        there is an inside; a wedge (coplanar normals, lineality L) has its edges among
        ``L x n``; a half-space contains its normal. A probe at least SOLID_MARGIN
        inside means samples are certainly allowed (rank 3); none strictly inside means
        no sample can be (rank of the rays); only thin cones in between take the samples.
        """
        if confined or len(normals) == 0:
            return cl.dimension(ok_rays) if confined else 3
        uniq = dedupe_rays(normals)
        probes = [uniq.sum(axis=0)]
        if len(ok_rays):
            probes.append(ok_rays.sum(axis=0))
        if len(uniq) >= 2:
            cr = _cross(uniq[0], uniq[1:])
            norms = np.linalg.norm(cr, axis=1)
            if norms.max() > 1e-9:
                lin = cr[int(np.argmax(norms))] / norms.max()
                if float(np.abs(uniq @ lin).max()) < 1e-9:  # coplanar normals: a wedge or a plane
                    edges = _cross(lin, uniq)
                    edges = np.concatenate([edges, -edges])
                    inside = edges[(edges @ uniq.T >= -halfspace_eps(self.tol)).all(axis=1)]
                    if len(inside):
                        probes.append(inside.sum(axis=0))
        P = np.array(probes)
        norm = np.linalg.norm(P, axis=1)
        P = P[norm > 1e-9] / norm[norm > 1e-9, None]
        margin = float((P @ uniq.T).min(axis=1).max()) if len(P) else 0.0
        if margin >= SOLID_MARGIN:
            return 3
        if margin <= 1e-9:
            return cl.dimension(ok_rays)
        smask = halfspaces_mask(self.samples, uniq, self.tol)  # a thin cone: do as the samples do
        if smask.any():
            return cl.dimension(np.concatenate([self.samples[smask][:RANK_SAMPLES], ok_rays]))
        return cl.dimension(ok_rays)

    def query(self, cid: str, state: State, *, extra_removed: tuple[str, ...] = ()) -> Answer:
        """sdof and allowed directions of ``cid`` in ``state`` (minus ``extra_removed``)."""
        act = self.active_sides(cid, state)
        if extra_removed:
            act = [(k, u) for k, u in act if self.sides[cid][k].partner not in extra_removed]
        key = (cid, tuple(act))
        got = self._cache.get(key)
        if got is not None:
            return got
        self.n_queries += 1
        rays = self.candidate_rays(cid)
        if not act:
            ans = Answer("free", rays, np.zeros((0, 3)), False, None, None, [])
            self._cache[key] = ans
            return ans
        rmask = np.ones(len(rays), dtype=bool)
        normals, conc, scr = [], [], []
        for k, u in act:
            g = self.side_geom(cid, k, u)
            rmask &= g.rays
            normals.append(g.normals)
            conc += g.axes
            scr += g.screwed
        n = np.concatenate(normals)
        ok_rays = rays[rmask]
        confined = bool(conc or scr)
        dim = self.dimension(n, ok_rays, confined)
        sdof, rax, rorg = cl.classify(dim, ok_rays, conc, scr, True, self.tol)
        partners = [self.sides[cid][k].partner for k, _ in act]
        ans = Answer(sdof, ok_rays, n, confined, rax, rorg, partners)
        self._cache[key] = ans
        return ans

    def allowed_samples(self, ans: Answer) -> np.ndarray:
        """(k, 3) the samples inside an answer's disassembly space (for poses)."""
        if ans.confined:
            return np.zeros((0, 3))
        if len(ans.normals) == 0:
            return self.samples
        return self.samples[halfspaces_mask(self.samples, ans.normals, self.tol)]
