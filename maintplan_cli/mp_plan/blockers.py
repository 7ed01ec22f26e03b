"""Who blocks what: minimal blocker sets, sub-assembly spaces, explanations, side checks.

Built on :class:`maintplan_cli.mp_plan.query.RelationQuery`'s per-side cells.
"""

from __future__ import annotations

import numpy as np

from maintplan_cli.geometry.sphere import AXIS_RAYS
from maintplan_cli.mp_plan.query import Answer, RelationQuery, State, dedupe_rays, unit
from maintplan_cli.relgraph import classify as cl
from maintplan_cli.relgraph.subspace import axis_mask, halfspaces_mask


def group_query(q: RelationQuery, members: list[str], state: State) -> Answer:
    """Joint disassembly space of a connected group: its relations to the rest only."""
    inside = set(members)
    rays = dedupe_rays(np.concatenate([q.candidate_rays(m) for m in sorted(inside)]))
    rmask = np.ones(len(rays), dtype=bool)
    partners, conc, scr, normals = set(), [], [], []
    for m in sorted(inside):
        for k, u in q.active_sides(m, state):
            s = q.sides[m][k]
            if s.partner in inside:
                continue
            partners.add(s.partner)
            g = q.side_geom(m, k, u)
            normals.append(g.normals)
            for (e, o), both in zip(g.axes, g.axis_both):
                conc.append((e, o))
                rmask &= axis_mask(rays, e, both, q.tol)
            if g.screwed:
                scr += g.screwed
                rmask[:] = False
    n = np.concatenate(normals) if normals else np.zeros((0, 3))
    if not partners:
        return Answer("free", rays, n, False, None, None, [])
    if len(n):
        rmask &= halfspaces_mask(rays, n, q.tol)
    ok_rays = rays[rmask]
    confined = bool(conc or scr)
    dim = q.dimension(n, ok_rays, confined)
    # a group has no single rotation axis to keep: screwed relations fix it
    sdof, rax, rorg = cl.classify(dim, ok_rays, conc if dim == 1 else [], scr, True, q.tol)
    if scr and dim == 0:
        sdof = "fix"
    return Answer(sdof, ok_rays, n, confined, rax, rorg, sorted(partners))


def blocker_sets(q: RelationQuery, cid: str, state: State) -> list[frozenset[str]]:
    """Minimal sets of present neighbours whose removal leaves ``cid`` a direction.

    Notes
    -----
    For a direction d, the neighbours whose side of the connection excludes d are
    B(d); removing B(d) frees d. The minimal sets among all B(d) are the ways to free
    the component (a set cover read off the per-side ray bitsets, one bit per
    neighbour). The component's candidate rays suffice: the half-spaces are closed, so
    every direction on the boundary of an open cell of their arrangement is excluded by
    at most the neighbours that exclude the cell, and the cell's boundary holds a
    candidate ray (a cross product of two of its normals, or the normal itself when
    only one plane bounds it); axis constraints are candidate rays themselves.
    Cached per state key (the component's removed neighbours and unscrewed partners).
    """
    key = q.state_key(cid, state)
    got = q.blockers.get(key)
    if got is not None:
        return got
    _, rem, uns = key
    act = q._active(cid, rem, uns)
    if not act:
        q.blockers[key] = out = [frozenset()]
        return out
    c = q.compiled(cid)
    partners = [q.sides[cid][k].partner for k, _ in act]
    full = (1 << len(c.rays)) - 1
    # rays grouped by the sides that exclude them: split the ray set side by side
    groups: dict[int, int] = {full: 0}  # ray bitset -> bitset of the excluding sides
    for bit, a in enumerate(act):
        m = c.side_rays[a]
        nxt: dict[int, int] = {}
        for rays, code in groups.items():
            inside, outside = rays & m, rays & ~m
            if inside:
                nxt[inside] = code
            if outside:
                nxt[outside] = code | (1 << bit)
        groups = nxt
    sets = [frozenset(p for b, p in enumerate(partners) if (code >> b) & 1) for code in set(groups.values())]
    sets.sort(key=lambda s: (len(s), sorted(s)))
    minimal: list[frozenset[str]] = []
    for s in sets:
        if not any(m <= s for m in minimal):
            minimal.append(s)
    q.blockers[key] = minimal
    return minimal


def blocked_directions(q: RelationQuery, cid: str, partner: str, state: State) -> str:
    """Words for what ``partner``'s relation leaves ``cid`` (for explanations)."""
    words = []
    for k, u in q.active_sides(cid, state):
        s = q.sides[cid][k]
        if s.partner != partner:
            continue
        for ff in q.side_features(cid, k, u):
            e = unit(ff.axis) * s.sign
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


def side_allows(q: RelationQuery, cid: str, partner: str, unscrewed: set[str], d: np.ndarray) -> bool:
    """Does ``partner``'s relation to ``cid`` allow the direction ``d`` (unit)?"""
    for k, s in enumerate(q.sides[cid]):
        if s.partner != partner:
            continue
        u = s.screwed and (cid in unscrewed or partner in unscrewed)
        if not q.side_allows(cid, k, u, d):
            return False
    return True
