"""Contacts from meshes: derive the relational model G_SSR from parts in assembled pose.

Pipeline (:func:`extract_assembly`):

0. **Scale**: every length is relative to the parts' size. The size of a part is the
   largest extent along its principal axes (pose-invariant, unlike a bounding box);
   the assembly's scale ``L`` is the median part size, and the tolerances (given for
   ``REF_SIZE``) are scaled by ``L / REF_SIZE`` (:func:`scaled_tolerances`). A user's
   ``clearance`` (m) overrides the scaled radial clearance.
1. **Broad phase**: axis-aligned bounding boxes inflated by the contact gap; only
   overlapping pairs go on (a sort-and-sweep over x, then a vectorised y/z test),
   never all pairs of faces. The boxes only prune: the result does not depend on them.
2. **Contact samples**: every part is sampled once (``surface.sample_part``); a sample
   of part A touches B when one of B's nearest samples lies within reach, faces it
   (``n_A . n_B <= -cos 30 deg``), is near along the surface and its point-to-plane
   distance is at most the radial clearance (the shared peg-in-hole has 0.056 mm).
   Only a coaxial fit (step 4) may use that clearance; every other contact needs the
   surfaces to coincide within the *contact gap* (``CONTACT_GAP_REL`` x L), so that a
   rounded edge passing 0.05 mm from a face is not a contact.
3. **Planar congruent contacts**: touching samples on locally flat surface (no
   neighbouring sample's normal turns by 3-40 deg), grouped by normal;
   a group whose area (samples x area per sample) reaches ``Tolerances.contact_area``
   is a ``congruent plane`` with ``axis = -n_A`` (A leaves away from B), ``n_A`` the
   normal of the plane fitted to the group's points (not one triangle's).
4. **Curved contacts**: touching samples on curved faces, split into spatially
   connected patches, each fitted with a rotation axis. A patch that wraps the axis
   (largest angular gap < 120 deg) is ``concentric`` when its normals are radial
   (cylinder: pin in hole, shaft in bore), ``screwed`` when its normals tilt both ways
   along the axis (thread flanks), a blind ``concentric`` for a one-sided cone (a
   seat). Other curved patches become ``congruent point`` contacts per normal bin.
5. **Screwed by name**: for a part named or typed screw/bolt, its coaxial concentric
   contact nearest its tip becomes ``screwed``; a nut's concentric contact too.
6. **Directions of the assembly**: nearly parallel normals and axes of the whole model
   are made exactly parallel (``screws.merge_directions``), in place of snapping to the
   coordinate axes, which a rotation breaks.
"""

from __future__ import annotations

import math

import numpy as np

from maintplan_cli.artifacts.assembly import AssemblyData
from maintplan_cli.geometry.tol import DEFAULT, Tolerances
from maintplan_cli.relgraph.screws import mark_screwed, merge_axes, merge_directions, oriented_axis, part_type
from maintplan_cli.relgraph.surface import (
    PartSurface,
    fit_rotation_axis,
    part_size,
    refine_cylinder,
    sample_part,
    unit,
)

#: default sample spacing = median part size / this: 0.8 mm on 40 mm plates, 0.5 mm
#: on an M16 nut (its 2 mm thread pitch still gets samples on both flanks).
SPACING_DIVISOR = 50.0
#: the part size (m) at which ``Tolerances``' lengths are meant; they scale with L.
REF_SIZE = 0.04
#: contact gap of non-coaxial contacts, x L: faces in contact coincide to well under a
#: micrometre, rounded edges that only pass by lie 10-100 um off.
CONTACT_GAP_REL = 1e-4
#: parts overlapping deeper than this, x L, interpenetrate (an error, not a contact)
OVERLAP_REL = 4e-3
#: curved faces (holes, pins, threads) are sampled this much finer than flat ones.
FINE_RATIO = 3.0
#: opposed normals: faces in contact point at each other within 30 deg.
OPPOSED_COS = math.cos(math.radians(30.0))
#: normals of one planar contact group agree within 3 deg.
PLANE_COS = math.cos(math.radians(3.0))
#: a patch counts as wrapping its axis when no angular gap exceeds 120 deg.
WRAP_GAP = math.radians(120.0)
#: radial normals: |n . axis| below sin 10 deg for 90 % of the samples.
RADIAL_SIN = math.sin(math.radians(10.0))
#: thread flanks: at least 15 % of samples tilted over sin 15 deg each way.
FLANK_SIN = math.sin(math.radians(15.0))
#: local flatness: neighbours within 3 deg; a smooth surface turns by less than 40 deg
#: between neighbouring samples, a sharp edge by more.
LOCAL_FLAT_COS = math.cos(math.radians(3.0))
SMOOTH_COS = math.cos(math.radians(40.0))
#: a planar contact is at least this many sample spacings wide: two faces that meet
#: only along an edge (bricks side by side, a corner) leave a band of touching samples
#: about 1.5 spacings wide, which is a line, not a face contact.
EDGE_WIDTH = 3.0
#: at least this many planar groups before small ones are offered to the axis fit.
FACETED_MIN = 6
#: normal bins of the fallback point contacts.
BIN_COS = math.cos(math.radians(25.0))

def broad_phase(bounds: np.ndarray, margin: float) -> list[tuple[int, int]]:
    """Pairs of boxes overlapping after inflation by ``margin`` (sort-and-sweep on x).

    Parameters
    ----------
    bounds : (N, 2, 3) float, lower/upper corners, m
    """
    lo = bounds[:, 0] - margin
    hi = bounds[:, 1] + margin
    order = np.argsort(lo[:, 0], kind="stable")
    pairs = []
    for pos, i in enumerate(order):
        # candidates whose x-interval starts before i's ends
        rest = order[pos + 1 :]
        rest = rest[lo[rest, 0] <= hi[i, 0]]
        if len(rest) == 0:
            continue
        ok = np.all((lo[rest, 1:] <= hi[i, 1:]) & (hi[rest, 1:] >= lo[i, 1:]), axis=1)
        for j in rest[ok]:
            pairs.append((int(min(i, j)), int(max(i, j))))
    return sorted(pairs)


def scaled_tolerances(tol: Tolerances, size: float, clearance: float | None = None) -> Tolerances:
    """``tol``'s lengths scaled from ``REF_SIZE`` to the assembly scale ``size`` (m).

    ``clearance`` (m, the user's) replaces the scaled radial clearance.
    """
    from dataclasses import replace

    k = size / REF_SIZE
    rc = tol.radial_clearance * k if clearance is None else clearance
    return replace(tol, distance=tol.distance * k, radial_clearance=rc, contact_area=tol.contact_area * k * k)


def _touching(A: PartSurface, B: PartSurface, gap: float) -> tuple[np.ndarray, np.ndarray]:
    """Indices of A's samples in contact with B (module step 2) and their distance to B's surface."""
    lo, hi = B.bounds[0] - gap - B.spacing, B.bounds[1] + gap + B.spacing
    cand = np.flatnonzero(np.all((A.points >= lo) & (A.points <= hi), axis=1))
    if len(cand) == 0:
        return cand, np.zeros(0)
    reach = 2.0 * max(A.spacing, B.spacing) + gap
    # most samples of A lie far from B's surface: a 3-D look-up drops them cheaply
    d3, _ = B.tree.query(A.points[cand], k=1, distance_upper_bound=reach)
    cand = cand[np.isfinite(d3)]
    if len(cand) == 0:
        return cand, np.zeros(0)
    # search in (position, normal) space with A's normal flipped, so that B's samples
    # facing A come first even next to a densely sampled wall that does not face it
    lam = B.normal_weight
    q = np.concatenate([A.points[cand], -A.normals[cand] * lam], axis=1)
    bound = math.hypot(reach, lam * 2.0 * math.sin(math.radians(15.0)))
    dist, j = B.tree6.query(q, k=3, distance_upper_bound=bound)
    keep = np.zeros(len(cand), dtype=bool)
    best = np.full(len(cand), np.inf)
    for col in range(j.shape[1]):
        jj = j[:, col]
        valid = np.isfinite(dist[:, col])
        if not valid.any():
            continue
        jv = np.where(valid, jj, 0)
        nb = B.normals[jv]
        opposed = np.einsum("ij,ij->i", A.normals[cand], nb) <= -OPPOSED_COS
        diff = A.points[cand] - B.points[jv]
        normal_part = np.einsum("ij,ij->i", diff, nb)
        tangential = np.linalg.norm(diff - normal_part[:, None] * nb, axis=1)
        # the tangent plane of B's sample stands for B's surface only near that sample
        near = tangential <= 1.5 * np.maximum(A.local[cand], B.local[jv])
        ok = valid & opposed & near & (np.abs(normal_part) <= gap)
        keep |= ok
        best = np.where(ok, np.minimum(best, np.abs(normal_part)), best)
    return cand[keep], best[keep]


def _locally_curved(A: PartSurface, idx: np.ndarray) -> np.ndarray:
    """(len(idx),) bool: samples whose neighbours on the same smooth surface turn.

    A sample is on a curved surface when a neighbour within 3 (coarse) spacings has a normal
    between 3 and 40 deg off its own (a cylinder of radius r turns 3 s / r rad over
    that distance); neighbours across a sharp edge (> 40 deg) do not count, so a flat
    face stays flat right up to its edges.
    """
    out = np.zeros(len(idx), dtype=bool)
    # a sample whose face meets no neighbour at a small angle lies on a flat face
    ask = np.flatnonzero(A.on_curved[idx])
    if len(ask) == 0:
        return out
    sub = idx[ask]
    k = min(8, len(A.points))
    dist, j = A.tree.query(A.points[sub], k=k, distance_upper_bound=3.0 * A.spacing)
    valid = np.isfinite(dist)
    jj = np.where(valid, j, 0)
    cos = np.einsum("ij,ikj->ik", A.normals[sub], A.normals[jj])
    turn = valid & (cos < LOCAL_FLAT_COS) & (cos > SMOOTH_COS)
    out[ask] = turn.any(axis=1)
    return out


def _width(points: np.ndarray, normals: np.ndarray) -> float:
    """Narrowest in-plane width of a planar patch, m (sqrt(12) x the smaller in-plane std)."""
    if len(points) < 3:
        return 0.0
    n = normals.mean(axis=0)
    n /= np.linalg.norm(n)
    q = points - points.mean(axis=0)
    q = q - np.outer(q @ n, n)
    lam = np.linalg.eigvalsh(q.T @ q / len(q))
    return float(np.sqrt(12.0 * max(lam[1], 0.0)))


def _greedy_bins(normals: np.ndarray, cos_t: float) -> np.ndarray:
    """Label samples by greedy normal clustering (first unlabelled sample seeds a bin)."""
    labels = np.full(len(normals), -1, dtype=np.int64)
    k = 0
    while True:
        free = np.flatnonzero(labels < 0)
        if len(free) == 0:
            return labels
        seed = normals[free[0]]
        hit = free[normals[free] @ seed >= cos_t]
        labels[hit] = k
        k += 1


def _patches(points: np.ndarray, radius: float) -> np.ndarray:
    """Labels of spatially connected groups: points closer than ``radius`` belong
    together (a radius graph from a KD-tree: the same groups in any pose)."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components
    from scipy.spatial import cKDTree

    n = len(points)
    pairs = cKDTree(points).query_pairs(radius, output_type="ndarray")
    g = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(n, n))
    return connected_components(g, directed=False)[1]


def _plane_normal(points: np.ndarray, normals: np.ndarray) -> np.ndarray:
    """Normal of the plane fitted to a planar group (least squares over its points),
    signed like the mean sample normal; the mean normal when the points are too few or
    do not span a plane."""
    mean = unit(normals.mean(axis=0))
    if len(points) < 6:
        return mean
    q = points - points.mean(axis=0)
    lam, vec = np.linalg.eigh(q.T @ q)
    if lam[1] <= 1e-6 * max(lam[2], 1e-300):
        return mean  # a line of points: the plane is not determined
    n = vec[:, 0]
    return n if float(n @ mean) >= 0 else -n


def _r(v) -> list[float]:
    return [round(float(x), 9) + 0.0 for x in v]


def pair_features(
    A: PartSurface, B: PartSurface, tol: Tolerances = DEFAULT, contact_gap: float | None = None
) -> list[dict]:
    """Features of the connection (a = A, b = B), as dicts of the ``Feature`` model.

    ``tol`` is already scaled to the assembly (:func:`scaled_tolerances`); ``contact_gap``
    (m, default ``CONTACT_GAP_REL`` x ``REF_SIZE`` scaled like ``tol``) bounds every
    contact but a coaxial one.
    """
    if contact_gap is None:
        contact_gap = CONTACT_GAP_REL * REF_SIZE * tol.distance / DEFAULT.distance
    gap = tol.radial_clearance + 2 * tol.distance
    idx, dist = _touching(A, B, gap)
    feats: list[dict] = []
    if len(idx) == 0:
        return feats
    # only a coaxial fit may bridge the radial clearance (module step 2)
    close = dist <= contact_gap
    def enough(sel: np.ndarray) -> bool:
        return len(sel) >= 3 and float(A.area[sel].sum()) >= tol.contact_area

    def face_like(sel: np.ndarray) -> bool:
        return _width(A.points[sel], A.normals[sel]) >= EDGE_WIDTH * float(np.median(A.local[sel]))

    bent = A.on_curved[idx] if A.exact_curved else _locally_curved(A, idx)
    flat, curved = idx[~bent & close], idx[bent]
    apart = idx[~bent & ~close]  # flat but across a clearance: only an axis fit may use it
    near_ok = np.zeros(len(A.points), dtype=bool)
    near_ok[idx[close]] = True
    labels = _greedy_bins(A.normals[flat], PLANE_COS)
    clusters = [flat[labels == k] for k in range(labels.max() + 1 if len(flat) else 0)]
    good = [enough(c) and face_like(c) for c in clusters]
    small = [c for c, g in zip(clusters, good) if not g]
    clusters = [c for c, g in zip(clusters, good) if g]
    # Faceted surfaces of revolution (a thread cut into flat triangles) look like many
    # small planes around an axis: offer the small ones to the axis fit as well.
    biggest = max((len(c) for c in clusters), default=0)
    facet_like = [k for k, c in enumerate(clusters) if len(clusters) >= FACETED_MIN and len(c) < 0.25 * biggest]
    pool = np.concatenate([curved, apart, *small, *[clusters[k] for k in facet_like]]).astype(np.int64)
    consumed: set[int] = set()
    if enough(pool):
        owner = np.full(len(A.points), -1, dtype=np.int64)
        for c in [*small, apart]:
            owner[c] = -2  # flat but tiny or a mere edge band: never a contact on its own
        for k in facet_like:
            owner[clusters[k]] = k
        comp = _patches(A.points[pool], 3.0 * A.spacing)
        for k in np.unique(comp):
            sel = pool[comp == k]
            if not enough(sel):
                continue
            got = _axis_feature(A, B, sel, tol)
            if got is not None:
                feats.append(got)
                consumed |= {int(o) for o in np.unique(owner[sel]) if o >= 0}
                continue
            rest = sel[(owner[sel] == -1) & near_ok[sel]]
            if enough(rest):
                feats += _point_features(A, rest, tol)
    for k, sel in enumerate(clusters):
        if k in consumed:
            continue
        n = _plane_normal(A.points[sel], A.normals[sel])
        area = float(A.area[sel].sum())
        o = A.points[sel].mean(axis=0)
        feats.append({"ssr": "congruent", "fg": "plane", "origin": _r(o), "axis": _r(-n), "extent": math.sqrt(area)})
    return feats


def _axis_feature(A: PartSurface, B: PartSurface, sel: np.ndarray, tol: Tolerances) -> dict | None:
    """A concentric / screwed feature when the patch wraps a rotation axis (module step 4)."""
    pts, nrm = A.points[sel], A.normals[sel]
    fit = fit_rotation_axis(pts, nrm)
    if fit is None:
        return None
    fit_tol = max(0.05 * fit.radius, 5 * tol.radial_clearance)
    if fit.residual > fit_tol or fit.max_gap >= WRAP_GAP or fit.radius < 2.0 * float(np.median(A.local[sel])):
        return None  # no axis, not wrapped round it, or a fillet too small to hold anything
    if np.percentile(np.abs(fit.axial), 90) <= RADIAL_SIN:
        fit = refine_cylinder(pts, nrm, fit)
    axis = oriented_axis(fit.axis, A.centre - B.centre)
    t = nrm @ axis
    along = (pts - fit.point) @ axis
    origin = fit.point + axis * float(np.median(along))
    extent = float(np.ptp(along))
    base = {"origin": _r(origin), "radius": round(fit.radius, 9), "extent": round(extent, 9)}
    if np.percentile(np.abs(t), 90) <= RADIAL_SIN:
        fg = "line" if extent >= fit.radius else "circle"
        return {"ssr": "concentric", "fg": fg, "axis": _r(axis), **base}
    if np.mean(t > FLANK_SIN) >= 0.15 and np.mean(t < -FLANK_SIN) >= 0.15:
        return {"ssr": "screwed", "fg": "line", "axis": _r(axis), **base}
    s = 1.0 if float(np.mean(t)) > 0 else -1.0
    return {"ssr": "concentric", "fg": "circle", "axis": _r(-s * axis), "blind": True, **base}


def _point_features(A: PartSurface, sel: np.ndarray, tol: Tolerances) -> list[dict]:
    """Fallback for curved patches without an axis: a congruent point per normal bin."""
    pts, nrm = A.points[sel], A.normals[sel]
    out = []
    labels = _greedy_bins(nrm, BIN_COS)
    for k in range(labels.max() + 1):
        m = labels == k
        if m.sum() < 3 or float(A.area[sel][m].sum()) < tol.contact_area:
            continue
        n = unit(nrm[m].mean(axis=0))
        out.append({"ssr": "congruent", "fg": "point", "origin": _r(pts[m].mean(axis=0)), "axis": _r(-n)})
    return out


#: samples per part tested for containment in the other (overlap_depth)
OVERLAP_PROBES = 96


def overlap_depth(A: PartSurface, mesh_b, B: PartSurface, mesh_a) -> tuple[float, np.ndarray]:
    """How deep the surfaces of two closed parts reach into each other, m, and where.

    Up to ``OVERLAP_PROBES`` samples of either part inside the other's box (evenly
    spread over the sample order, which is random) are tested for containment in the
    other's mesh (watertight ones only) and the inside ones measured exactly to its
    surface.
    """
    import trimesh

    best, at = 0.0, np.zeros(3)
    for S, other in ((A, mesh_b), (B, mesh_a)):
        if not other.is_watertight:
            continue
        lo, hi = other.bounds
        cand = np.flatnonzero(np.all((S.points >= lo) & (S.points <= hi), axis=1))
        if len(cand) == 0:
            continue
        if len(cand) > OVERLAP_PROBES:
            cand = cand[np.linspace(0, len(cand) - 1, OVERLAP_PROBES).astype(np.int64)]
        pts = S.points[cand]
        inside = other.contains(pts)
        if not inside.any():
            continue
        _, dist, _ = trimesh.proximity.closest_point(other, pts[inside])
        k = int(np.argmax(dist))
        if dist[k] > best:
            best, at = float(dist[k]), pts[inside][k]
    return best, at


def moved_surface(s: PartSurface, mat: np.ndarray) -> PartSurface:
    """``s`` moved by the rigid (4, 4) ``mat`` (a prototype's samples placed as an instance)."""
    R, t = mat[:3, :3], mat[:3, 3]
    pts = s.points @ R.T + t
    corners = np.array(np.meshgrid(*s.bounds.T)).T.reshape(-1, 3) @ R.T + t
    return PartSurface(points=pts, normals=s.normals @ R.T, area=s.area, local=s.local, on_curved=s.on_curved,
                       spacing=s.spacing, bounds=np.array([corners.min(axis=0), corners.max(axis=0)]),
                       centre=R @ s.centre + t, exact_curved=s.exact_curved)


def _pair_key(prototypes, a: str, b: str, scale: float):
    """Key of a pair of prototype instances: both prototypes and b's placement relative
    to a's, rounded (1e-6 of the scale, 1e-9 rad); None unless both are prototypes."""
    if not prototypes or a not in prototypes or b not in prototypes:
        return None
    rel = np.linalg.inv(prototypes[a][1]) @ prototypes[b][1]
    return (prototypes[a][0], prototypes[b][0], tuple(np.round(rel[:3, :3], 9).ravel()),
            tuple(np.round(rel[:3, 3] / scale, 6)))


def _feature_moved(feats: list[dict], mat: np.ndarray) -> list[dict]:
    """Copies of feature dicts moved by the rigid ``mat`` (origins and axes)."""
    R, t = mat[:3, :3], mat[:3, 3]
    out = []
    for f in feats:
        g = dict(f)
        g["origin"] = _r(R @ np.asarray(f["origin"]) + t)
        g["axis"] = _r(R @ np.asarray(f["axis"]))
        out.append(g)
    return out


def _snap_fasteners(fasteners: dict, connections: list[dict]) -> None:
    """A fastener's axis taken from its screwed feature (fitted on the thread's contact,
    merged with the model's directions) rather than from the whole part's fit."""
    for cid, (thread, _a, _c) in list(fasteners.items()):
        for con in connections:
            if cid in (con["a"], con["b"]):
                for f in con["features"]:
                    if f["ssr"] == "screwed":
                        e = np.asarray(f["axis"], dtype=float)
                        fasteners[cid] = (thread, e / np.linalg.norm(e), np.asarray(f["origin"], dtype=float))


def assembly_scale(meshes: dict) -> float:
    """The assembly's scale L, m: the median of the parts' largest principal extents."""
    if not meshes:
        return REF_SIZE
    return float(np.median([part_size(m)[0] for m in meshes.values()]))


def extract_assembly(
    meshes: dict,
    *,
    name: str = "assembly",
    unit_to_m: float = 1.0,
    mesh_paths: dict | None = None,
    tol: Tolerances = DEFAULT,
    clearance: float | None = None,
    spacing: float | None = None,
    rng: np.random.Generator,
    types: dict | None = None,
    prototypes: dict | None = None,
    threads: dict | None = None,
    check_overlap: bool = False,
    where: str = "assembly",
    fine_ratio: float = None,
) -> AssemblyData:
    """Derive the relational model from part meshes in assembled pose (module notes).

    Parameters
    ----------
    meshes : id -> trimesh.Trimesh, m, assembly frame
    unit_to_m : recorded in the model (the meshes are already scaled)
    mesh_paths : id -> path written as the component's ``mesh`` (relative to the model)
    tol : tolerances meant for parts of ``REF_SIZE``; scaled to the assembly (step 0)
    clearance : radial clearance accepted between coaxial surfaces, m (default: scaled)
    spacing : sample spacing, m (default: 1/``SPACING_DIVISOR`` of the median part size)
    rng : generator of the surface samples, from the request's seed (required: the same
        seed gives the same model)
    types : id -> component type (default: from the id, ``screws.part_type``)
    prototypes : id -> ``(key, matrix, sampler)`` for parts placed several times (a STEP
        assembly): ``sampler(spacing, rng, fine)`` returns the part's ``PartSurface`` in
        its own frame, drawn once per ``key`` and moved by the (4, 4) ``matrix``; a pair
        of instances in the same relative placement as one already analysed reuses its
        features (identical instances cost almost nothing)
    threads : id -> thread designation (``M6``), written on the part's screwed features
    fine_ratio : curved faces sampled this much finer (default ``FINE_RATIO``; exact
        B-rep normals need less)
    check_overlap : stop (InputError naming ``where``, the pair and the depth) when two
        closed parts interpenetrate deeper than ``OVERLAP_REL`` x L (:func:`overlap_depth`)
    """
    ids = sorted(meshes)
    bounds = np.array([np.asarray(meshes[i].bounds, dtype=float) for i in ids]).reshape(-1, 2, 3)
    sizes = {i: part_size(meshes[i]) for i in ids}
    scale = float(np.median([sizes[i][0] for i in ids])) if ids else REF_SIZE  # = assembly_scale
    tol = scaled_tolerances(tol, scale, clearance)
    if spacing is None:
        spacing = scale / SPACING_DIVISOR
    fine = spacing / (FINE_RATIO if fine_ratio is None else fine_ratio)
    gap = tol.radial_clearance + 2 * tol.distance
    pairs = broad_phase(bounds, gap)
    surf = {}
    used = sorted({i for p in pairs for i in p})
    protos: dict = {}
    for i in used:
        cid = ids[i]
        if prototypes and cid in prototypes:
            key, mat, sampler = prototypes[cid]
            if key not in protos:
                protos[key] = sampler(spacing, rng, fine)
            surf[cid] = moved_surface(protos[key], mat)
        else:
            surf[cid] = sample_part(meshes[cid], spacing, rng, fine=fine)
    # the smaller part of a pair is ``a``: volume of the principal box (pose-invariant)
    vol = {i: float(np.prod(np.maximum(sizes[i], 1e-12 * scale))) for i in ids}
    # fasteners by their geometry (a designation in the name gives the thread), else by
    # the words of the name (screw, bolt, nut), as the hand-made samples have them
    fasteners: dict = {}
    geo_types: dict = {}
    if types is None:
        from maintplan_cli.relgraph.screws import fastener_from_samples

        threads = dict(threads or {})
        for cid in surf:
            kind, thread, axis = fastener_from_samples(surf[cid], cid, meshes[cid].vertices)
            if kind != "part":
                geo_types[cid] = kind
                threads.setdefault(cid, thread)
                if kind == "screw" and axis is not None:
                    fasteners[cid] = (thread, *axis)
    components = [{"id": i, "type": (types or geo_types).get(i) or part_type(i)} for i in ids]
    for c in components:
        if mesh_paths and c["id"] in mesh_paths:
            c["mesh"] = mesh_paths[c["id"]]
    connections = []
    memo: dict = {}
    for i, j in pairs:
        a, b = ids[i], ids[j]
        if (round(vol[b] / scale**3, 9), b) < (round(vol[a] / scale**3, 9), a):
            a, b = b, a
        key = _pair_key(prototypes, a, b, scale)
        if check_overlap and (key is None or key not in memo):
            depth, at = overlap_depth(surf[a], meshes[b], surf[b], meshes[a])
            if depth > OVERLAP_REL * scale:
                from maintplan_cli.errors import InputError

                raise InputError(
                    f"{where}: parts {a} and {b} interpenetrate by {depth * 1e3:.3g} mm (near "
                    f"[{', '.join(f'{x:.4g}' for x in at)}] m); fix the CAD so that they touch without overlapping"
                )
        if key is not None and key in memo:
            feats = _feature_moved(memo[key], prototypes[a][1])
        else:
            feats = pair_features(surf[a], surf[b], tol, contact_gap=CONTACT_GAP_REL * scale)
            if key is not None:
                memo[key] = _feature_moved(feats, np.linalg.inv(prototypes[a][1]))
        if feats:
            connections.append({"a": a, "b": b, "features": feats})
    merge_directions(connections)
    merge_axes(connections, dist=tol.radial_clearance * 2.5)
    mark_screwed(components, connections, meshes)
    if fasteners:
        from maintplan_cli.relgraph.screws import clearance_fits

        _snap_fasteners(fasteners, connections)
        clearance_fits(connections, surf, fasteners, [(ids[i], ids[j]) for i, j in pairs], tol.contact_area)
    for con in connections:
        for f in con["features"]:
            if f["ssr"] == "screwed" and threads:
                t = threads.get(con["a"]) or threads.get(con["b"])
                if t:
                    f["thread"] = t
    return AssemblyData.model_validate(
        {"name": name, "unit_to_m": unit_to_m, "components": components, "connections": connections}
    )
