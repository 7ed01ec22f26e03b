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
