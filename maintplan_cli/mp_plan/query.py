"""The planner's re-query of the relation analysis (the pre-processor query of §III.A.1).

After every primitive the relational model changes: a ``pull`` removes the component
and with it its connections; a ``twist`` that unscrews a part rewrites its ``screwed``
features as ``concentric`` ones on the same axis. :class:`RelationQuery` answers, for
a component in such a modified model, Eq. (1) and the sdof rule of the relation graph
stage, built from that stage's public cells (``relgraph.subspace.get_sub_space``, the
half-space and axis masks, ``relgraph.classify.dimension``/``classify``) over the
relation graph's stored direction set.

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
from maintplan_cli.relgraph import classify as cl
from maintplan_cli.relgraph.subspace import AXIS, HALFSPACE, NONE, axis_mask, get_sub_space, halfspaces_mask

#: allowed random samples used for the rank test: a set that any sample hits is a
#: solid cone (rank 3), which a few hundred of its samples already show; the exact
#: rays are always all included.
RANK_SAMPLES = 512


@dataclass
class Side:
    """One connection seen from one of its components."""

    partner: str
    conn: int
    features: list[Feature]
    sign: float  # +1: the component is the connection's ``a``; -1: it is ``b``
    screwed: bool  # the connection has a screwed feature


@dataclass
class SideMasks:
    rays: np.ndarray  # (r,) bool over the component's candidate rays
    samples: np.ndarray | None  # (n,) bool over the samples, None = all allowed
    axes: list[tuple[np.ndarray, np.ndarray]]  # concentric (e, o) signed for the component
    screwed: list[tuple[np.ndarray, np.ndarray]]  # screwed (e, o)
    normals: list[np.ndarray]  # half-space normals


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
    sample_mask: np.ndarray | None  # (n,) allowed samples (None: none allowed)
    rotation_axis: np.ndarray | None
    rotation_origin: np.ndarray | None
    active: list[str]  # present neighbours
    normals: np.ndarray | None = None  # (h, 3) active half-space normals


def rewrite_unscrewed(f: Feature) -> Feature:
    """A twisted-out screw: its screwed feature becomes concentric on the same axis."""
    if f.ssr != "screwed":
        return f
    fg = f.fg if f.fg in ("line", "circle") else "line"
    return f.model_copy(update={"ssr": "concentric", "fg": fg})


#: a congruent plane of a screwed connection whose normal is more than this angle
#: away from both the screw axis and its perpendicular is a thread flank (ISO metric
#: flanks sit at 30 deg; seat faces at 0 deg, radial faces at 90 deg)
FLANK_MARGIN = np.deg2rad(5.0)


def unscrew_features(features: list[Feature]) -> list[Feature]:
    """The features of a connection once its screw is twisted out.

    Screwed features become concentric on the same axis. Meshes give the thread's
    flanks as congruent planes oblique to the axis; they belong to the screwed relation
    and go with it (seats perpendicular to the axis and radial faces stay).
    """
    axes = [np.asarray(f.axis, dtype=float) / np.linalg.norm(f.axis) for f in features if f.ssr == "screwed"]
    out = []
    lo, hi = np.sin(FLANK_MARGIN), np.cos(FLANK_MARGIN)
    for f in features:
        if f.ssr == "congruent" and axes:
            n = np.asarray(f.axis, dtype=float) / np.linalg.norm(f.axis)
            if any(lo < abs(float(n @ a)) < hi for a in axes):
                continue
        out.append(rewrite_unscrewed(f))
    return out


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
            scr = any(f.ssr == "screwed" for f in con.features)
            self.sides[con.a].append(Side(con.b, ci, list(con.features), 1.0, scr))
            self.sides[con.b].append(Side(con.a, ci, list(con.features), -1.0, scr))
        self.neighbours = {cid: sorted({s.partner for s in ss}) for cid, ss in self.sides.items()}
        self._rays: dict[str, np.ndarray] = {}
        self._masks: dict[tuple[str, int, bool], SideMasks] = {}
        self._cache: dict[tuple, Answer] = {}
        self.n_queries = 0

    # ------------------------------------------------------------------ geometry of a side
    def candidate_rays(self, cid: str) -> np.ndarray:
        """(r, 3) exact rays of a component: the six axes, its feature axes (both signs),
        cross products of pairs of its planar normals, over all its original sides."""
        if cid in self._rays:
            return self._rays[cid]
        parts = [AXIS_RAYS]
        normals = []
        for s in self.sides[cid]:
            for f in s.features:
                e = np.asarray(f.axis, dtype=np.float64)
                e = e / np.linalg.norm(e)
                parts.append(np.stack([e, -e]))
                if f.ssr == "congruent":
                    normals.append(e)
        if len(normals) >= 2:
            n = np.array(normals)
            i, j = np.triu_indices(len(n), k=1)
            cr = np.cross(n[i], n[j])
            norm = np.linalg.norm(cr, axis=1)
            ok = norm > 1e-9
            cr = cr[ok] / norm[ok, None]
            parts += [cr, -cr]
        rays = np.concatenate(parts)
        _, first = np.unique(ray_keys(rays), axis=0, return_index=True)
        rays = rays[np.sort(first)]
        self._rays[cid] = rays
        return rays

    def side_masks(self, cid: str, k: int, unscrewed: bool) -> SideMasks:
        """Masks of side ``k`` of ``cid`` (``unscrewed``: its screwed features rewritten)."""
        key = (cid, k, unscrewed)
        got = self._masks.get(key)
        if got is not None:
            return got
        side = self.sides[cid][k]
        rays = self.candidate_rays(cid)
        rmask = np.ones(len(rays), dtype=bool)
        normals, axes, screwed = [], [], []
        for f in unscrew_features(side.features) if unscrewed else side.features:
            e = np.asarray(f.axis, dtype=np.float64)
            e = e / np.linalg.norm(e)
            sub = get_sub_space(f.ssr, f.fg, f.origin, e, blind=f.blind, sign=side.sign)
            if sub.kind == HALFSPACE:
                normals.append(sub.e)
            elif sub.kind == AXIS:
                axes.append((sub.e, sub.origin))
                rmask &= axis_mask(rays, sub.e, sub.both_ways, self.tol)
            elif sub.kind == NONE:
                screwed.append((sub.e, sub.origin))
                rmask[:] = False
        smask = None
        if normals:
            rmask &= halfspaces_mask(rays, np.array(normals), self.tol)
            smask = halfspaces_mask(self.samples, np.array(normals), self.tol)
        if axes or screwed:  # measure zero: no random sample lies on an axis
            smask = np.zeros(self.n_samples, dtype=bool)
        got = SideMasks(rmask, smask, axes, screwed, normals)
        self._masks[key] = got
        return got

    def _active(self, cid: str, state: State) -> list[tuple[int, bool]]:
        out = []
        for k, s in enumerate(self.sides[cid]):
            if s.partner in state.removed:
                continue
            out.append((k, s.screwed and (cid in state.unscrewed or s.partner in state.unscrewed)))
        return out

    # ------------------------------------------------------------------ Eq. (1) + sdof
    def query(self, cid: str, state: State, *, extra_removed: tuple[str, ...] = ()) -> Answer:
        """sdof and allowed directions of ``cid`` in ``state`` (minus ``extra_removed``)."""
        act = [(k, u) for k, u in self._active(cid, state) if self.sides[cid][k].partner not in extra_removed]
        key = (cid, tuple(act))
        got = self._cache.get(key)
        if got is not None:
            return got
        self.n_queries += 1
        rays = self.candidate_rays(cid)
        partners = [self.sides[cid][k].partner for k, _ in act]
        if not act:
            ans = Answer("free", rays, None, None, None, [])
            self._cache[key] = ans
            return ans
        rmask = np.ones(len(rays), dtype=bool)
        smask: np.ndarray | None = None
        conc, scr, normals = [], [], []
        for k, u in act:
            m = self.side_masks(cid, k, u)
            normals += m.normals
            rmask &= m.rays
            if m.samples is not None:
                smask = m.samples.copy() if smask is None else (smask & m.samples)
            conc += m.axes
            scr += m.screwed
        if smask is None:
            smask = np.ones(self.n_samples, dtype=bool)
        ok_rays = rays[rmask]
        if smask.any():
            picked = self.samples[smask][:RANK_SAMPLES]
            allowed = np.concatenate([picked, ok_rays])
        else:
            smask = None
            allowed = ok_rays
        dim = cl.dimension(allowed)
        sdof, rax, rorg = cl.classify(dim, ok_rays, conc, scr, True, self.tol)
        ans = Answer(sdof, ok_rays, smask, rax, rorg, partners, np.array(normals).reshape(-1, 3))
        self._cache[key] = ans
        return ans

    def group_query(self, members: list[str], state: State) -> Answer:
        """Joint disassembly space of a connected group: its relations to the rest only."""
        inside = set(members)
        rays = np.concatenate([self.candidate_rays(m) for m in sorted(inside)])
        _, first = np.unique(ray_keys(rays), axis=0, return_index=True)
        rays = rays[np.sort(first)]
        rmask = np.ones(len(rays), dtype=bool)
        smask = np.ones(self.n_samples, dtype=bool)
        partners, conc, scr, normals = set(), [], [], []
        for m in sorted(inside):
            for k, u in self._active(m, state):
                s = self.sides[m][k]
                if s.partner in inside:
                    continue
                partners.add(s.partner)
                sm = self.side_masks(m, k, u)
                for ff in unscrew_features(s.features) if u else s.features:
                    e = np.asarray(ff.axis, dtype=np.float64)
                    sub = get_sub_space(ff.ssr, ff.fg, ff.origin, e / np.linalg.norm(e), blind=ff.blind, sign=s.sign)
                    if sub.kind == HALFSPACE:
                        rmask &= halfspaces_mask(rays, sub.e[None, :], self.tol)
                    elif sub.kind == AXIS:
                        rmask &= axis_mask(rays, sub.e, sub.both_ways, self.tol)
                    else:
                        rmask[:] = False
                if sm.samples is not None:
                    smask &= sm.samples
                conc += sm.axes
                scr += sm.screwed
                normals += sm.normals
        if not partners:
            return Answer("free", rays, None, None, None, [])
        ok_rays = rays[rmask]
        allowed = np.concatenate([self.samples[smask][:RANK_SAMPLES], ok_rays]) if smask.any() else ok_rays
        dim = cl.dimension(allowed)
        # a group has no single rotation axis to keep: screwed relations fix it
        sdof, rax, rorg = cl.classify(dim, ok_rays, conc if dim == 1 else [], scr, True, self.tol)
        if scr and dim == 0:
            sdof = "fix"
        return Answer(sdof, ok_rays, smask if smask.any() else None, rax, rorg, sorted(partners),
                      np.array(normals).reshape(-1, 3))

    # ------------------------------------------------------------------ who blocks what
    def blocker_sets(self, cid: str, state: State) -> list[frozenset[str]]:
        """Minimal sets of present neighbours whose removal leaves ``cid`` a direction.

        Notes
        -----
        For every direction d of the direction set (candidate rays and samples), the
        neighbours whose side of the connection excludes d are B(d); removing B(d)
        frees d. The minimal sets among all B(d) are the ways to free the component
        (a set cover read straight off the per-side masks, one bit per neighbour).
        """
        act = self._active(cid, state)
        if not act:
            return [frozenset()]
        partners = [self.sides[cid][k].partner for k, _ in act]
        nr = len(self.candidate_rays(cid))
        if len(act) > 62:  # codes are int64 bit sets
            return [frozenset(partners)]
        code = np.zeros(nr + self.n_samples, dtype=np.int64)
        for bit, (k, u) in enumerate(act):
            m = self.side_masks(cid, k, u)
            blocked = np.empty(nr + self.n_samples, dtype=bool)
            blocked[:nr] = ~m.rays
            blocked[nr:] = False if m.samples is None else ~m.samples
            code |= blocked.astype(np.int64) << bit
        uniq = np.unique(code)
        sets = [frozenset(p for b, p in enumerate(partners) if (int(c) >> b) & 1) for c in uniq]
        sets.sort(key=lambda s: (len(s), sorted(s)))
        minimal: list[frozenset[str]] = []
        for s in sets:
            if not any(m <= s for m in minimal):
                minimal.append(s)
        return minimal

    def blocked_directions(self, cid: str, partner: str, state: State) -> str:
        """Words for what ``partner``'s relation leaves ``cid`` (for explanations)."""
        words = []
        for k, u in self._active(cid, state):
            s = self.sides[cid][k]
            if s.partner != partner:
                continue
            for ff in unscrew_features(s.features) if u else s.features:
                e = np.asarray(ff.axis, dtype=np.float64) * s.sign
                e = e / np.linalg.norm(e)
                if ff.ssr == "congruent":
                    words.append(f"congruent, blocks {axis_name(-e)}")
                elif ff.ssr == "concentric":
                    words.append(f"concentric, only along {axis_name(e, both=not ff.blind)}")
                else:
                    words.append("screwed, no translation")
        uniq = list(dict.fromkeys(words))
        more = f"; +{len(uniq) - 3} more" if len(uniq) > 3 else ""
        return "; ".join(uniq[:3]) + more


def axis_name(e: np.ndarray, both: bool = False) -> str:
    """``+z`` for a principal axis, else the rounded vector; ``±`` when both ways."""
    e = np.asarray(e, dtype=float)
    for name, ax in zip(("+x", "-x", "+y", "-y", "+z", "-z"), AXIS_RAYS):
        if float(e @ ax) > 1 - 1e-6:
            return ("±" + name[1]) if both else name
    v = "[" + ", ".join(f"{x:.2f}" for x in e) + "]"
    return ("±" + v) if both else v


def side_allows(query: RelationQuery, cid: str, partner: str, unscrewed: set[str], d: np.ndarray) -> bool:
    """Does ``partner``'s relation to ``cid`` allow the direction ``d`` (unit)?"""
    ok = True
    for s in query.sides[cid]:
        if s.partner != partner:
            continue
        u = s.screwed and (cid in unscrewed or partner in unscrewed)
        for ff in unscrew_features(s.features) if u else s.features:
            e = np.asarray(ff.axis, dtype=np.float64)
            sub = get_sub_space(ff.ssr, ff.fg, ff.origin, e / np.linalg.norm(e), blind=ff.blind, sign=s.sign)
            if sub.kind == HALFSPACE:
                ok &= bool(halfspaces_mask(d[None, :], sub.e[None, :], query.tol)[0])
            elif sub.kind == AXIS:
                ok &= bool(axis_mask(d[None, :], sub.e, sub.both_ways, query.tol)[0])
            else:
                ok = False
    return ok
