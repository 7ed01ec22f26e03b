"""Conservative voxelisation of CAD meshes: every voxel the surface passes through or the solid fills.

Rule (issue 7: "a voxel touched by a surface or inside a solid is occupied"):

* closed (watertight) meshes: a voxel is occupied iff its open interior meets the solid,
  i.e. the surface crosses it (triangle/box separating-axis test, Akenine-Moeller 2001)
  or it lies inside. A box whose faces lie on voxel boundaries occupies exactly the voxels
  it covers, no layer more.
* open meshes (sheets, no inside): a voxel is occupied iff its closed box touches the
  surface, so a zero-thickness sheet on a voxel boundary still blocks both neighbours.

Inside is found without point-in-mesh tests for most voxels: the touching shell of a closed
mesh separates inside from outside, so a flood fill from the bounding box border finds the
outside; only shell voxels that merely touch the surface are tested with ray parity
(``trimesh``'s ``contains``).
"""

from __future__ import annotations

import numpy as np

# pairs (triangle, voxel) tested per chunk: ~100 bytes each keeps a chunk near 100 MB
_CHUNK = 1_000_000
# touching tolerance, as a fraction of the voxel edge: faces closer than this to a voxel
# boundary count as lying on it (CAD coordinates like 0.15 are not exact in binary)
_EPS = 1e-6
# triangles longer than this many voxels are subdivided before the test
_MAX_SPAN = 16


def _separation(v0, v1, v2, h: float) -> np.ndarray:
    """(n,) lower bound of the distance between triangles and cubes of half-edge ``h`` centred at 0.

    Positive: separated by at least that much along one of the 13 SAT axes; <= 0: overlapping.
    """
    n = v0.shape[0]
    best = np.full(n, -np.inf)
    # 3 box face normals
    for a in range(3):
        lo = np.minimum(np.minimum(v0[:, a], v1[:, a]), v2[:, a])
        hi = np.maximum(np.maximum(v0[:, a], v1[:, a]), v2[:, a])
        best = np.maximum(best, np.maximum(lo - h, -h - hi))
    edges = (v1 - v0, v2 - v1, v0 - v2)
    # triangle normal
    nrm = np.cross(edges[0], edges[1])
    ln = np.linalg.norm(nrm, axis=1)
    ok = ln > 1e-300
    r = h * np.abs(nrm).sum(axis=1)
    s = np.einsum("ij,ij->i", nrm, v0)
    sep = np.where(ok, (np.abs(s) - r) / np.where(ok, ln, 1.0), -np.inf)
    best = np.maximum(best, sep)
    # 9 edge x axis cross products
    for e in edges:
        for a in range(3):
            ax = np.zeros_like(e)
            b, c = (a + 1) % 3, (a + 2) % 3
            ax[:, b] = -e[:, c]  # unit_a x e
            ax[:, c] = e[:, b]
            la = np.linalg.norm(ax, axis=1)
            ok = la > 1e-12 * (np.linalg.norm(e, axis=1) + 1e-300)
            p0 = np.einsum("ij,ij->i", ax, v0)
            p1 = np.einsum("ij,ij->i", ax, v1)
            p2 = np.einsum("ij,ij->i", ax, v2)
            r = h * np.abs(ax).sum(axis=1)
            lo = np.minimum(np.minimum(p0, p1), p2)
            hi = np.maximum(np.maximum(p0, p1), p2)
            sep = np.maximum(lo - r, -r - hi) / np.where(ok, la, 1.0)
            best = np.maximum(best, np.where(ok, sep, -np.inf))
    return best


def surface_voxels(triangles: np.ndarray, origin, resolution: float, shape) -> tuple[np.ndarray, np.ndarray]:
    """Voxels the surface crosses (strict) and touches (inclusive).

    Parameters
    ----------
    triangles : (t, 3, 3) float, world, m
    origin : (3,) float, m;  resolution : float, m;  shape : (nx, ny, nz)

    Returns
    -------
    strict, touch : (nx, ny, nz) bool
    """
    shape = tuple(int(s) for s in shape)
    strict = np.zeros(shape, dtype=bool)
    touch = np.zeros(shape, dtype=bool)
    if len(triangles) == 0:
        return strict, touch
    org = np.asarray(origin, float)
    tri = (np.asarray(triangles, float) - org) / resolution  # voxel units: voxel [i] spans [i, i+1)
    eps = _EPS
    lo = np.floor(tri.min(axis=1) - eps).astype(np.int64)
    hi = np.floor(tri.max(axis=1) + eps).astype(np.int64)
    lo = np.maximum(lo, 0)
    hi = np.minimum(hi, np.asarray(shape) - 1)
    ext = hi - lo + 1
    keep = np.all(ext > 0, axis=1)
    tri, lo, ext = tri[keep], lo[keep], ext[keep]
    counts = np.prod(ext, axis=1)
    # chunk the triangles so that each chunk expands to about _CHUNK pairs
    ends = np.searchsorted(np.cumsum(counts), np.arange(_CHUNK, counts.sum() + _CHUNK, _CHUNK))
    start = 0
    for stop in np.unique(np.minimum(ends + 1, len(tri))):
        if stop <= start:
            continue
        sl = slice(start, stop)
        c = counts[sl]
        t_id = np.repeat(np.arange(start, stop), c)
        local = np.arange(c.sum()) - np.repeat(np.cumsum(c) - c, c)
        e = ext[t_id]
        k = local % e[:, 2]
        j = (local // e[:, 2]) % e[:, 1]
        i = local // (e[:, 2] * e[:, 1])
        vox = lo[t_id] + np.stack([i, j, k], axis=1)
        centre = vox + 0.5
        sep = _separation(tri[t_id, 0] - centre, tri[t_id, 1] - centre, tri[t_id, 2] - centre, 0.5)
        s_hit = sep < -eps
        t_hit = sep <= eps
        strict[vox[s_hit, 0], vox[s_hit, 1], vox[s_hit, 2]] = True
        touch[vox[t_hit, 0], vox[t_hit, 1], vox[t_hit, 2]] = True
        start = stop
    return strict, touch


def voxelize_mesh(mesh, origin, resolution: float, shape) -> np.ndarray:
    """(nx, ny, nz) bool: the voxels a trimesh mesh (world frame, m) occupies, by the rule above."""
    from scipy import ndimage

    shape = tuple(int(s) for s in shape)
    tris = np.asarray(mesh.triangles, dtype=float)
    span = (tris.max(axis=1) - tris.min(axis=1)).max(axis=1) if len(tris) else np.zeros(0)
    if np.any(span > _MAX_SPAN * resolution):
        # a big slanted triangle's bounding box holds many voxels it misses: split it first
        from trimesh.remesh import subdivide_to_size

        v, f = subdivide_to_size(mesh.vertices, mesh.faces, max_edge=_MAX_SPAN * resolution, max_iter=20)
        tris = np.asarray(v, float)[f]
    strict, touch = surface_voxels(tris, origin, resolution, shape)
    if not mesh.is_watertight or not touch.any():
        return touch
    # work inside the touching shell's bounding box, padded by one voxel of outside
    idx = np.argwhere(touch)
    a = np.maximum(idx.min(axis=0) - 1, 0)
    b = np.minimum(idx.max(axis=0) + 2, shape)
    sub = touch[a[0]:b[0], a[1]:b[1], a[2]:b[2]]
    pad = np.pad(sub, 1, constant_values=False)
    labels, _ = ndimage.label(~pad)  # 6-connected free space
    border = np.unique(np.concatenate([labels[0].ravel(), labels[-1].ravel(), labels[:, 0].ravel(),
                                       labels[:, -1].ravel(), labels[:, :, 0].ravel(), labels[:, :, -1].ravel()]))
    border = border[border > 0]
    inside = (~pad) & ~np.isin(labels, border)
    inside = inside[1:-1, 1:-1, 1:-1]
    occ = strict.copy()
    occ[a[0]:b[0], a[1]:b[1], a[2]:b[2]] |= inside
    # shell voxels that only touch the surface are entirely inside or outside: ray parity
    amb = np.argwhere(touch & ~strict)
    if len(amb):
        centres = np.asarray(origin, float) + (amb + 0.5) * resolution
        ins = mesh.contains(centres)
        occ[amb[ins, 0], amb[ins, 1], amb[ins, 2]] = True
    return occ
