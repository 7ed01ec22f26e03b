"""Compiled kinematics and exact validity kernels (numba), shared by every planner.

A robot reaches the kernels as a :class:`~maintplan_cli.robots.pack.RobotModel`, a map as an
:class:`~maintplan_cli.robots.pack.EnvGrid` (named records of arrays; their fields are
documented there). The planners' inner loops call :func:`realize` (kernels_ik: make a
planning state concrete, IK included), :func:`valid_q` (exact validity of one
configuration) and :func:`edge_ok` (a straight motion, checked continuously).

The validity rule (../shared/data/scenes/README.md, exact): a body sphere of radius r is
free iff its exact distance to every occupied voxel's box exceeds r + ``E.margin``; the
point robot's centre must also lie in the map. The distance field bounds the exact
distance from both sides (:func:`df_bounds`) and decides most states; only those in the
band between compute point-box distances to the occupied voxels near them.
"""

from __future__ import annotations

import time

import numpy as np
from llvmlite import ir
from numba import njit, types
from numba.core import cgutils
from numba.extending import intrinsic


@intrinsic
def _cycles(typingctx):
    """The CPU's cycle counter (LLVM ``readcyclecounter``: rdtsc on x86, about 40 ns a pair on
    this kind of VM), for t_c: the time spent inside the collision checker, measured."""

    def codegen(context, builder, sig, args):
        fn = cgutils.get_or_insert_function(builder.module, ir.FunctionType(ir.IntType(64), []),
                                            "llvm.readcyclecounter")
        return builder.call(fn, [])

    return types.int64(), codegen


@njit(cache=True)
def cycles_now():
    return _cycles()


_CYCLES_PER_S: list[float] = []


def cycles_per_second() -> float:
    """Cycle-counter rate, measured once per process against ``time.perf_counter`` (50 ms)."""
    if not _CYCLES_PER_S:
        cycles_now()
        c0, t0 = cycles_now(), time.perf_counter()
        while time.perf_counter() - t0 < 0.05:
            pass
        c1, t1 = cycles_now(), time.perf_counter()
        _CYCLES_PER_S.append((c1 - c0) / (t1 - t0))
    return _CYCLES_PER_S[0]


def checker_seconds(E) -> float:
    """Seconds spent inside the collision checker (``valid_q`` and ``edge_ok``) since ``E``'s
    counters were zeroed: ``E.counters[1]`` cycles over the counter's rate."""
    return float(E.counters[1]) / cycles_per_second()


@njit(cache=True)
def _mul44(a, b, out):
    for i in range(4):
        for j in range(4):
            out[i, j] = a[i, 0] * b[0, j] + a[i, 1] * b[1, j] + a[i, 2] * b[2, j] + a[i, 3] * b[3, j]


@njit(cache=True)
def _mul3(a, ia, b, ib, out, io):
    """out[io] = a[ia] @ b[ib] for stacks of 4x4 matrices (no views: views cost refcounts)."""
    for i in range(4):
        a0, a1, a2, a3 = a[ia, i, 0], a[ia, i, 1], a[ia, i, 2], a[ia, i, 3]
        for j in range(4):
            out[io, i, j] = a0 * b[ib, 0, j] + a1 * b[ib, 1, j] + a2 * b[ib, 2, j] + a3 * b[ib, 3, j]


@njit(cache=True)
def fk_frames(q, M, F, P):
    """Frames of one configuration: F[0] base, F[i] after joint i, F[n+1] TCP.

    ``P[i]`` (i < n) is the frame in which joint i rotates (F[i-1] A_i), used by the
    Jacobian; ``P[n]`` and ``P[n+1]`` are scratch (P has n + 2 entries, no allocation).
    """
    A, B, axis, jtype, base, tool = M.A, M.B, M.axis, M.jtype, M.base, M.tool
    n = A.shape[0]
    for r in range(4):
        for c in range(4):
            F[0, r, c] = base[r, c]
    J, T = n, n + 1  # scratch slots of P
    info = M.info
    for i in range(n):
        if info[5] != 0.0:  # every A_i is the identity (standard DH): P_i = F_i
            for r in range(4):
                for c in range(4):
                    P[i, r, c] = F[i, r, c]
        else:
            _mul3(F, i, A, i, P, i)
        x, y, z = axis[i, 0], axis[i, 1], axis[i, 2]
        if jtype[i] == 0 and x == 0.0 and y == 0.0 and z == 1.0:
            # P_i Rz(q): only the first two columns change (16 flops instead of 64)
            c_, s_ = np.cos(q[i]), np.sin(q[i])
            for r in range(4):
                p0, p1 = P[i, r, 0], P[i, r, 1]
                P[T, r, 0] = c_ * p0 + s_ * p1
                P[T, r, 1] = -s_ * p0 + c_ * p1
                P[T, r, 2] = P[i, r, 2]
                P[T, r, 3] = P[i, r, 3]
            _mul3(P, T, B, i, F, i + 1)
            continue
        for r in range(4):
            for c in range(4):
                P[J, r, c] = 1.0 if r == c else 0.0
        if jtype[i] == 0:
            c_, s_ = np.cos(q[i]), np.sin(q[i])
            v = 1.0 - c_
            P[J, 0, 0] = c_ + x * x * v
            P[J, 0, 1] = x * y * v - z * s_
            P[J, 0, 2] = x * z * v + y * s_
            P[J, 1, 0] = y * x * v + z * s_
            P[J, 1, 1] = c_ + y * y * v
            P[J, 1, 2] = y * z * v - x * s_
            P[J, 2, 0] = z * x * v - y * s_
            P[J, 2, 1] = z * y * v + x * s_
            P[J, 2, 2] = c_ + z * z * v
        else:
            P[J, 0, 3] = x * q[i]
            P[J, 1, 3] = y * q[i]
            P[J, 2, 3] = z * q[i]
        _mul3(P, i, P, J, P, T)
        _mul3(P, T, B, i, F, i + 1)
    for r in range(4):
        a0, a1, a2, a3 = F[n, r, 0], F[n, r, 1], F[n, r, 2], F[n, r, 3]
        for c in range(4):
            F[n + 1, r, c] = a0 * tool[0, c] + a1 * tool[1, c] + a2 * tool[2, c] + a3 * tool[3, c]


@njit(cache=True)
def sphere_centres(M, F, C):
    sph = M.sph
    for k in range(sph.shape[0]):
        f = int(sph[k, 1])
        if sph[k, 0] == 0.0:
            for r in range(3):
                C[k, r] = F[f, r, 0] * sph[k, 3] + F[f, r, 1] * sph[k, 4] + F[f, r, 2] * sph[k, 5] + F[f, r, 3]
        else:
            t = sph[k, 2]
            for r in range(3):
                C[k, r] = (1.0 - t) * F[f - 1, r, 3] + t * F[f, r, 3]


# ---------------------------------------------------------------- exact validity against voxel boxes
#
# The rule (../shared/data/scenes/README.md): a body is free iff its centre lies in the map
# and its exact Euclidean distance to every occupied voxel's box (voxel [i, j, k] spans
# origin + [i, j, k] res .. + res) is greater than its radius plus the margin ``E.margin``.
# The distance field decides most states at once; only states in a band about two voxels
# wide around the threshold compute exact point-box distances to the occupied voxels near
# them.

SQ3H = 0.8660254037844386  # half the diagonal of a unit cube
NO_CUT = -1e300  # zcut of a body with no allowed-collision surface
_EPS = 1e-7  # float32 rounding of the distance field (m), taken against the body
TIE = 1e-9  # exact distances within this of the threshold count as touching (float rounding), m


@njit(cache=True, inline="always")
def _cell(x, o, res):
    return int(np.floor((x - o) / res))


@njit(cache=True)
def df_bounds(x, y, z, E):
    """(inside the map, lower, upper bound) of the exact distance from p to the occupied boxes.

    With e the distance from p's voxel centre c to the nearest occupied voxel centre (the
    distance field) and δ = |p - c|: every occupied box lies at least e - √3/2 res from c,
    and the nearest one's face at most e - res/2 from c (the point of its box toward c), so
    ``e - δ - √3/2 res <= d(p) <= e + δ - res/2``. Outside the map: (False, the distance to
    the map's box (every voxel lies inside it), inf).
    """
    origin, res = E.origin, E.res[0]
    clear = E.clear
    i, j, k = _cell(x, origin[0], res), _cell(y, origin[1], res), _cell(z, origin[2], res)
    if i < 0 or j < 0 or k < 0 or i >= clear.shape[0] or j >= clear.shape[1] or k >= clear.shape[2]:
        d2 = 0.0
        for v, o, nv in ((x, origin[0], clear.shape[0]), (y, origin[1], clear.shape[1]), (z, origin[2], clear.shape[2])):
            if v < o:
                d2 += (o - v) ** 2
            elif v > o + nv * res:
                d2 += (v - o - nv * res) ** 2
        return False, np.sqrt(d2) - _EPS, np.inf
    e = float(clear[i, j, k]) + 0.5 * res
    cx = x - (origin[0] + (i + 0.5) * res)
    cy = y - (origin[1] + (j + 0.5) * res)
    cz = z - (origin[2] + (k + 0.5) * res)
    dl = np.sqrt(cx * cx + cy * cy + cz * cz)
    return True, e - dl - SQ3H * res - _EPS, e + dl - 0.5 * res + _EPS


@njit(cache=True, inline="always")
def _box_d2(x, y, z, lo0, lo1, lo2, res):
    """Squared distance from p to the box [lo, lo + res]^3."""
    d2 = 0.0
    t = lo0 - x
    if t > 0.0:
        d2 += t * t
    else:
        t = x - lo0 - res
        if t > 0.0:
            d2 += t * t
    t = lo1 - y
    if t > 0.0:
        d2 += t * t
    else:
        t = y - lo1 - res
        if t > 0.0:
            d2 += t * t
    t = lo2 - z
    if t > 0.0:
        d2 += t * t
    else:
        t = z - lo2 - res
        if t > 0.0:
            d2 += t * t
    return d2


@njit(cache=True)
def near_min_d2(x, y, z, R, E, zcut, first):
    """Smallest squared distance from p to an occupied box within R of it (inf when none;
    ``first``: return at the first box within R). Boxes whose top face is at or below ``zcut``
    are allowed (the surface a robot's base stands on) and skipped."""
    occ, origin, res = E.occ, E.origin, E.res[0]
    i0, i1 = max(_cell(x - R, origin[0], res), 0), min(_cell(x + R, origin[0], res), occ.shape[0] - 1)
    j0, j1 = max(_cell(y - R, origin[1], res), 0), min(_cell(y + R, origin[1], res), occ.shape[1] - 1)
    k0, k1 = max(_cell(z - R, origin[2], res), 0), min(_cell(z + R, origin[2], res), occ.shape[2] - 1)
    if zcut > NO_CUT:
        kc = int(np.floor((zcut - origin[2]) / res + 1e-9))  # voxels k < kc have their top at or below zcut
        if kc > k0:
            k0 = kc
    RR = R * R
    best = np.inf
    for i in range(i0, i1 + 1):
        lo0 = origin[0] + i * res
        for j in range(j0, j1 + 1):
            lo1 = origin[1] + j * res
            for k in range(k0, k1 + 1):
                if occ[i, j, k] == 0:
                    continue
                d2 = _box_d2(x, y, z, lo0, lo1, origin[2] + k * res, res)
                if d2 <= RR and d2 < best:
                    best = d2
                    if first:
                        return best
    return best


@njit(cache=True)
def sphere_free(x, y, z, R, E, zcut, bounded):
    """Is a sphere of radius R (body radius + margin) centred at p free (the exact rule)?
    ``bounded``: its centre must lie in the map (the point robot, the README's workspace
    rule); an arm's bodies are checked against the occupied voxels only."""
    inside, lo, hi = df_bounds(x, y, z, E)
    if not inside and bounded:
        return False
    if lo > R:
        return True
    if hi <= R and zcut <= NO_CUT:
        return False
    Rt = R + TIE
    return near_min_d2(x, y, z, Rt, E, zcut, True) > Rt * Rt


@njit(cache=True)
def sphere_gap(x, y, z, R, want, E, zcut):
    """A lower bound of (distance to the nearest occupied box - R) of an arm's body sphere,
    exact where below ``want``: how far the sphere may move with certainty. <= 0: not
    certainly free."""
    inside, lo, hi = df_bounds(x, y, z, E)
    if lo - R >= want:
        return lo - R
    if hi <= R and zcut <= NO_CUT:
        return hi - R
    # the exact scan reaches at most 2 voxels beyond R: farther, the distance field's bound is
    # within its own error of the truth, and a wide cube of voxels would cost more than it saves
    w = min(want, 2.0 * E.res[0])
    d2 = near_min_d2(x, y, z, R + w, E, zcut, False)
    if d2 == np.inf:  # no box within R + w: w is certified
        return max(w, lo - R)
    return np.sqrt(d2) - R - TIE


@njit(cache=True)
def exact_distance(x, y, z, E, zcut, cap):
    """The exact distance from p to the nearest occupied box, where it is below ``cap`` (m);
    else the distance field's lower bound (at least about cap - 2 res)."""
    inside, lo, hi = df_bounds(x, y, z, E)
    if lo >= cap:
        return lo
    d2 = near_min_d2(x, y, z, min(hi, cap) if zcut <= NO_CUT else cap, E, zcut, False)
    return np.sqrt(d2) if d2 < np.inf else max(lo, cap)


@njit(cache=True, inline="always")
def _segbox_fp(t, a0, a1, a2, d0, d1, d2, lo0, lo1, lo2, res):
    """(1/2) d/dt of the squared distance from a + t d to the box [lo, lo + res]^3."""
    s = 0.0
    x = a0 + t * d0
    if x < lo0:
        s += d0 * (x - lo0)
    elif x > lo0 + res:
        s += d0 * (x - lo0 - res)
    x = a1 + t * d1
    if x < lo1:
        s += d1 * (x - lo1)
    elif x > lo1 + res:
        s += d1 * (x - lo1 - res)
    x = a2 + t * d2
    if x < lo2:
        s += d2 * (x - lo2)
    elif x > lo2 + res:
        s += d2 * (x - lo2 - res)
    return s


@njit(cache=True)
def seg_box_d2(a0, a1, a2, d0, d1, d2, lo0, lo1, lo2, res):
    """Exact squared distance from the segment a + t d (t in [0, 1]) to the box [lo, lo + res]^3.

    The squared distance is convex and piecewise quadratic in t, its derivative piecewise
    linear with kinks where a coordinate crosses a box face: the minimum lies where the
    derivative changes sign, between the two consecutive kinks bracketing it (linear there).
    """
    fl = _segbox_fp(0.0, a0, a1, a2, d0, d1, d2, lo0, lo1, lo2, res)
    if fl >= 0.0:
        return _box_d2(a0, a1, a2, lo0, lo1, lo2, res)
    fr = _segbox_fp(1.0, a0, a1, a2, d0, d1, d2, lo0, lo1, lo2, res)
    if fr <= 0.0:
        return _box_d2(a0 + d0, a1 + d1, a2 + d2, lo0, lo1, lo2, res)
    tl, tr = 0.0, 1.0
    for c in range(6):
        ax = c >> 1
        if ax == 0:
            a, d, lo = a0, d0, lo0
        elif ax == 1:
            a, d, lo = a1, d1, lo1
        else:
            a, d, lo = a2, d2, lo2
        if d == 0.0:
            continue
        t = ((lo + res if c & 1 else lo) - a) / d
        if t <= tl or t >= tr:
            continue
        g = _segbox_fp(t, a0, a1, a2, d0, d1, d2, lo0, lo1, lo2, res)
        if g <= 0.0:
            tl, fl = t, g
        if g >= 0.0:
            tr, fr = t, g
    ts = tl + (tr - tl) * (-fl) / (fr - fl) if fr > fl else tl
    return _box_d2(a0 + ts * d0, a1 + ts * d1, a2 + ts * d2, lo0, lo1, lo2, res)


@njit(cache=True)
def capsule_hits(a0, a1, a2, b0, b1, b2, R, E):
    """Does the capsule of radius R around segment a-b reach an occupied box (distance <= R)?"""
    occ, origin, res = E.occ, E.origin, E.res[0]
    i0 = max(_cell(min(a0, b0) - R, origin[0], res), 0)
    i1 = min(_cell(max(a0, b0) + R, origin[0], res), occ.shape[0] - 1)
    j0 = max(_cell(min(a1, b1) - R, origin[1], res), 0)
    j1 = min(_cell(max(a1, b1) + R, origin[1], res), occ.shape[1] - 1)
    k0 = max(_cell(min(a2, b2) - R, origin[2], res), 0)
    k1 = min(_cell(max(a2, b2) + R, origin[2], res), occ.shape[2] - 1)
    d0, d1, d2 = b0 - a0, b1 - a1, b2 - a2
    RR = (R + TIE) * (R + TIE)
    for i in range(i0, i1 + 1):
        lo0 = origin[0] + i * res
        for j in range(j0, j1 + 1):
            lo1 = origin[1] + j * res
            for k in range(k0, k1 + 1):
                if occ[i, j, k] == 0:
                    continue
                if seg_box_d2(a0, a1, a2, d0, d1, d2, lo0, lo1, origin[2] + k * res, res) <= RR:
                    return True
    return False


@njit(cache=True)
def step_at(x, y, z, E):
    """Local ASD stepsize at p (m); the step of the nearest border voxel outside the map."""
    st, origin, res = E.step, E.origin, E.res[0]
    i = min(max(_cell(x, origin[0], res), 0), st.shape[0] - 1)
    j = min(max(_cell(y, origin[1], res), 0), st.shape[1] - 1)
    k = min(max(_cell(z, origin[2], res), 0), st.shape[2] - 1)
    return st[i, j, k]


@njit(cache=True)
def point_free(x, y, z, rad, E):
    """The point robot's state test (radius ``rad``, the margin added here)."""
    E.counters[0] += 1
    return sphere_free(x, y, z, rad + E.margin[0], E, NO_CUT, True)


@njit(cache=True)
def point_gap(x, y, z, rad, E):
    """The distance field's certificate of a point-robot state: every state within this
    distance of p is free (<= 0: none)."""
    inside, lo, hi = df_bounds(x, y, z, E)
    if not inside:
        return -1.0
    return lo - rad - E.margin[0]


@njit(cache=True)
def valid_q(q, M, E, F, P, C):
    """Exact validity of one configuration (point robot: q is the centre). ``E.counters[0]``
    counts the checks, ``E.counters[1]`` the cycles spent here (t_c; the point robot's tests
    inlined into the planners are counted, not timed: a timer pair costs as much as the test)."""
    t0 = _cycles()
    ok = _valid_q(q, M, E, F, P, C)
    E.counters[1] += _cycles() - t0
    return ok


@njit(cache=True)
def _valid_q(q, M, E, F, P, C):
    """:func:`valid_q` untimed."""
    if M.info[0] == 0.0:
        return point_free(q[0], q[1], q[2], M.srad[0], E)
    E.counters[0] += 1
    return valid_arm(q, M, E, F, P, C)


@njit(cache=True)
def valid_arm(q, M, E, F, P, C):
    """Joint limits, then every body sphere by the exact rule (its allowed surface skipped),
    then self-collision between the sphere pairs in ``M.pairs``."""
    srad, lim, zcut = M.srad, M.lim, M.zcut
    n = lim.shape[0]
    for i in range(n):
        if q[i] < lim[i, 0] or q[i] > lim[i, 1]:
            return False
    fk_frames(q, M, F, P)
    sphere_centres(M, F, C)
    m = E.margin[0]
    for k in range(C.shape[0]):
        if not sphere_free(C[k, 0], C[k, 1], C[k, 2], srad[k] + m, E, zcut[k], False):
            return False
    pairs = M.pairs
    for p in range(pairs.shape[0]):
        a, b = pairs[p, 0], pairs[p, 1]
        dx = C[a, 0] - C[b, 0]
        dy = C[a, 1] - C[b, 1]
        dz = C[a, 2] - C[b, 2]
        rr = srad[a] + srad[b]
        if dx * dx + dy * dy + dz * dz <= rr * rr:
            return False
    return True


@njit(cache=True)
def body_distances(q, M, E, F, P, C, cap, out):
    """out[k] = exact distance of body sphere k's surface to the nearest occupied box (m;
    negative inside; exact below ``cap``; its allowed surface skipped). Point robot: out[0]
    (-1 - radius outside the map)."""
    srad = M.srad
    if M.info[0] == 0.0:
        if not df_bounds(q[0], q[1], q[2], E)[0]:
            out[0] = -1.0 - srad[0]
            return
        out[0] = exact_distance(q[0], q[1], q[2], E, NO_CUT, cap + srad[0]) - srad[0]
        return
    fk_frames(q, M, F, P)
    sphere_centres(M, F, C)
    for k in range(C.shape[0]):
        out[k] = exact_distance(C[k, 0], C[k, 1], C[k, 2], E, M.zcut[k], cap + srad[k]) - srad[k]


@njit(cache=True)
def motion_bound(qa, qb, M):
    """Upper bound (m) of how far any point of the robot moves from qa to qb.

    Point robot: the Euclidean distance. Arm: sum_j w_j |dq_j| with w_j = ``M.w[j]``
    the lever arm of joint j.
    """
    if M.info[0] == 0.0:
        s = 0.0
        for r in range(3):
            s += (qb[r] - qa[r]) ** 2
        return np.sqrt(s)
    w = M.w
    s = 0.0
    for i in range(qa.shape[0]):
        s += w[i] * abs(qb[i] - qa[i])
    return s


@njit(cache=True)
def advance_dt(q, Lk, rem, M, E, F, P, C):
    """Largest fraction dt of the edge that is certainly valid from q (0: none), up to ``rem``.

    Sphere k has a certified gap g_k (:func:`sphere_gap`: the distance field far from
    obstacles, the exact distance near them) and moves at most ``Lk[k] * dt`` (its own
    lever-arm bound, ``M.W``), so dt = min_k g_k / Lk[k]; a self-collision pair's gap g
    shrinks at most by (Lk[a] + Lk[b]) dt.
    """
    fk_frames(q, M, F, P)
    sphere_centres(M, F, C)
    srad, zcut = M.srad, M.zcut
    m = E.margin[0]
    dt = rem
    for k in range(C.shape[0]):
        want = Lk[k] * dt
        g = sphere_gap(C[k, 0], C[k, 1], C[k, 2], srad[k] + m, max(want, 1e-9), E, zcut[k])
        if g <= 0.0:
            return 0.0
        if g < want:
            dt = g / Lk[k]
    pairs = M.pairs
    for p in range(pairs.shape[0]):
        a, b = pairs[p, 0], pairs[p, 1]
        g = np.sqrt((C[a, 0] - C[b, 0]) ** 2 + (C[a, 1] - C[b, 1]) ** 2 + (C[a, 2] - C[b, 2]) ** 2)
        g -= srad[a] + srad[b]
        if g <= 0.0:
            return 0.0
        sl = Lk[a] + Lk[b]
        if sl > 0.0 and g < dt * sl:
            dt = g / sl
    return dt


@njit(cache=True)
def edge_valid(qa, qb, M, E, F, P, C, tol):
    """Straight joint motion qa -> qb (qa valid), by conservative advancement: from each
    configuration the motion advances by its certificate (:func:`advance_dt`), which bounds
    how far every body sphere moves against its exact clearance; no fixed sampling step.
    Joint limits hold along it (a box in joint space, qa and qb inside). A certificate
    shorter than ``tol`` metres of robot motion (a body grazing an obstacle within that)
    rejects the motion: conservative, never a collision let through.
    """
    if M.info[0] == 0.0:
        return _edge_point(qa, qb, E, M.srad[0], tol)
    lim = M.lim
    for i in range(qb.shape[0]):
        if qb[i] < lim[i, 0] or qb[i] > lim[i, 1]:
            return False
    L = motion_bound(qa, qb, M)
    if L <= 0.0:
        return True
    dof = qa.shape[0]
    W = M.W
    Lk = np.zeros(W.shape[0])
    for k in range(W.shape[0]):
        for j in range(dof):
            Lk[k] += W[k, j] * abs(qb[j] - qa[j])
    q = np.empty(dof)
    for r in range(dof):
        q[r] = qa[r]
    t = 0.0
    dmin = tol / L
    while True:
        E.counters[0] += 1
        dt = 0.999999 * advance_dt(q, Lk, 1.0 - t + 1e-9, M, E, F, P, C)
        if dt >= 1.0 - t:
            return True  # the rest of the motion, qb included, is certified
        if dt < dmin:
            return False
        t += dt
        for r in range(dof):
            q[r] = qa[r] + t * (qb[r] - qa[r])


@njit(cache=True, inline="always")
def _edge_point(qa, qb, E, rad, tol):
    """edge_valid for the point robot (qa valid), inlined into the planners (numba inline=always).

    Exact: the sphere swept along the segment is a capsule. Far from obstacles the walk
    jumps by the distance field's certificate (sphere tracing); where that is under a voxel
    it tests the next voxel-long piece of the segment exactly (segment-to-box distances to
    the occupied voxels near it), so no corner can be cut. ``tol`` is unused (the test is
    exact); kept for one signature with :func:`edge_valid`.
    """
    R = rad + E.margin[0]
    res = E.res[0]
    if not df_bounds(qb[0], qb[1], qb[2], E)[0]:
        return False
    dx, dy, dz = qb[0] - qa[0], qb[1] - qa[1], qb[2] - qa[2]
    L = np.sqrt(dx * dx + dy * dy + dz * dz)
    if L <= 0.0:
        return True
    u0, u1, u2 = dx / L, dy / L, dz / L
    t = 0.0
    while True:
        E.counters[0] += 1
        p0, p1, p2 = qa[0] + t * u0, qa[1] + t * u1, qa[2] + t * u2
        inside, lo, hi = df_bounds(p0, p1, p2, E)
        if not inside:
            return False
        g = 0.999999 * (lo - R)
        if t + g >= L:
            return True  # the rest of the edge, qb included, lies in the certified ball
        if g > 0.5 * res:
            t += g
            continue
        t2 = min(L, t + res)
        if capsule_hits(p0, p1, p2, qa[0] + t2 * u0, qa[1] + t2 * u1, qa[2] + t2 * u2, R, E):
            return False
        if t2 >= L:
            return True
        t = t2


@njit(cache=True)
def edge_ok(qa, qb, M, E, F, P, C, tol):
    """The planners' edge test: inlined point-robot path, else :func:`edge_valid` (timed in
    ``E.counters[1]``)."""
    t0 = _cycles()
    if M.info[0] == 0.0:
        ok = _edge_point(qa, qb, E, M.srad[0], tol)
    else:
        ok = edge_valid(qa, qb, M, E, F, P, C, tol)
    E.counters[1] += _cycles() - t0
    return ok


@njit(cache=True)
def valid_batch(Q, M, E):
    """(k, dof) configurations -> (k,) bool."""
    n = M.A.shape[0]
    F = np.empty((n + 2, 4, 4))
    P = np.empty((n + 2, 4, 4))
    C = np.empty((M.sph.shape[0], 3))
    out = np.empty(Q.shape[0], np.bool_)
    q = np.empty(Q.shape[1])
    for i in range(Q.shape[0]):
        q[:] = Q[i]
        out[i] = valid_q(q, M, E, F, P, C)
    return out


@njit(cache=True)
def fk_batch(Q, M):
    """(k, n) -> (k, n+2, 4, 4): every frame (base, joints, TCP) of every configuration."""
    n = M.A.shape[0]
    out = np.empty((Q.shape[0], n + 2, 4, 4))
    P = np.empty((n + 2, 4, 4))
    for i in range(Q.shape[0]):
        fk_frames(Q[i], M, out[i], P)
    return out
