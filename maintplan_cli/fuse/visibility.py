"""Visibility space W_V: which components the camera sees, and which others hide them (Fig. 4).

Every component gets sample points on its surface. One batch of rays from the camera
centre to all sample points of all components is cast against the whole assembly
(Embree, else trimesh: :func:`.meshes.ray_hits`) with every hit kept; a hit on component ``o`` closer
than the sample point means ``o`` hides that point. This is independent of the
disassembly state, so it is computed once: the visibility of a component in a state is
then a boolean reduction over the components still present (:meth:`VisibilityTable.judge`).

A point on the component's own far side (its own surface is hit first) or outside the
camera's view cone or range is not counted at all; a component is visible when at
least ``min_fraction`` of its remaining points are unhidden.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

#: sample points per component: 64 resolves a 10 % visible fraction to +-4 % while one
#: batch for a 100-component assembly stays at 6,400 rays.
SAMPLES = 64
#: points are lifted this far (m) off their face along its normal, so that the face the
#: point lies on never counts as hiding it (10x the distance tolerance of geometry.tol).
LIFT = 1e-4


@dataclass(frozen=True)
class CameraModel:
    """``pose``: (4, 4) camera in the assembly frame, looking along its +z; ``fov_deg``: full cone angle."""

    pose: np.ndarray
    fov_deg: float | None = None
    max_range: float | None = None

    @property
    def origin(self) -> np.ndarray:
        return np.asarray(self.pose, dtype=float)[:3, 3]

    def in_view(self, points: np.ndarray) -> np.ndarray:
        """(k,) bool for (k, 3) points: inside the view cone and range."""
        v = np.asarray(points, dtype=float) - self.origin
        d = np.linalg.norm(v, axis=1)
        ok = d > 0
        if self.max_range is not None:
            ok &= d <= self.max_range
        if self.fov_deg is not None:
            axis = np.asarray(self.pose, dtype=float)[:3, 2]
            cos = (v @ axis) / np.maximum(d, 1e-12)
            ok &= cos >= np.cos(np.radians(self.fov_deg) / 2.0)
        return ok


def sample_surface(mesh, n: int = SAMPLES) -> tuple[np.ndarray, np.ndarray]:
    """Deterministic surface samples: (n, 3) points lifted by LIFT along their (n, 3) unit face normals.

    Stratified by area without a random state: sample j sits at the quantile
    (j + 0.5) / n of the cumulative face area; inside its triangle its barycentric
    coordinates are that quantile's remainder and the golden-ratio sequence.
    """
    areas = np.asarray(mesh.area_faces, dtype=float)
    if areas.size == 0 or areas.sum() <= 0:
        c = np.asarray(mesh.bounds, dtype=float).mean(axis=0) if len(mesh.vertices) else np.zeros(3)
        return c[None, :], np.array([[0.0, 0.0, 1.0]])
    cum = np.cumsum(areas)
    q = (np.arange(n) + 0.5) / n * cum[-1]
    faces = np.minimum(np.searchsorted(cum, q), len(areas) - 1)
    u = np.clip((q - (cum[faces] - areas[faces])) / np.maximum(areas[faces], 1e-300), 0.0, 1.0)
    v = np.mod((np.arange(n) + 0.5) * 0.6180339887498949, 1.0)
    flip = u + v > 1.0
    u, v = np.where(flip, 1.0 - u, u), np.where(flip, 1.0 - v, v)
    tri = np.asarray(mesh.triangles, dtype=float)[faces]
    pts = tri[:, 0] + u[:, None] * (tri[:, 1] - tri[:, 0]) + v[:, None] * (tri[:, 2] - tri[:, 0])
    normals = np.asarray(mesh.face_normals, dtype=float)[faces]
    return pts + LIFT * normals, normals


@dataclass
class VisibilityTable:
    """Per component: which of its sample points count and which components hide each one.

    ``counted[c]``: (k,) bool, point in view and on the side facing the camera;
    ``hidden_by[c][o]``: (k,) bool, component ``o`` hides the point.
    """

    counted: dict[str, np.ndarray] = field(default_factory=dict)
    hidden_by: dict[str, dict[str, np.ndarray]] = field(default_factory=dict)

    def judge(self, target: str, present: set[str], min_fraction: float) -> tuple[bool, float, list[str]]:
        """(visible, visible fraction, hiding components ranked by points hidden) in one state.

        ``present``: the components still in the assembly (the target need not be in it).
        """
        counted = self.counted.get(target)
        if counted is None or not counted.any():
            return False, 0.0, []
        hidden = np.zeros_like(counted)
        tally = []
        for o, mask in self.hidden_by.get(target, {}).items():
            if o in present:
                m = mask & counted
                if m.any():
                    hidden |= m
                    tally.append((-int(m.sum()), o))
        frac = float((counted & ~hidden).sum()) / float(counted.sum())
        return frac >= min_fraction, frac, [o for _, o in sorted(tally)]

    def fraction_without(self, target: str, present: set[str]) -> float:
        return self.judge(target, present, 0.0)[1]


def visibility_table(meshes: dict[str, object], camera: CameraModel, samples: int = SAMPLES,
                     occluders: dict[str, object] | None = None) -> VisibilityTable:
    """Cast one batch of rays from the camera to every component's samples (see module notes).

    Parameters
    ----------
    meshes : component id -> mesh (TriMesh or trimesh.Trimesh), assembly frame, downstream pose
    camera : the camera, assembly frame
    samples : points per component
    occluders : more meshes that may hide components but are not judged themselves
        (the scene's static meshes: table, machine housing), assembly frame
    """
    from maintplan_cli.fuse.meshes import TriMesh, concatenate, ray_hits

    ids = list(meshes)
    table = VisibilityTable()
    if not ids:
        return table
    pts, owner = [], []
    for k, c in enumerate(ids):
        p, _ = sample_surface(TriMesh.of(meshes[c]), samples)
        pts.append(p)
        owner.append(np.full(len(p), k))
    P = np.vstack(pts)
    own = np.concatenate(owner)
    extra = {o: m for o, m in (occluders or {}).items() if o not in meshes}
    ids_all = ids + list(extra)
    every = {**meshes, **extra}
    scene, face_owner = concatenate([TriMesh.of(every[c]) for c in ids_all])
    origin = camera.origin
    vec = P - origin
    dist = np.linalg.norm(vec, axis=1)
    dirs = vec / np.maximum(dist, 1e-12)[:, None]
    origins = np.broadcast_to(origin, P.shape).copy()
    # hits strictly between the camera and the point (the point is lifted off its face)
    ray_idx, tri_idx, _ = ray_hits(scene, origins, dirs, dist - LIFT / 2)
    hit_owner = face_owner[tri_idx]
    self_hit = np.zeros(len(P), dtype=bool)
    self_hit[ray_idx[hit_owner == own[ray_idx]]] = True
    view = camera.in_view(P)
    for k, c in enumerate(ids):
        sl = np.nonzero(own == k)[0]
        table.counted[c] = view[sl] & ~self_hit[sl]
        table.hidden_by[c] = {}
    starts = np.concatenate([[0], np.cumsum([len(p) for p in pts])])
    other = hit_owner != own[ray_idx]
    pairs = np.unique(np.stack([ray_idx[other], hit_owner[other]], axis=1), axis=0) if other.any() else []
    for r, o in pairs:
        k = int(own[r])
        masks = table.hidden_by[ids[k]]
        name = ids_all[int(o)]
        if name not in masks:
            masks[name] = np.zeros(len(table.counted[ids[k]]), dtype=bool)
        masks[name][int(r) - int(starts[k])] = True
    return table
