"""Compiled validity of a robot's spheres against exact obstacles: boxes, cylinders, spheres, triangles.

Obstacles reach the kernels as the *obstacle* tuple ``Ob`` built by
:func:`maintplan_cli.robots.obstacles.Obstacles.pack`::

    0 rows  (o, 22) per primitive: [kind, Rt (9, world -> local rotation, row-major), centre (3),
                    size (3), aabb lo (3), aabb hi (3)]; kind 0 box (half extents), 1 cylinder
                    (radius, half length, axis local z), 2 sphere (radius)
    1 tri   (t, 3, 3) mesh triangles, world frame (the surface: a sphere collides with a mesh
                    when it meets a triangle, as FCL's mesh tests)
    2 node  (b, 8)  a bounding-volume hierarchy of the triangles: [aabb lo (3), aabb hi (3),
                    first, count]; count > 0 a leaf of tri[first:first + count], else children
                    first and first + 1
    3 info  (4,)    [margin m, use the voxel map (1/0), -, -]
    4 gidx  (m,)    the robot's spheres grouped by link (indices, link by link)     } appended by
    5 gstart (L+1,) group g holds gidx[gstart[g]:gstart[g + 1]]                     } ObstacleChecker
    6 gpair (q, 2)  link pairs with self-collision sphere pairs                      } (robot_groups):
    7 gpst  (q+1,)  their sphere pairs are spairs[gpst[i]:gpst[i + 1]]              } a two-level
    8 spairs (p, 2) the self-collision sphere pairs, ordered by link pair           } hierarchy
    9 gbox  (L, 6)  scratch: each group's bounding box this state
    10 zero (m,)    zeros (no motion: a state's own check)

Every function takes sphere centres ``C`` (m, 3) (from :func:`kernels_robot.sphere_centres`)
and radii; distances are exact Euclidean (signed: negative inside a primitive), so a state is
free iff every sphere's distance exceeds its radius plus the margin, and the clearance bounds
how far a sphere may move with the state certainly free (the motion checks' certificate).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from maintplan_cli.robots.kernels_robot import edge_valid, fk_frames, sphere_centres, valid_arm

BOX, CYLINDER, SPHERE = 0, 1, 2


@njit(cache=True, inline="always")
def prim_sd(rows, o, x, y, z):
    """Signed distance (m) from point (x, y, z) to primitive row o (negative inside)."""
    dx, dy, dz = x - rows[o, 10], y - rows[o, 11], z - rows[o, 12]
    kind = rows[o, 0]
    if kind == 2.0:
        return np.sqrt(dx * dx + dy * dy + dz * dz) - rows[o, 13]
    lx = rows[o, 1] * dx + rows[o, 2] * dy + rows[o, 3] * dz
    ly = rows[o, 4] * dx + rows[o, 5] * dy + rows[o, 6] * dz
    lz = rows[o, 7] * dx + rows[o, 8] * dy + rows[o, 9] * dz
    if kind == 0.0:
        qx, qy, qz = abs(lx) - rows[o, 13], abs(ly) - rows[o, 14], abs(lz) - rows[o, 15]
        ox, oy, oz = max(qx, 0.0), max(qy, 0.0), max(qz, 0.0)
        return np.sqrt(ox * ox + oy * oy + oz * oz) + min(max(qx, max(qy, qz)), 0.0)
    qr = np.sqrt(lx * lx + ly * ly) - rows[o, 13]
    qa = abs(lz) - rows[o, 14]
    orr, oa = max(qr, 0.0), max(qa, 0.0)
    return np.sqrt(orr * orr + oa * oa) + min(max(qr, qa), 0.0)


@njit(cache=True, inline="always")
def _aabb_gap(lo0, lo1, lo2, hi0, hi1, hi2, x, y, z):
    """Distance from a point to an axis-aligned box (0 inside): a lower bound of the distance
    to anything inside it."""
    ex = max(lo0 - x, 0.0, x - hi0)
    ey = max(lo1 - y, 0.0, y - hi1)
    ez = max(lo2 - z, 0.0, z - hi2)
    return np.sqrt(ex * ex + ey * ey + ez * ez)


@njit(cache=True)
def _tri_dist2(p, tri, t):
    """Squared distance from point p to triangle tri[t] = abc (Ericson's closest-point regions)."""
    a0, a1, a2 = tri[t, 0, 0], tri[t, 0, 1], tri[t, 0, 2]
    b0, b1, b2 = tri[t, 1, 0], tri[t, 1, 1], tri[t, 1, 2]
    c0, c1, c2 = tri[t, 2, 0], tri[t, 2, 1], tri[t, 2, 2]
    abx, aby, abz = b0 - a0, b1 - a1, b2 - a2
    acx, acy, acz = c0 - a0, c1 - a1, c2 - a2
    apx, apy, apz = p[0] - a0, p[1] - a1, p[2] - a2
    d1 = abx * apx + aby * apy + abz * apz
    d2 = acx * apx + acy * apy + acz * apz
    if d1 <= 0.0 and d2 <= 0.0:
        return apx * apx + apy * apy + apz * apz
    bpx, bpy, bpz = p[0] - b0, p[1] - b1, p[2] - b2
    d3 = abx * bpx + aby * bpy + abz * bpz
    d4 = acx * bpx + acy * bpy + acz * bpz
    if d3 >= 0.0 and d4 <= d3:
        return bpx * bpx + bpy * bpy + bpz * bpz
    vc = d1 * d4 - d3 * d2
    if vc <= 0.0 and d1 >= 0.0 and d3 <= 0.0:
        v = d1 / (d1 - d3)
        qx, qy, qz = apx - v * abx, apy - v * aby, apz - v * abz
        return qx * qx + qy * qy + qz * qz
    cpx, cpy, cpz = p[0] - c0, p[1] - c1, p[2] - c2
    d5 = abx * cpx + aby * cpy + abz * cpz
    d6 = acx * cpx + acy * cpy + acz * cpz
    if d6 >= 0.0 and d5 <= d6:
        return cpx * cpx + cpy * cpy + cpz * cpz
    vb = d5 * d2 - d1 * d6
    if vb <= 0.0 and d2 >= 0.0 and d6 <= 0.0:
        w = d2 / (d2 - d6)
        qx, qy, qz = apx - w * acx, apy - w * acy, apz - w * acz
        return qx * qx + qy * qy + qz * qz
    va = d3 * d6 - d5 * d4
    if va <= 0.0 and (d4 - d3) >= 0.0 and (d5 - d6) >= 0.0:
        w = (d4 - d3) / ((d4 - d3) + (d5 - d6))
        qx = bpx - w * (c0 - b0)
        qy = bpy - w * (c1 - b1)
        qz = bpz - w * (c2 - b2)
        return qx * qx + qy * qy + qz * qz
    den = 1.0 / (va + vb + vc)
    v = vb * den
    w = vc * den
    qx, qy, qz = apx - v * abx - w * acx, apy - v * aby - w * acy, apz - v * abz - w * acz
    return qx * qx + qy * qy + qz * qz


@njit(cache=True)
def mesh_dist(p, Ob, cap):
    """Distance (m) from p to the nearest mesh triangle, or ``cap`` when none is nearer
    (branch and bound over the hierarchy: subtrees whose box is farther than the best so far
    are skipped)."""
    tri, node = Ob[1], Ob[2]
    if node.shape[0] == 0:
        return cap
    best2 = cap * cap
    stack = np.empty(64, np.int64)
    top = 0
    stack[0] = 0
    top = 1
    while top > 0:
        top -= 1
        i = stack[top]
        g = _aabb_gap(node[i, 0], node[i, 1], node[i, 2], node[i, 3], node[i, 4], node[i, 5], p[0], p[1], p[2])
        if g * g >= best2:
            continue
        first, cnt = int(node[i, 6]), int(node[i, 7])
        if cnt > 0:
            for t in range(first, first + cnt):
                d2 = _tri_dist2(p, tri, t)
                if d2 < best2:
                    best2 = d2
        else:
            stack[top] = first
            stack[top + 1] = first + 1
            top += 2
    return np.sqrt(best2)


@njit(cache=True)
def sphere_clear(x, y, z, r, Ob, cap):
    """min over obstacles of (signed distance - r), m, capped at ``cap`` (far obstacles are
    pruned by their bounding boxes)."""
    rows = Ob[0]
    best = cap + r
    for o in range(rows.shape[0]):
        if _aabb_gap(rows[o, 16], rows[o, 17], rows[o, 18], rows[o, 19], rows[o, 20], rows[o, 21], x, y, z) >= best:
            continue
        d = prim_sd(rows, o, x, y, z)
        if d < best:
            best = d
    if Ob[2].shape[0] > 0:
        p = np.empty(3)
        p[0], p[1], p[2] = x, y, z
        d = mesh_dist(p, Ob, best)
        if d < best:
            best = d
    return best - r


@njit(cache=True)
def spheres_free(C, srad, Ob):
    """Is every sphere (centres C, radii srad) farther than its radius + margin from every
    obstacle? Early exit at the first sphere that touches one."""
    rows = Ob[0]
    marg = Ob[3][0]
    has_mesh = Ob[2].shape[0] > 0
    p = np.empty(3)
    for k in range(C.shape[0]):
        x, y, z = C[k, 0], C[k, 1], C[k, 2]
        rr = srad[k] + marg
        for o in range(rows.shape[0]):
            if x < rows[o, 16] - rr or y < rows[o, 17] - rr or z < rows[o, 18] - rr or x > rows[o, 19] + rr \
                    or y > rows[o, 20] + rr or z > rows[o, 21] + rr:
                continue
            if prim_sd(rows, o, x, y, z) <= rr:
                return False
        if has_mesh:
            p[0], p[1], p[2] = x, y, z
            if mesh_dist(p, Ob, rr) < rr:
                return False
    return True


@njit(cache=True)
def _self_free(C, srad, pairs):
    for p in range(pairs.shape[0]):
        a, b = pairs[p, 0], pairs[p, 1]
        dx = C[a, 0] - C[b, 0]
        dy = C[a, 1] - C[b, 1]
        dz = C[a, 2] - C[b, 2]
        rr = srad[a] + srad[b]
        if dx * dx + dy * dy + dz * dz < rr * rr:
            return False
    return True


@njit(cache=True)
def _groups_free(C, srad, Lk, h, Ob):
    """The hierarchy's test: each link's spheres (grown by ``Lk[k] h`` + the margin) get a
    bounding box; only links whose box meets an obstacle's test their spheres against it, and
    only link pairs whose boxes meet test their self-collision sphere pairs. Early exit."""
    rows = Ob[0]
    marg = Ob[3][0]
    gidx, gstart, gpair, gpst, spairs, gbox = Ob[4], Ob[5], Ob[6], Ob[7], Ob[8], Ob[9]
    has_mesh = Ob[2].shape[0] > 0
    p = np.empty(3)
    for g in range(gstart.shape[0] - 1):
        lo0 = lo1 = lo2 = 1e300
        hi0 = hi1 = hi2 = -1e300
        for t in range(gstart[g], gstart[g + 1]):
            k = gidx[t]
            rr = srad[k] + Lk[k] * h
            lo0 = min(lo0, C[k, 0] - rr)
            lo1 = min(lo1, C[k, 1] - rr)
            lo2 = min(lo2, C[k, 2] - rr)
            hi0 = max(hi0, C[k, 0] + rr)
            hi1 = max(hi1, C[k, 1] + rr)
            hi2 = max(hi2, C[k, 2] + rr)
        gbox[g, 0], gbox[g, 1], gbox[g, 2], gbox[g, 3], gbox[g, 4], gbox[g, 5] = lo0, lo1, lo2, hi0, hi1, hi2
        for o in range(rows.shape[0]):
            if lo0 - marg > rows[o, 19] or lo1 - marg > rows[o, 20] or lo2 - marg > rows[o, 21] \
                    or hi0 + marg < rows[o, 16] or hi1 + marg < rows[o, 17] or hi2 + marg < rows[o, 18]:
                continue
            for t in range(gstart[g], gstart[g + 1]):
                k = gidx[t]
                x, y, z = C[k, 0], C[k, 1], C[k, 2]
                rr = srad[k] + marg + Lk[k] * h
                if x < rows[o, 16] - rr or y < rows[o, 17] - rr or z < rows[o, 18] - rr or x > rows[o, 19] + rr \
                        or y > rows[o, 20] + rr or z > rows[o, 21] + rr:
                    continue
                if prim_sd(rows, o, x, y, z) <= rr:
                    return False
        if has_mesh:
            for t in range(gstart[g], gstart[g + 1]):
                k = gidx[t]
                rr = srad[k] + marg + Lk[k] * h
                p[0], p[1], p[2] = C[k, 0], C[k, 1], C[k, 2]
                if mesh_dist(p, Ob, rr) < rr:
                    return False
    for i in range(gpair.shape[0]):
        a, b = gpair[i, 0], gpair[i, 1]
        if gbox[a, 0] > gbox[b, 3] or gbox[a, 1] > gbox[b, 4] or gbox[a, 2] > gbox[b, 5] \
                or gbox[b, 0] > gbox[a, 3] or gbox[b, 1] > gbox[a, 4] or gbox[b, 2] > gbox[a, 5]:
            continue
        for t in range(gpst[i], gpst[i + 1]):
            u, v = spairs[t, 0], spairs[t, 1]
            dx = C[u, 0] - C[v, 0]
            dy = C[u, 1] - C[v, 1]
            dz = C[u, 2] - C[v, 2]
            rr = srad[u] + srad[v] + (Lk[u] + Lk[v]) * h
            if dx * dx + dy * dy + dz * dz <= rr * rr:
                return False
    return True


@njit(cache=True)
def valid_prim(q, M, Ob, E, F, P, C):
    """Validity of one arm configuration: joint limits, spheres against the obstacles,
    self-collision pairs ``M.pairs``, and (``Ob[3][1]``) the exact voxel-map check."""
    lim = M.lim
    for i in range(lim.shape[0]):
        if q[i] < lim[i, 0] or q[i] > lim[i, 1]:
            return False
    E.counters[0] += 1
    fk_frames(q, M, F, P)
    sphere_centres(M, F, C)
    if not _groups_free(C, M.srad, Ob[10], 0.0, Ob):
        return False
    if Ob[3][1] != 0.0:
        return valid_arm(q, M, E, F, P, C)
    return True


@njit(cache=True)
def valid_prim_batch(Q, M, Ob, E):
    """(k, dof) configurations -> (k,) bool."""
    n = M.A.shape[0]
    F = np.empty((n + 2, 4, 4))
    P = np.empty((n + 2, 4, 4))
    C = np.empty((M.sph.shape[0], 3))
    out = np.empty(Q.shape[0], np.bool_)
    q = np.empty(Q.shape[1])
    for i in range(Q.shape[0]):
        q[:] = Q[i]
        out[i] = valid_prim(q, M, Ob, E, F, P, C)
    return out


@njit(cache=True)
def clearance_prim(q, M, Ob, F, P, C, cap):
    """Smallest sphere clearance (m) to the obstacles at q, capped at ``cap``; negative in collision."""
    fk_frames(q, M, F, P)
    sphere_centres(M, F, C)
    srad = M.srad
    m = cap
    for k in range(C.shape[0]):
        c = sphere_clear(C[k, 0], C[k, 1], C[k, 2], srad[k], Ob, m)
        if c < m:
            m = c
    return m


@njit(cache=True)
def _free_swept(q, M, Ob, F, P, C, Lk, h):
    """Is every configuration within ``h`` (a fraction of the motion) of q free? Sphere k moves
    at most ``Lk[k] h`` from where it is at q, so it suffices that it clears the obstacles by its
    radius + margin + ``Lk[k] h`` (and a self pair by the sum of both motions). Early exit."""
    fk_frames(q, M, F, P)
    sphere_centres(M, F, C)
    return _groups_free(C, M.srad, Lk, h, Ob)


@njit(cache=True)
def edge_prim(qa, qb, M, Ob, E, F, P, C, Lk, eps):
    """Is the straight joint motion qa -> qb free (qa and qb valid)? Continuous, by certified
    bisection: an interval [t0, t1] of the motion is free when its midpoint clears the obstacles
    with every sphere grown by how far it can move in half the interval (:func:`_free_swept`,
    per-sphere lever arms ``M.W``); otherwise both halves are tested, down to halves in which
    no sphere moves more than ``eps`` m; an interval that fails there makes the motion invalid
    (a motion that would pass within ``eps`` of an obstacle may be refused, never one that
    touches it). With a voxel map (``Ob[3][1]``) the map's own motion check runs too.
    ``Lk`` (m,) is scratch."""
    dof = qa.shape[0]
    W = M.W
    Lmax = 0.0
    for k in range(W.shape[0]):
        s = 0.0
        for j in range(dof):
            s += W[k, j] * abs(qb[j] - qa[j])
        Lk[k] = s
        if s > Lmax:
            Lmax = s
    if Lmax <= 0.0:
        return True
    q = np.empty(dof)
    st0 = np.empty(128)
    st1 = np.empty(128)
    st0[0], st1[0] = 0.0, 1.0
    top = 1
    while top > 0:
        top -= 1
        t0, t1 = st0[top], st1[top]
        tm = 0.5 * (t0 + t1)
        h = 0.5 * (t1 - t0)
        for r in range(dof):
            q[r] = qa[r] + tm * (qb[r] - qa[r])
        E.counters[0] += 1
        if _free_swept(q, M, Ob, F, P, C, Lk, h):
            continue
        if Lmax * h <= eps or top >= 126:
            return False
        st0[top], st1[top] = tm, t1
        st0[top + 1], st1[top + 1] = t0, tm
        top += 2
    if Ob[3][1] != 0.0:
        return edge_valid(qa, qb, M, E, F, P, C, eps)
    return True
