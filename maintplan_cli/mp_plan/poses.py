"""Concrete symbolic poses p_i -> p_{i+1} of the primitives (assembly frame, metres).

Direction: the allowed direction that leaves soonest. For ``lin``/``fits`` the allowed
axis rays (the axis pointing away from the partner); for ``agpp`` the centre of the
allowed cone (the unit mean of its directions) or, where the knowledge base prefers
axis-aligned moves, the nearest allowed principal axis; alternatives follow by angle.
Distance: until the part's bounding box clears its present neighbours' boxes along the
direction, plus the knowledge base's margin. Where meshes exist the direction is swept
to infinity with python-fcl against every part still present (the paper's condition
that the relative disassembly space equal the absolute one); the next candidate is
taken when it collides. A twist travels along its screw axis by the engaged thread
length and turns 2 pi length / pitch.
"""

from __future__ import annotations

import math

import numpy as np

from maintplan_cli.geometry.sphere import AXIS_RAYS
from maintplan_cli.mp_plan.query import RelationQuery

#: alternatives tried after the preferred direction when the fcl sweep collides
MAX_CANDIDATES = 24
#: (8, 3) which corner of a box takes the upper bound on each axis
_CORNER_BITS = np.array([[(i >> 2) & 1, (i >> 1) & 1, i & 1] for i in range(8)], dtype=bool)


class Geometry:
    """Bounding boxes of the components and, where meshes exist, fcl objects.

    Parameters
    ----------
    query : the planner's relation query (components and features)
    meshes : id -> ``trimesh.Trimesh`` in the assembly frame, m (may be empty)
    default_size : box edge for a component with no mesh and no feature extents, m
    shrink : inward offset of the moving mesh in the sweep so sliding contacts pass, m
    """

    def __init__(self, query: RelationQuery, meshes: dict | None = None, *, default_size: float = 0.02,
                 shrink: float = 1e-4):
        self.q = query
        self.meshes = meshes or {}
        self.shrink = shrink
        self.default_size = default_size
        self._boxes: dict[str, tuple[np.ndarray, np.ndarray]] = {}
        self._fcl: dict = {}
        self._corner_cache: dict[str, np.ndarray] = {}

    def box(self, cid: str) -> tuple[np.ndarray, np.ndarray]:
        """(lo, hi) bounding box of a component, m: its mesh's, else its features' (lazy)."""
        got = self._boxes.get(cid)
        if got is None:
            if cid in self.meshes:
                b = np.asarray(self.meshes[cid].bounds, dtype=float)
                got = (b[0], b[1])
            else:
                got = self._feature_box(cid, self.default_size)
            self._boxes[cid] = got
        return got

    def _feature_box(self, cid: str, size: float) -> tuple[np.ndarray, np.ndarray]:
        """Box of a component's features: each feature's origin widened by its radius
        across its axis and half its extent along it (planes: half the extent across)."""
        feats = [f for s in self.q.sides[cid] for f in s.features]
        if not feats:
            return -np.full(3, size / 2), np.full(3, size / 2)
        o = np.array([f.origin for f in feats], dtype=float)
        e = np.array([f.axis for f in feats], dtype=float)
        e = e / np.linalg.norm(e, axis=1)[:, None]
        r = np.array([f.radius or 0.0 for f in feats])[:, None]
        half = np.array([(f.extent or 0.0) / 2 for f in feats])[:, None]
        span = np.abs(np.eye(3)[None, :, :] - e[:, :, None] * e[:, None, :]).sum(axis=2)
        plane = np.array([f.fg == "plane" for f in feats])[:, None]
        low = np.where(plane, o - span * half, o - span * r - np.abs(e) * half)
        high = np.where(plane, o + span * half, o + span * r + np.abs(e) * half)
        lo, hi = low.min(axis=0), high.max(axis=0)
        c = (lo + hi) / 2
        half_box = np.maximum((hi - lo) / 2, size / 4)
        return c - half_box, c + half_box

    def center(self, cid: str) -> np.ndarray:
        lo, hi = self.box(cid)
        return (lo + hi) / 2

    def _corners(self, cid: str) -> np.ndarray:
        got = self._corner_cache.get(cid)
        if got is None:
            lo, hi = self.box(cid)
            got = np.where(_CORNER_BITS, hi, lo)
            self._corner_cache[cid] = got
        return got

    def clearance(self, cids: list[str], d: np.ndarray, others: list[str], shift=None) -> float:
        """Travel along unit ``d`` until the boxes of ``cids`` (moved by ``shift``, m) pass every box of ``others``, m."""
        if not others:
            return 0.0
        own = np.concatenate([self._corners(c) for c in cids]) @ d
        if shift is not None:
            own = own + float(np.asarray(shift, dtype=float) @ d)
        far = float((np.concatenate([self._corners(o) for o in others]) @ d).max())
        return max(0.0, far - float(own.min()))

    # ------------------------------------------------------------------ fcl
    def _object(self, cid: str, shrunk: bool):
        key = (cid, shrunk)
        if key not in self._fcl:
            import fcl

            m = self.meshes[cid]
            v = np.asarray(m.vertices, dtype=float)
            if shrunk and self.shrink > 0:
                # erode along the vertex normals: also right for hollow parts (a hose's
                # bore grows, so it slides off its nipple), unlike scaling about a centre
                v = v - np.asarray(m.vertex_normals, dtype=float) * self.shrink
            bvh = fcl.BVHModel()
            bvh.beginModel(len(v), len(m.faces))
            bvh.addSubModel(v, np.asarray(m.faces, dtype=np.int64))
            bvh.endModel()
            self._fcl[key] = bvh
        return self._fcl[key]

    def can_check(self, cids: list[str]) -> bool:
        return all(c in self.meshes for c in cids)

    def sweep_free(self, cids: list[str], d: np.ndarray, present: list[str], shift=None) -> bool:
        """True when moving ``cids`` (from their CAD pose moved by ``shift``, m) along ``d`` to
        infinity hits no mesh of ``present``."""
        import fcl

        others = [o for o in present if o in self.meshes and o not in cids]
        if not others:
            return True
        start = np.zeros(3) if shift is None else np.asarray(shift, dtype=float)
        length = self.clearance(cids, d, others, start) + 1e-3
        ext = min(float(np.min(self.box(c)[1] - self.box(c)[0])) for c in cids)
        n = int(min(400, max(8, math.ceil(length / max(ext / 4, 1e-4)))))
        manager = fcl.DynamicAABBTreeCollisionManager()
        objs = [fcl.CollisionObject(self._object(o, False), fcl.Transform()) for o in others]
        manager.registerObjects(objs)
        manager.setup()
        moving = [fcl.CollisionObject(self._object(c, True), fcl.Transform()) for c in cids]
        for s in np.linspace(length / n, length, n):
            for mo in moving:
                mo.setTransform(fcl.Transform(np.asarray(start + d * s, dtype=float)))
                req = fcl.CollisionRequest()
                data = fcl.CollisionData(request=req)
                manager.collide(mo, data, fcl.defaultCollisionCallback)
                if data.result.is_collision:
                    return False
        return True


def cone_centre(normals, samples: np.ndarray, rays: np.ndarray) -> np.ndarray | None:
    """Central direction of a cone of half-spaces: the unit sum of its distinct normals
    (exact for a hemisphere, a wedge's bisector, a corner's diagonal) when that lies
    strictly inside every half-space, else the unit mean of the allowed directions."""
    if normals is not None and len(normals):
        uniq = np.unique(np.round(np.asarray(normals, dtype=float), 9), axis=0)
        s = uniq.sum(axis=0)
        n = float(np.linalg.norm(s))
        if n > 1e-9 and float((uniq @ (s / n)).min()) > 1e-6:
            return s / n
    total = samples.sum(axis=0) + rays.sum(axis=0)
    norm = float(np.linalg.norm(total))
    return total / norm if norm > 1e-9 else None


def candidate_directions(query: RelationQuery, ans, *, prefer_axis: bool) -> list[np.ndarray]:
    """Allowed directions in order of preference (see the module docstring)."""
    rays = np.asarray(ans.rays, dtype=float).reshape(-1, 3)
    if ans.sdof == "free":
        return [np.array([0.0, 0.0, 1.0])] + [a for a in AXIS_RAYS if a[2] < 1]
    if ans.sdof != "agpp":  # lin, fits: the exact axis rays
        return [r for r in rays]
    samples = query.allowed_samples(ans)
    mean = cone_centre(ans.normals, samples, rays)
    allowed_axes = [a for a in AXIS_RAYS if any(float(a @ r) > 1 - 1e-9 for r in rays)]
    ref = mean if mean is not None else np.array([0.0, 0.0, 1.0])
    allowed_axes.sort(key=lambda a: -float(a @ ref))
    first = allowed_axes[:1] if (prefer_axis and allowed_axes) or mean is None else [mean]
    rest = allowed_axes + [r for r in rays]
    if len(samples):
        order = np.argsort(-(samples @ ref))[:MAX_CANDIDATES]
        rest += [samples[i] for i in order]
    out, seen = [], []
    for d in first + rest:
        if all(float(d @ s) < 1 - 1e-9 for s in seen):
            out.append(d)
            seen.append(d)
    return out[: MAX_CANDIDATES + 6]


def choose_motion(geom: Geometry, query: RelationQuery, cids: list[str], ans, present: list[str], *,
                  prefer_axis: bool, margin: float, shift=None) -> tuple[np.ndarray, float, str]:
    """Direction, distance (m) and how it was checked (``fcl``, ``fcl-colliding``, ``bounds``).

    ``shift``: (3,) m the parts already stand off their CAD pose (earlier primitives moved them).

    The candidate that clears soonest among the preferred ones is taken for exact
    rays (``lin``/``fits``: both ways of an axis compete on distance); for a cone its
    centre comes first. With meshes the first candidate whose sweep is free wins.
    """
    cands = candidate_directions(query, ans, prefer_axis=prefer_axis)
    neigh = sorted({p for c in cids for p in query.neighbours[c]} & set(present) - set(cids))
    dist = [geom.clearance(cids, d, neigh, shift) for d in cands]
    if ans.sdof != "agpp":  # an axis: of its two ways, the one that leaves soonest
        order = sorted(range(len(cands)), key=lambda i: (round(dist[i], 9), i))
        cands, dist = [cands[i] for i in order], [dist[i] for i in order]
    if geom.can_check(cids):
        for d, s in zip(cands, dist):
            if geom.sweep_free(cids, d, present, shift):
                return d, s + margin, "fcl"
        return cands[0], dist[0] + margin, "fcl-colliding"
    return cands[0], dist[0] + margin, "bounds"
