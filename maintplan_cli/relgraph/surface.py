"""Surface samples of a part mesh and the fits used to read contacts off them.

* :func:`sample_part` -- area-weighted surface samples with their face normals, denser
  on curved faces (holes, pins, threads) than on flat ones.
* :func:`fit_rotation_axis` -- the axis of a surface of revolution from points and
  normals: every normal line of such a surface meets the axis, which is linear in the
  axis' Plücker coordinates (a, c x a) (Pottmann & Wallner, line geometry); the
  smallest singular vector solves it for cylinders, cones and, closely, threads.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

#: at most this many samples per part (memory/time bound; spacing grows beyond it).
MAX_SAMPLES = 20_000
#: adjacent faces meeting at an angle between these (rad) lie on one smooth curved
#: surface (a 12-gon cylinder has 30 deg between facets, a hexagon 60 deg): such
#: faces are sampled at the fine spacing, where a hole or a thread needs it.
CURVED_MIN = math.radians(0.5)
CURVED_MAX = math.radians(40.0)


@dataclass
class PartSurface:
    """Samples of one part (arrays in m, assembly frame).

    Attributes
    ----------
    points, normals : (k, 3) float, samples and their outward unit face normals
    area : (k,) float, m^2 represented by each sample
    local : (k,) float, sample spacing around each sample, m (fine on curved faces)
    on_curved : (k,) bool, the sample's face meets a neighbour at a small angle
    spacing : the coarsest spacing, m (search radii)
    bounds : (2, 3) float, axis-aligned bounding box (a prefilter only)
    centre : (3,) float, area-weighted centroid of the surface, m
    exact_curved : ``on_curved`` is exact (from a B-rep), not inferred from a mesh
    """

    points: np.ndarray
    normals: np.ndarray
    area: np.ndarray
    local: np.ndarray
    on_curved: np.ndarray
    spacing: float
    bounds: np.ndarray
    centre: np.ndarray = None
    exact_curved: bool = False
    _tree: object = None
    _tree6: object = None

    @property
    def tree(self):
        """KD-tree of the sample positions."""
        if self._tree is None:
            from scipy.spatial import cKDTree

            self._tree = cKDTree(self.points)
        return self._tree

    @property
    def normal_weight(self) -> float:
        """Length (m) that one unit of normal difference weighs in :attr:`tree6`."""
        return 4.0 * self.spacing

    @property
    def tree6(self):
        """KD-tree of (position, normal x ``normal_weight``): neighbours that also face alike."""
        if self._tree6 is None:
            from scipy.spatial import cKDTree

            self._tree6 = cKDTree(np.concatenate([self.points, self.normals * self.normal_weight], axis=1))
        return self._tree6


def curved_faces(mesh) -> np.ndarray:
    """(f,) bool: faces meeting a neighbour at a small, non-zero angle (smooth curved surface)."""
    curved = np.zeros(len(mesh.faces), dtype=bool)
    adj = mesh.face_adjacency
    if len(adj) == 0:
        return curved
    ang = mesh.face_adjacency_angles
    sel = (ang > CURVED_MIN) & (ang < CURVED_MAX)
    curved[adj[sel, 0]] = True
    curved[adj[sel, 1]] = True
    return curved


def _sample_faces(mesh, faces: np.ndarray, count: int, rng: np.random.Generator):
    areas = np.asarray(mesh.area_faces, dtype=np.float64)[faces]
    cdf = np.cumsum(areas)
    pick = np.searchsorted(cdf, rng.uniform(0.0, cdf[-1], size=count), side="right")
    face = faces[np.clip(pick, 0, len(faces) - 1)]
    u, v = rng.uniform(size=(2, count))
    flip = u + v > 1.0
    u[flip], v[flip] = 1.0 - u[flip], 1.0 - v[flip]
    tri = np.asarray(mesh.triangles)[face]
    pts = tri[:, 0] + u[:, None] * (tri[:, 1] - tri[:, 0]) + v[:, None] * (tri[:, 2] - tri[:, 0])
    return pts, np.asarray(mesh.face_normals)[face], face


def sample_part(
    mesh, spacing: float, rng: np.random.Generator, fine: float | None = None, *, curved=None, exact=None,
    max_samples: int = MAX_SAMPLES,
) -> PartSurface:
    """Area-weighted random surface samples: ``spacing`` (m) apart on flat faces and
    ``fine`` apart on curved ones (default: the same).

    Parameters
    ----------
    curved : (f,) bool per triangle, the triangle lies on a curved surface (default:
        from the dihedral angles, :func:`curved_faces`; a B-rep knows it exactly)
    exact : callable ``(triangle indices, points, triangle normals) -> normals``: the
        exact surface normals at the samples (a B-rep's planes, cylinders and cones),
        in place of the triangles' normals
    max_samples : cap on the samples (spacings grow alike beyond it)

    With ``curved`` given the flags are exact (``PartSurface.exact_curved``).
    """
    fine = spacing if fine is None else min(fine, spacing)
    areas = np.asarray(mesh.area_faces, dtype=np.float64)
    curved_given = curved is not None
    curved = curved_faces(mesh) if curved is None else np.asarray(curved, dtype=bool)
    groups = [(np.flatnonzero(~curved), spacing, False), (np.flatnonzero(curved), fine, True)]
    groups = [(f, h, c) for f, h, c in groups if len(f) and areas[f].sum() > 0]
    want = [areas[f].sum() / h**2 for f, h, _ in groups]
    scale = max(1.0, sum(want) / max_samples)  # beyond the cap every spacing grows alike
    pts, nrm, area, local, flag = [], [], [], [], []
    for (f, _h, c), w in zip(groups, want):
        count = int(max(16, math.ceil(w / scale)))
        p, n, tri = _sample_faces(mesh, f, count, rng)
        if exact is not None:
            n = exact(tri, p, n)
        a = areas[f].sum() / count
        pts.append(p)
        nrm.append(n)
        area.append(np.full(count, a))
        local.append(np.full(count, math.sqrt(a)))
        flag.append(np.full(count, c))
    local_all = np.concatenate(local)
    return PartSurface(
        points=np.concatenate(pts),
        normals=np.concatenate(nrm),
        area=np.concatenate(area),
        local=local_all,
        on_curved=np.concatenate(flag),
        spacing=float(local_all.max()),
        bounds=np.asarray(mesh.bounds, dtype=np.float64),
        centre=_area_centroid(mesh),
        exact_curved=curved_given,
    )


def _area_centroid(mesh) -> np.ndarray:
    a = np.asarray(mesh.area_faces, dtype=np.float64)
    c = np.asarray(mesh.triangles_center, dtype=np.float64)
    return (a[:, None] * c).sum(axis=0) / max(float(a.sum()), 1e-300)


def part_size(mesh) -> np.ndarray:
    """(3,) extents of the part along its principal axes, largest first, m.

    The axes are the eigenvectors of the area-weighted scatter of the surface, so the
    sizes are the same in any pose (an axis-aligned box of a rotated beam is not).
    """
    a = np.asarray(mesh.area_faces, dtype=np.float64)
    c = np.asarray(mesh.triangles_center, dtype=np.float64)
    m = (a[:, None] * c).sum(axis=0) / max(float(a.sum()), 1e-300)
    q = c - m
    _, vec = np.linalg.eigh((a[:, None] * q).T @ q)
    proj = (np.asarray(mesh.vertices, dtype=np.float64) - m) @ vec
    return np.sort(np.ptp(proj, axis=0))[::-1]


def unit(v) -> np.ndarray:
    """``v`` / |v| (float64)."""
    v = np.asarray(v, dtype=np.float64)
    return v / np.linalg.norm(v)


@dataclass
class AxisFit:
    """Result of :func:`fit_rotation_axis`.

    Attributes
    ----------
    axis : (3,) unit direction; point : (3,) a point on the axis, m
    radius : median distance of the samples from the axis, m
    residual : 90th percentile distance of the normal lines from the axis, m
    axial : (k,) float, ``n . axis`` of every sample (0 for a cylinder)
    max_gap : largest angular gap of the samples around the axis, rad
    """

    axis: np.ndarray
    point: np.ndarray
    radius: float
    residual: float
    axial: np.ndarray
    max_gap: float


def fit_rotation_axis(points: np.ndarray, normals: np.ndarray) -> AxisFit | None:
    """Axis of the surface of revolution through ``points`` with ``normals``.

    Parameters
    ----------
    points, normals : (k, 3) float, k >= 6

    Returns
    -------
    AxisFit, or None when the samples determine no axis (a plane, a sphere, too few).
    """
    if len(points) < 6:
        return None
    centroid = points.mean(axis=0)
    p = points - centroid
    rows = np.concatenate([np.cross(p, normals), normals], axis=1)
    scale = max(float(np.linalg.norm(p, axis=1).max()), 1e-12)
    rows[:, :3] /= scale  # balance the two blocks so the SVD is well conditioned
    _, s, vt = np.linalg.svd(rows, full_matrices=False)
    # A cylinder's normals all meet the line at infinity too: the null vector (0, a)
    # (no axis part) joins the true one, so take the smaller of the last two singular
    # vectors that has an axis part.
    k = 5 if np.linalg.norm(vt[5, :3]) > 0.3 else 4
    if s[k] > 0.05 * s[0] or s[3] < 0.01 * s[0] or np.linalg.norm(vt[k, :3]) <= 0.3:
        return None  # no axis, or a family of them (plane, sphere)
    a = vt[k, :3] / scale
    b = vt[k, 3:]
    na = float(np.linalg.norm(a))
    a, b = a / na, b / na
    c = np.cross(a, b) + centroid
    rel = points - c
    nxa = np.cross(normals, a)
    w = np.linalg.norm(nxa, axis=1)
    ok = w > 0.2
    if ok.sum() < 6:
        return None
    dist_line = np.abs(np.einsum("ij,ij->i", nxa[ok], rel[ok])) / w[ok]
    radial = rel - np.outer(rel @ a, a)
    r = np.linalg.norm(radial, axis=1)
    # angular coverage around the axis: the largest gap between sample angles
    ref = np.cross(a, [1.0, 0, 0]) if abs(a[0]) < 0.9 else np.cross(a, [0, 1.0, 0])
    ref /= np.linalg.norm(ref)
    ang = np.sort(np.arctan2(radial @ np.cross(a, ref), radial @ ref))
    gaps = np.diff(np.concatenate([ang, [ang[0] + 2 * math.pi]]))
    return AxisFit(
        axis=a,
        point=c,
        radius=float(np.median(r)),
        residual=float(np.percentile(dist_line, 90)),
        axial=normals @ a,
        max_gap=float(gaps.max()),
    )


def refine_cylinder(points: np.ndarray, normals: np.ndarray, fit: AxisFit) -> AxisFit:
    """Sharpen a cylinder's axis: it is the direction most orthogonal to all normals.

    Facet normals of a meshed cylinder are exactly orthogonal to its axis, so the
    smallest eigenvector of the normals' scatter is exact up to round-off, where the
    line-geometry fit carries the facets' chord error. The axis point is then the
    least-squares meeting point of the normal lines in the orthogonal plane.
    """
    lam, vec = np.linalg.eigh(normals.T @ normals)
    a = vec[:, 0]
    if float(a @ fit.axis) < 0:
        a = -a
    # normal lines in the plane orthogonal to a: minimise sum |P_i (c - p_i)|^2,
    # P_i = I - a a^T - m_i m_i^T with m_i the in-plane unit normal
    m = normals - np.outer(normals @ a, a)
    m /= np.maximum(np.linalg.norm(m, axis=1, keepdims=True), 1e-12)
    proj = np.eye(3) - np.outer(a, a)
    lhs = len(points) * proj - np.einsum("ij,ik->jk", m, m)
    rhs = points.sum(axis=0) @ proj - np.einsum("ij,i->j", m, np.einsum("ij,ij->i", m, points))
    # lhs is singular along a: solve in the plane with a pseudo-inverse
    c = np.linalg.lstsq(lhs, rhs, rcond=1e-9)[0]
    c = c - a * float((c - fit.point) @ a)
    rel = points - c
    r = np.linalg.norm(rel - np.outer(rel @ a, a), axis=1)
    return AxisFit(axis=a, point=c, radius=float(np.median(r)), residual=fit.residual,
                   axial=normals @ a, max_gap=fit.max_gap)
