"""Compiled 3D DDA ray-cast fusion of one scan into a dense log-odds grid (OctoMap's update).

Kept in its own module so a faster implementation can replace it. The traversal is
OctoMap's ``computeRayKeys`` (Amanatides & Woo DDA) with its float/double mix, so the
voxel states agree with OctoMap's ``insertPointCloud`` for the same points.
"""

from __future__ import annotations

import numpy as np
from numba import njit

_BIG = 1.7976931348623157e308  # std::numeric_limits<double>::max(), OctoMap's "never" for tMax


@njit(cache=True, nogil=True)
def integrate_scan(log_odds, known, mark, touched, points, sensor, inv_res, res, k0, max_range,
                   hit, miss, lo_clamp, hi_clamp):  # pragma: no cover - compiled
    """Fuse one scan; every voxel is updated at most once (occupied wins over free).

    Parameters
    ----------
    log_odds : (nx, ny, nz) float32, updated in place
    known : (nx, ny, nz) bool, set where updated
    mark : (nx, ny, nz) uint8, all zero on entry and on exit (scratch)
    touched : (nx * ny * nz,) int32 or int64, scratch for the flat indices of updated voxels
        (each voxel enters at most once per scan, so the grid size always suffices; its
        pages are only touched as far as it is filled)
    points : (n, 3) float32, finite end points in the ray frame (world, or world - origin)
    sensor : (3,) float32, ray origin in the same frame
    inv_res, res : float64, 1 / voxel edge and voxel edge, m
    k0 : (3,) int64, integer key of grid voxel [0, 0, 0] (key = floor(inv_res * coordinate))
    max_range : float64, rays longer than this clear up to it and mark no hit; < 0 = unlimited
    hit, miss, lo_clamp, hi_clamp : float32 log-odds of p_hit, p_miss and the clamping bounds

    Returns
    -------
    (n_occupied, n_free) : voxels updated as hit and as miss

    Notes
    -----
    Pass 1 marks the end-point voxels (in-range points only) occupied; pass 2 walks each
    ray from the sensor voxel to, but excluding, the end voxel and marks unmarked voxels
    free; pass 3 applies ``L <- clamp(L + hit|miss)`` once per marked voxel and clears
    the marks. Voxels outside the grid are traversed but not stored.
    """
    nx, ny, nz = log_odds.shape
    nt = 0
    sx = np.float32(sensor[0])
    sy = np.float32(sensor[1])
    sz = np.float32(sensor[2])
    ok0 = np.int64(np.floor(inv_res * np.float64(sx)))
    ok1 = np.int64(np.floor(inv_res * np.float64(sy)))
    ok2 = np.int64(np.floor(inv_res * np.float64(sz)))
    n = points.shape[0]
    ends = np.empty((n, 3), np.float32)
    # ---- pass 1: end points
    for p in range(n):
        dx = np.float32(points[p, 0] - sx)
        dy = np.float32(points[p, 1] - sy)
        dz = np.float32(points[p, 2] - sz)
        nsq = np.float64(np.float32(np.float32(dx * dx + dy * dy) + dz * dz))
        dist = np.sqrt(nsq)
        if max_range < 0.0 or dist <= max_range:
            ends[p, 0] = points[p, 0]
            ends[p, 1] = points[p, 1]
            ends[p, 2] = points[p, 2]
            i = np.int64(np.floor(inv_res * np.float64(points[p, 0]))) - k0[0]
            j = np.int64(np.floor(inv_res * np.float64(points[p, 1]))) - k0[1]
            k = np.int64(np.floor(inv_res * np.float64(points[p, 2]))) - k0[2]
            if 0 <= i < nx and 0 <= j < ny and 0 <= k < nz and mark[i, j, k] == 0:
                mark[i, j, k] = 2
                touched[nt] = (i * ny + j) * nz + k
                nt += 1
        else:
            # normalized(): divide by (float) norm, then scale by (float) max_range
            inv = np.float32(dist)
            mr = np.float32(max_range)
            ends[p, 0] = np.float32(sx + np.float32(np.float32(dx / inv) * mr))
            ends[p, 1] = np.float32(sy + np.float32(np.float32(dy / inv) * mr))
            ends[p, 2] = np.float32(sz + np.float32(np.float32(dz / inv) * mr))
    # ---- pass 2: free voxels along each ray (computeRayKeys)
    st = np.zeros(3, np.int64)
    tmax = np.empty(3, np.float64)
    tdel = np.empty(3, np.float64)
    dv = np.empty(3, np.float32)
    okey = np.array([ok0, ok1, ok2], np.int64)
    ov = np.array([sx, sy, sz], np.float32)
    for p in range(n):
        e0 = ends[p, 0]
        e1 = ends[p, 1]
        e2 = ends[p, 2]
        ek0 = np.int64(np.floor(inv_res * np.float64(e0)))
        ek1 = np.int64(np.floor(inv_res * np.float64(e1)))
        ek2 = np.int64(np.floor(inv_res * np.float64(e2)))
        if ek0 == ok0 and ek1 == ok1 and ek2 == ok2:
            continue
        d0 = np.float32(e0 - sx)
        d1 = np.float32(e1 - sy)
        d2 = np.float32(e2 - sz)
        length = np.float32(np.sqrt(np.float64(np.float32(np.float32(d0 * d0 + d1 * d1) + d2 * d2))))
        dv[0] = np.float32(d0 / length)
        dv[1] = np.float32(d1 / length)
        dv[2] = np.float32(d2 / length)
        for a in range(3):
            da = dv[a]
            if da > 0.0:
                st[a] = 1
            elif da < 0.0:
                st[a] = -1
            else:
                st[a] = 0
            if st[a] != 0:
                border = (np.float64(okey[a]) + 0.5) * res
                border += np.float64(np.float32(st[a] * res * 0.5))
                tmax[a] = (border - np.float64(ov[a])) / np.float64(da)
                tdel[a] = res / np.float64(abs(da))
            else:
                tmax[a] = _BIG
                tdel[a] = _BIG
        c0 = ok0
        c1 = ok1
        c2 = ok2
        s0 = st[0]
        s1 = st[1]
        s2 = st[2]
        t0 = tmax[0]
        t1 = tmax[1]
        t2 = tmax[2]
        q0 = tdel[0]
        q1 = tdel[1]
        q2 = tdel[2]
        flen = np.float64(length)
        # the sensor voxel itself is free
        i = c0 - k0[0]
        j = c1 - k0[1]
        k = c2 - k0[2]
        while True:
            if 0 <= i < nx and 0 <= j < ny and 0 <= k < nz and mark[i, j, k] == 0:
                mark[i, j, k] = 1
                touched[nt] = (i * ny + j) * nz + k
                nt += 1
            if t0 < t1:
                if t0 < t2:
                    c0 += s0
                    i += s0
                    t0 += q0
                else:
                    c2 += s2
                    k += s2
                    t2 += q2
            else:
                if t1 < t2:
                    c1 += s1
                    j += s1
                    t1 += q1
                else:
                    c2 += s2
                    k += s2
                    t2 += q2
            if c0 == ek0 and c1 == ek1 and c2 == ek2:
                break
            if min(min(t0, t1), t2) > flen:
                break
    # ---- pass 3: one update per voxel
    lo = log_odds.reshape(-1)
    kn = known.reshape(-1)
    mk = mark.reshape(-1)
    n_occ = 0
    for t in range(nt):
        f = touched[t]
        v = lo[f]
        if mk[f] == 2:
            v = np.float32(v + hit)
            n_occ += 1
        else:
            v = np.float32(v + miss)
        if v < lo_clamp:
            v = lo_clamp
        elif v > hi_clamp:
            v = hi_clamp
        lo[f] = v
        kn[f] = True
        mk[f] = 0
    return n_occ, nt - n_occ
