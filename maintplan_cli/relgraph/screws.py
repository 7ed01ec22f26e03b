"""Axes and fasteners of a mesh-derived model (step 5 of ``relgraph.contacts``).

* :func:`merge_axes` -- two fits of one screw (in the part's hole and in the base's
  thread) differ by sampling noise; the sdof rules compare axes with the strict angular
  tolerance, so nearly coaxial axis features are made exactly coaxial.
* :func:`merge_directions` -- nearly parallel normals and axes of the whole model are
  made exactly parallel (pose-invariant, in place of snapping to coordinate axes).
* :func:`mark_screwed` -- a part named or typed screw/bolt has its coaxial concentric
  contact nearest its tip (the smaller end) made ``screwed``; a nut, all of them.
"""

from __future__ import annotations

import math
import re

import numpy as np

from maintplan_cli.relgraph.surface import unit

SCREW_WORDS = re.compile(r"(screw|bolt)", re.IGNORECASE)
NUT_WORDS = re.compile(r"nut", re.IGNORECASE)


def part_type(cid: str) -> str:
    """``screw`` / ``nut`` / ``part`` from a file stem."""
    if SCREW_WORDS.search(cid):
        return "screw"
    if NUT_WORDS.search(cid):
        return "nut"
    return "part"


def _r(v) -> list[float]:
    return [round(float(x), 9) + 0.0 for x in v]


#: directions of a model within this angle (rad, 0.11 deg) are made exactly parallel:
#: fitted normals carry float noise and axis fits on faceted, chamfered bores ~1e-3
#: rad of scatter, while parts designed tilted are tilted by whole degrees.
MERGE_ANGLE = 2e-3


def oriented_axis(a: np.ndarray, away: np.ndarray) -> np.ndarray:
    """Unit ``a`` signed to point along ``away`` (from the partner towards the part);
    when ``a`` is orthogonal to ``away``, its largest component is made positive."""
    a = unit(a)
    s = float(a @ away)
    if abs(s) > 1e-6 * max(float(np.linalg.norm(away)), 1e-300):
        return a if s > 0 else -a
    k = int(np.argmax(np.abs(a)))
    return a if a[k] > 0 else -a


def merge_directions(connections: list[dict], angle: float = MERGE_ANGLE) -> None:
    """Make nearly parallel (or antiparallel) feature directions exactly so (in place).

    Greedy in feature order (which does not depend on the pose): the first unassigned
    direction seeds a group of every direction within ``angle`` of its line; each member
    is replaced by the group's mean line, keeping its own sense. Plane normals are
    least-squares fits over many points and lie on the exact face; axis fits carry the
    facets' chord error: when a group has planes, their mean alone is taken.
    """
    refs = [(ci, fi) for ci, con in enumerate(connections) for fi in range(len(con["features"]))]
    if len(refs) < 2:
        return
    e = np.array([unit(connections[ci]["features"][fi]["axis"]) for ci, fi in refs])
    cos_t = math.cos(angle)
    group = np.full(len(refs), -1)
    for i in range(len(refs)):
        if group[i] >= 0:
            continue
        free = np.flatnonzero(group < 0)
        hit = free[np.abs(e[free] @ e[i]) >= cos_t]
        group[hit] = i
        if len(hit) < 2:
            continue
        signs = np.where(e[hit] @ e[i] >= 0, 1.0, -1.0)
        plane = np.array([connections[refs[k][0]]["features"][refs[k][1]]["fg"] == "plane"
                          and connections[refs[k][0]]["features"][refs[k][1]]["ssr"] == "congruent" for k in hit])
        w = plane if plane.any() else np.ones(len(hit), dtype=bool)
        mean = unit((e[hit][w] * signs[w, None]).sum(axis=0))
        for k, s in zip(hit, signs):
            ci, fi = refs[k]
            connections[ci]["features"][fi]["axis"] = _r(s * mean)


def merge_axes(connections: list[dict], angle: float = math.radians(1.0), dist: float = 5e-4) -> None:
    """Make nearly coaxial axis features exactly coaxial (in place).

    Two fits of one screw (in the part's hole and in the base's thread) differ by the
    sampling noise; the sdof rules compare axes with the strict angular tolerance, so
    axes within ``angle`` and ``dist`` of each other are replaced by their mean line.
    """
    refs = [
        (ci, fi)
        for ci, con in enumerate(connections)
        for fi, f in enumerate(con["features"])
        if f["ssr"] in ("concentric", "screwed")
    ]
    if len(refs) < 2:
        return
    axes = np.array([connections[ci]["features"][fi]["axis"] for ci, fi in refs], dtype=float)
    pts = np.array([connections[ci]["features"][fi]["origin"] for ci, fi in refs], dtype=float)
    group = list(range(len(refs)))

    def root(i):
        while group[i] != i:
            group[i] = group[group[i]]
            i = group[i]
        return i

    cos_t = math.cos(angle)
    for i in range(len(refs)):
        for j in range(i + 1, len(refs)):
            if abs(float(axes[i] @ axes[j])) < cos_t:
                continue
            off = pts[j] - pts[i]
            if np.linalg.norm(np.cross(off, axes[i])) <= dist:
                group[root(j)] = root(i)
    for g in {root(i) for i in range(len(refs))}:
        members = [i for i in range(len(refs)) if root(i) == g]
        if len(members) < 2:
            continue
        ref = axes[members[0]]
        signs = np.sign(axes[members] @ ref)
        mean = unit((axes[members] * signs[:, None]).sum(axis=0))
        centre = pts[members].mean(axis=0)
        for i in members:
            ci, fi = refs[i]
            f = connections[ci]["features"][fi]
            s = 1.0 if float(np.asarray(f["axis"]) @ mean) >= 0 else -1.0
            o = centre + mean * float((pts[i] - centre) @ mean)
            f["axis"] = _r(s * mean)
            f["origin"] = _r(o)


def _tip_point(mesh, axis: np.ndarray) -> np.ndarray:
    """The end of a screw-like part with the smaller radius (the tip), on its axis."""
    v = np.asarray(mesh.vertices)
    c = v.mean(axis=0)
    s = (v - c) @ axis
    r = np.linalg.norm((v - c) - np.outer(s, axis), axis=1)
    lo, hi = s.min(), s.max()
    span = max(hi - lo, 1e-12)
    r_lo = r[s <= lo + 0.2 * span].max()
    r_hi = r[s >= hi - 0.2 * span].max()
    return c + axis * (lo if r_lo <= r_hi else hi)


def mark_screwed(components: list[dict], connections: list[dict], meshes: dict) -> None:
    """Step 5 of the module notes (in place)."""
    types = {c["id"]: c["type"] for c in components}
    for cid, typ in types.items():
        if typ not in ("screw", "nut"):
            continue
        conc = [
            (ci, fi)
            for ci, con in enumerate(connections)
            if cid in (con["a"], con["b"])
            for fi, f in enumerate(con["features"])
            if f["ssr"] == "concentric" and not f.get("blind")
        ]
        if not conc:
            continue
        if typ == "nut":
            chosen = conc
        else:
            axis = np.array(connections[conc[0][0]]["features"][conc[0][1]]["axis"])
            tip = _tip_point(meshes[cid], axis)
            dist = [float(np.linalg.norm(np.array(connections[ci]["features"][fi]["origin"]) - tip)) for ci, fi in conc]
            chosen = [conc[int(np.argmin(dist))]]
        for ci, fi in chosen:
            connections[ci]["features"][fi]["ssr"] = "screwed"
            connections[ci]["features"][fi]["fg"] = "line"


#: a hole coaxial with a fastener, no wider than this x the thread's nominal radius, is
#: its clearance hole (ISO 273 coarse: M5 5.8 mm, M12 14.5 mm); as ``cad.model``'s
CLEARANCE_FIT = 1.25


def _axis_of(S):
    """(axis, point) of a part's surface of revolution from its curved samples, or None."""
    from maintplan_cli.relgraph.surface import fit_rotation_axis

    sel = np.flatnonzero(S.on_curved)
    if len(sel) < 12:
        return None
    if len(sel) > 4000:
        sel = sel[np.linspace(0, len(sel) - 1, 4000).astype(np.int64)]
    fit = fit_rotation_axis(S.points[sel], S.normals[sel])
    if fit is None:
        return None
    return unit(fit.axis), fit.point


def fastener_from_samples(S, name: str, vertices) -> tuple[str, str | None, tuple | None]:
    """(``screw`` | ``nut`` | ``part``, thread, (axis, point)) of a meshed part by its
    geometry (the rules of ``cad.faces.fastener_kind``): a surface of revolution about
    one axis (its faces' normal lines meet the axis, or are parallel to it), with an ISO
    designation in its name for the thread (a simple mesh models none), longer along
    the axis than across its head for a screw, short with a bore for a nut."""
    from maintplan_cli.cad.faces import thread_of_name

    thread = thread_of_name(name)
    got = _axis_of(S)
    if thread is None or got is None:
        return "part", None, got
    a, c = got
    rel = S.points - c
    t = rel @ a
    radial = rel - np.outer(t, a)
    r = np.linalg.norm(radial, axis=1)
    nxa = np.cross(S.normals, a)
    w = np.linalg.norm(nxa, axis=1)
    # facet normals of a tessellated cylinder tilt up to ~0.1 rad off the radial direction
    meets = np.abs(np.einsum("ij,ij->i", nxa, rel)) <= 0.15 * np.maximum(r, 1e-12) * np.maximum(w, 1e-12)
    on_axis = (w < 0.05) | ((w > 0.2) & meets)
    revolution = float(S.area[on_axis].sum() / max(S.area.sum(), 1e-300))
    cyl = (np.abs(S.normals @ a) < 0.1) & on_axis
    if not cyl.any():
        return "part", None, got
    r_small = float(np.percentile(r[cyl], 2))
    v = np.asarray(vertices) - c
    tv = v @ a
    axial = float(np.ptp(tv))
    across = 2.0 * float(np.max(np.linalg.norm(v - np.outer(tv, a), axis=1)))
    if revolution >= 0.6 and axial >= 3 * r_small and across > 2.2 * r_small and axial >= 0.9 * across:
        return "screw", thread, got
    if axial < 0.3 * across:
        return "part", None, got
    if revolution >= 0.6 and axial < 5 * r_small:
        return "nut", thread, got
    return "part", None, got


def clearance_fits(connections: list[dict], surf: dict, fasteners: dict, pairs, contact_area: float) -> None:
    """Concentric features between a meshed fastener and the parts its shank passes
    through with a clearance (in place; ``cad.model._clearance_fits`` for meshes).

    Parameters
    ----------
    surf : id -> PartSurface
    fasteners : id -> (thread, axis, point) of the parts typed screw
    pairs : candidate (id, id) pairs (the broad phase)
    """
    index = {frozenset((c["a"], c["b"])): c for c in connections}
    for sid, (thread, a, c) in fasteners.items():
        rn = 0.5e-3 * float(thread[1:])
        S = surf.get(sid)
        if S is None:
            continue
        ts = (S.points - c) @ a
        lo_s, hi_s = float(ts.min()), float(ts.max())
        for x, y in pairs:
            if sid not in (x, y):
                continue
            oid = y if x == sid else x
            Q = surf.get(oid)
            if Q is None:
                continue
            rel = Q.points - c
            t = rel @ a
            radial = rel - np.outer(t, a)
            r = np.linalg.norm(radial, axis=1)
            u = radial / np.maximum(r, 1e-300)[:, None]
            sel = ((t >= lo_s) & (t <= hi_s) & (r >= rn * 0.999) & (r <= CLEARANCE_FIT * rn)
                   & (np.einsum("ij,ij->i", Q.normals, u) < -math.cos(math.radians(10.0))))
            if sel.sum() < 6 or float(Q.area[sel].sum()) < contact_area:
                continue
            ref = np.cross(a, [1.0, 0, 0]) if abs(a[0]) < 0.9 else np.cross(a, [0, 1.0, 0])
            ref /= np.linalg.norm(ref)
            ang = np.sort(np.arctan2(u[sel] @ np.cross(a, ref), u[sel] @ ref))
            if np.diff(np.concatenate([ang, [ang[0] + 2 * math.pi]])).max() >= math.radians(120.0):
                continue
            con = index.get(frozenset((sid, oid)))
            feats = [] if con is None else con["features"]
            if any(f["ssr"] in ("concentric", "screwed") and abs(abs(float(np.dot(unit(f["axis"]), a))) - 1) < 1e-3
                   and np.linalg.norm(np.cross(np.asarray(f["origin"]) - c, a)) < 0.2 * rn for f in feats):
                continue
            r_hole = float(np.median(r[sel]))
            ss = (np.abs(S.normals @ a) < 0.1) & (ts >= t[sel].min()) & (ts <= t[sel].max())
            rs = np.linalg.norm((S.points - c) - np.outer(ts, a), axis=1)
            r_shank = float(np.percentile(rs[ss], 2)) if ss.any() else rn
            away = S.centre - Q.centre
            e = a if float(a @ away) >= 0 else -a
            mid = 0.5 * (float(t[sel].min()) + float(t[sel].max()))
            feat = {"ssr": "concentric", "fg": "line", "origin": _r(c + a * mid), "axis": _r(e),
                    "radius": round(r_hole, 9), "extent": round(float(np.ptp(t[sel])), 9),
                    "clearance": round(max(r_hole - r_shank, 0.0), 9)}
            if con is None:
                con = {"a": sid, "b": oid, "features": []}
                connections.append(con)
                index[frozenset((sid, oid))] = con
            elif con["a"] != sid:
                feat["axis"] = _r(-e)
            con["features"].append(feat)
