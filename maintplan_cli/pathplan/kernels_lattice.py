"""Compiled Greedy best-first and A* on nested power-of-two lattices (numba).

Lattice: every node is a point ``origin + u * unit`` of the finest lattice (``unit`` =
s_min for adaptive steps, the fixed step otherwise), anchored at the map origin. A node
belongs to level l when all of u is divisible by 2^l; a node on the lattice of its
region's ASD level expands to its 26 neighbours at that step. So lattices of neighbouring
regions are nested: a node on a region border lies on both, and a coarse node walking into
a fine region lands on the fine lattice. A node off its region's lattice (the start, or a
fine node that walked into a coarser region) steps onto it: its successors are the 8
corners of its cell there. Without that step a fine node kept expanding at the fine step
inside a coarse region until it hit a coarse lattice point by chance (on the clutter
reference problem 5,000 of 14,103 expansions; 10,212 with it).

Data structures are flat arrays: an open-addressing hash table (lattice key -> node
id), an array binary heap of (f, node) with lazy deletion, node arrays that double
when full. Expansion cost is a few hundred ns plus the collision checks.
f = w_g * g + h: w_g = 1 is A*, w_g = 0 Greedy. h is the octile distance to the goal, the
least cost of any chain of 26-neighbour moves (of any lattice's size) covering the
displacement: admissible and consistent on the lattices, and up to 8 % above the
Euclidean distance, which it replaced (expansions, reference problems: bin s_min 1,398 ->
820, s_Delta 423 -> 214; clutter 21,417 -> 13,510 and 10,212 -> 6,794). Only the straight
goal edge and the snapping steps, both Euclidean, can cost less than it says, by a few
per cent of one step. Equal f (frequent with octile h: every lattice path of one shape
costs the same) goes to the deeper node (g is weighted 1 - TIE), which runs straight on
instead of widening the front. Greedy keeps the Euclidean h: ordered by h alone, octile's
plateaus of equal h cost it expansions (clutter s_min 278 -> 452 and s_Delta 185 -> 311,
scenario 2 66 -> 74; only bin gained, 611 -> 513 and 596).
"""

from __future__ import annotations

import time

import numba
import numpy as np
from numba import njit

from maintplan_cli.codes import STOP_EXHAUSTED, STOP_EXPANSIONS, STOP_FOUND, STOP_TIME  # noqa: F401 (lattice.py reads them here)
from maintplan_cli.robots.kernels_ik import realize
from maintplan_cli.robots.kernels_robot import _edge_point, edge_ok, point_free, point_gap, step_at

_OFF = 1 << 20
_EMPTY = -1
_BAD = -2  # a lattice point whose state is invalid
_DENSE_MAX = 1 << 22  # lattice points for the dense index (16 MB of int32)
TIE = 1e-6  # g's weight is 1 - TIE: equal f to the deeper node; paths stay within 1e-6 of optimal
CLOCK_EVERY = 1024  # expansions between two reads of the clock (a read leaves compiled code: ~1 us)
# an arm's expansion solves IK for each neighbour (50-150 us): 1,024 of them overran a 0.01 s
# limit by 0.16 s; 16 keep the reads ~1 ms apart at under 0.2 % of the search
CLOCK_EVERY_ARM = 16
# (the clock is also read at the first expansion: a time-limited warm-up query, however small,
# then readies the clock's object-mode block, whose first run took 0.6 s inside a first query)


@njit(cache=True)
def lattice_dims(v0, v1, v2, resolution, unit):
    """Lattice points per axis of a map of v0 x v1 x v2 voxels at spacing ``unit``."""
    return (int(np.floor(v0 * resolution / unit + 1e-9)) + 1, int(np.floor(v1 * resolution / unit + 1e-9)) + 1,
            int(np.floor(v2 * resolution / unit + 1e-9)) + 1)


def dense_size(shape, resolution: float, unit: float) -> int:
    """Lattice points of the map at spacing ``unit`` (the dense index's length)."""
    n0, n1, n2 = lattice_dims(int(shape[0]), int(shape[1]), int(shape[2]), float(resolution), float(unit))
    return n0 * n1 * n2


@njit(cache=True)
def _key(u0, u1, u2):
    return ((u0 + _OFF) << 42) | ((u1 + _OFF) << 21) | (u2 + _OFF)


@njit(cache=True)
def _ht_find(keys, key):
    mask = keys.shape[0] - 1
    h = ((key ^ (key >> 29)) * 0x9E3779B1) & mask
    while True:
        k = keys[h]
        if k == key or k == _EMPTY:
            return h
        h = (h + 1) & mask


@njit(cache=True)
def _ht_grow(keys, vals):
    nk = np.full(keys.shape[0] * 2, _EMPTY, np.int64)
    nv = np.zeros(keys.shape[0] * 2, np.int64)
    for i in range(keys.shape[0]):
        if keys[i] != _EMPTY:
            h = _ht_find(nk, keys[i])
            nk[h] = keys[i]
            nv[h] = vals[i]
    return nk, nv


@njit(cache=True)
def _push(hf, hn, size, f, node):
    i = size
    hf[i] = f
    hn[i] = node
    while i > 0:
        p = (i - 1) >> 1
        if hf[p] <= hf[i]:
            break
        hf[p], hf[i] = hf[i], hf[p]
        hn[p], hn[i] = hn[i], hn[p]
        i = p
    return size + 1


@njit(cache=True)
def _pop(hf, hn, size):
    node = hn[0]
    size -= 1
    hf[0] = hf[size]
    hn[0] = hn[size]
    i = 0
    while True:
        l_ = 2 * i + 1
        if l_ >= size:
            break
        c = l_
        if l_ + 1 < size and hf[l_ + 1] < hf[l_]:
            c = l_ + 1
        if hf[i] <= hf[c]:
            break
        hf[c], hf[i] = hf[i], hf[c]
        hn[c], hn[i] = hn[i], hn[c]
        i = c
    return node, size


@njit(cache=True, inline="always")
def _octile(d0, d1, d2):
    """The least cost of a displacement made of 26-neighbour lattice moves (any sizes):
    sorted |d| = a >= b >= c costs sqrt(3) c + sqrt(2) (b - c) + (a - b)."""
    a, b, c = abs(d0), abs(d1), abs(d2)
    if a < b:
        a, b = b, a
    if b < c:
        b, c = c, b
    if a < b:
        a, b = b, a
    return 1.7320508075688772 * c + 1.4142135623730951 * (b - c) + (a - b)


@njit(cache=True)
def _level(u, lmax):
    """Largest l <= lmax with every coordinate of u divisible by 2^l."""
    l_ = 0
    while l_ < lmax:
        m = 1 << (l_ + 1)
        if (u[0] % m) != 0 or (u[1] % m) != 0 or (u[2] % m) != 0:
            break
        l_ += 1
    return l_


@njit(cache=True)
def past(deadline):
    """True once time.perf_counter() exceeds ``deadline``. (Its own function: a clock read in
    the search loop's body, an opaque call there, made every expansion 4-6 % slower.)"""
    with numba.objmode(t="float64"):
        t = time.perf_counter()
    return t > deadline


@njit(cache=True)
def lattice_search(xs, qs, xg, qg, M, E, unit, anchor, lmax_cap, w_g, max_exp, deadline, tol, grid, out_stats):
    """Search from xs to xg; returns (node positions (k, 3), configurations (k, dof)).

    An empty result means no path: the open list ran empty, or ``max_exp`` expansions were
    made, or the ``deadline`` passed (a time.perf_counter() value, <= 0 for none; the clock
    is read every CLOCK_EVERY expansions, CLOCK_EVERY_ARM for an arm). ``out_stats`` (5,) receives [expanded, generated,
    closest distance to the goal reached (m), success, why it stopped (STOP_*)].
    ``grid``: the dense index (int32, every entry _EMPTY, :func:`dense_size` entries) or
    one entry for the hash table; the entries the search wrote are _EMPTY again on return,
    so the caller keeps it for the next query on this map (clearing 227 k entries cost
    25 us, a twentieth of a bin query).
    """
    dof = qs.shape[0]
    n = M.A.shape[0]
    F = np.empty((n + 2, 4, 4))
    P = np.empty((n + 2, 4, 4))
    C = np.empty((M.sph.shape[0], 3))
    cap = 1 << 10  # (node arrays and heap double when full: small first, a bin s_Delta query has 1,300 nodes)
    X = np.empty((cap, 3))
    Q = np.empty((cap, dof))
    U = np.empty((cap, 3), np.int64)
    G = np.empty(cap)
    par = np.empty(cap, np.int64)
    closed = np.zeros(cap, np.bool_)
    # point robot: each node's certified gap (point_gap: every state within it is free), read
    # once when the node is generated after its exact state test (point_free). The edge to a
    # neighbour needs no test when the two certified balls of its ends overlap along it:
    # every point of the edge then lies in one of them; else the exact capsule walk.
    point = M.info[0] == 0.0
    clock_every = CLOCK_EVERY if point else CLOCK_EVERY_ARM
    rad = M.srad[0]
    CL = np.empty(cap)
    offlen = np.empty(27)
    for c in range(27):
        offlen[c] = np.sqrt(float((c // 9 - 1) ** 2 + ((c // 3) % 3 - 1) ** 2 + (c % 3 - 1) ** 2))
    n_keys = 0
    # lattice point -> node id: a dense array over the map when the finest lattice has at most
    # _DENSE_MAX points (direct indexing, neighbours in z adjacent in memory: 2x faster than the
    # hash table, whose probes miss the cache), else the open-addressing hash table
    shp = E.clear.shape
    n0, n1, n2 = lattice_dims(shp[0], shp[1], shp[2], E.res[0], unit)
    dense = grid.shape[0] == n0 * n1 * n2
    hsz = 2 if dense else 1 << 14
    keys = np.full(hsz, _EMPTY, np.int64)
    vals = np.zeros(hsz, np.int64)
    bad = np.empty(256 if dense else 1, np.int64)  # dense entries marked _BAD, reset on return
    n_bad = 0
    # (the three places that record a point below repeat their dense/hash branches inline: a
    # helper taking the index arrays costs 25 % of the search in numba's reference counting)
    gi = 0
    h = 0
    key = 0
    hcap = 1 << 11
    hf = np.empty(hcap)
    hn = np.empty(hcap, np.int64)
    hsize = 0
    qn = np.empty(dof)
    u = np.empty(3, np.int64)
    xt = np.empty(3)
    # node 0 = start, node 1 = goal (reached through a checked straight edge)
    X[0] = xs
    Q[0] = qs
    X[1] = xg
    Q[1] = qg
    G[0] = 0.0
    G[1] = 1e300
    par[0] = -1
    par[1] = -1
    CL[0] = point_gap(xs[0], xs[1], xs[2], rad, E)
    CL[1] = point_gap(xg[0], xg[1], xg[2], rad, E)
    nn = 2
    d0 = np.sqrt(np.sum((xs - xg) ** 2))
    hsize = _push(hf, hn, hsize, _octile(xs[0] - xg[0], xs[1] - xg[1], xs[2] - xg[2]) if w_g > 0.0 else d0, 0)
    best = d0
    expanded = 0
    generated = 0
    found = False
    stop = STOP_EXHAUSTED
    while hsize > 0:
        if expanded >= max_exp:
            stop = STOP_EXPANSIONS
            break
        i, hsize = _pop(hf, hn, hsize)
        if closed[i]:
            continue
        closed[i] = True
        if i == 1:
            found = True
            stop = STOP_FOUND
            break
        expanded += 1
        if deadline > 0.0 and (expanded == 1 or expanded % clock_every == 0) and past(deadline):
            stop = STOP_TIME
            break
        xi = X[i]
        dg = np.sqrt(np.sum((xi - xg) ** 2))
        if dg < best:
            best = dg
        # (a fixed step has one level: no read of the step grid)
        s_loc = step_at(xi[0], xi[1], xi[2], E) if lmax_cap > 0 else unit
        lloc = 0
        while lloc < lmax_cap and unit * (1 << (lloc + 1)) <= s_loc * 1.0000001:
            lloc += 1
        # a node whose own lattice is finer than the region's step (it came in from a finer
        # region) steps onto the region's lattice: its successors are its cell's corners there,
        # as the start's are, so the search walks a coarse region at its stepsize at once
        if i == 0:
            lvl = lloc
            snap = True
        else:
            lvl = _level(U[i], lloc)
            snap = lvl < lloc
            if snap:
                lvl = lloc
        st = unit * (1 << lvl)
        # the goal is a successor of every node within one lattice diagonal of it
        if dg <= st * 1.7320509 + 1e-9 and not closed[1]:
            gn = G[i] + dg
            if gn < G[1]:
                ok = False
                if M.info[0] == 2.0:  # arms end in the goal's own (oriented) IK solution where they can
                    for r in range(dof):
                        qn[r] = qg[r]
                    ok = edge_ok(Q[i], qn, M, E, F, P, C, tol)
                if not ok:  # else in the position-only solution warm-started from the node, at the
                    # cost of one more lattice diagonal: an oriented end found from a node close by wins
                    ok = realize(xg, Q[i], qn, M, E, F, P, C) and edge_ok(Q[i], qn, M, E, F, P, C, tol)
                    if M.info[0] == 2.0:
                        gn += st * 1.7320509
                if ok and gn < G[1]:
                    G[1] = gn
                    par[1] = i
                    Q[1] = qn
                    if hsize + 1 >= hcap:
                        hcap *= 2
                        hf = np.concatenate((hf, np.empty(hcap - hf.shape[0])))
                        hn = np.concatenate((hn, np.empty(hcap - hn.shape[0], np.int64)))
                    hsize = _push(hf, hn, hsize, w_g * gn * (1.0 - TIE), 1)
        m = 1 << lvl
        # point robot: neighbours inside the node's safe ball need no check at all
        safe = -1.0
        if point:
            safe = CL[i]
        if snap:  # the start (off the lattice) and nodes off the region's lattice: the cell's corners
            nb = 8
        else:
            nb = 27
        for c in range(nb):
            if snap:
                for r in range(3):
                    if i == 0:
                        base = int(np.floor((xs[r] - anchor[r]) / (unit * m))) * m
                    else:
                        base = (U[i, r] // m) * m
                    u[r] = base + (m if (c >> r) & 1 else 0)
                if i != 0 and u[0] == U[i, 0] and u[1] == U[i, 1] and u[2] == U[i, 2]:
                    continue
            else:
                if c == 13:
                    continue
                u[0] = U[i, 0] + (c // 9 - 1) * m
                u[1] = U[i, 1] + ((c // 3) % 3 - 1) * m
                u[2] = U[i, 2] + (c % 3 - 1) * m
            if dense:
                if u[0] < 0 or u[1] < 0 or u[2] < 0 or u[0] >= n0 or u[1] >= n1 or u[2] >= n2:
                    continue  # off the map: no valid state
                gi = (u[0] * n1 + u[1]) * n2 + u[2]
                j = grid[gi]
            else:
                key = _key(u[0], u[1], u[2])
                h = _ht_find(keys, key)
                j = vals[h] if keys[h] == key else _EMPTY
            if j == _BAD:
                continue
            if j >= 0 and closed[j]:
                continue
            x0 = anchor[0] + u[0] * unit
            x1 = anchor[1] + u[1] * unit
            x2 = anchor[2] + u[2] * unit
            if snap:
                ec = np.sqrt((x0 - xi[0]) ** 2 + (x1 - xi[1]) ** 2 + (x2 - xi[2]) ** 2)
            else:
                ec = offlen[c] * st
            gn = G[i] + ec
            if j >= 0 and gn >= G[j]:
                continue
            generated += 1
            xt[0], xt[1], xt[2] = x0, x1, x2
            ct = 0.0
            if point:
                if j >= 0:
                    ct = CL[j]
                elif point_free(x0, x1, x2, rad, E):
                    ct = point_gap(x0, x1, x2, rad, E)
                else:
                    if dense:
                        grid[gi] = _BAD
                        if n_bad == bad.shape[0]:
                            bad = np.concatenate((bad, np.empty(n_bad, np.int64)))
                        bad[n_bad] = gi
                        n_bad += 1
                    else:
                        keys[h] = key
                        vals[h] = _BAD
                        n_keys += 1
                        if 2 * n_keys > keys.shape[0]:
                            keys, vals = _ht_grow(keys, vals)
                    continue
                if ec >= safe + ct and not _edge_point(xi, xt, E, rad, tol):
                    continue
                qn[0], qn[1], qn[2] = x0, x1, x2
            elif not realize(xt, Q[i], qn, M, E, F, P, C):
                if j < 0 and M.info[0] != 2.0:  # state invalid for every parent (no IK branch)
                    if dense:
                        grid[gi] = _BAD
                        if n_bad == bad.shape[0]:
                            bad = np.concatenate((bad, np.empty(n_bad, np.int64)))
                        bad[n_bad] = gi
                        n_bad += 1
                    else:
                        keys[h] = key
                        vals[h] = _BAD
                        n_keys += 1
                        if 2 * n_keys > keys.shape[0]:
                            keys, vals = _ht_grow(keys, vals)
                continue
            elif not edge_ok(Q[i], qn, M, E, F, P, C, tol):
                continue
            if j < 0:
                if nn >= cap:
                    cap *= 2
                    X = np.concatenate((X, np.empty((cap - X.shape[0], 3))))
                    Q = np.concatenate((Q, np.empty((cap - Q.shape[0], dof))))
                    U = np.concatenate((U, np.empty((cap - U.shape[0], 3), np.int64)))
                    G = np.concatenate((G, np.empty(cap - G.shape[0])))
                    par = np.concatenate((par, np.empty(cap - par.shape[0], np.int64)))
                    closed = np.concatenate((closed, np.zeros(cap - closed.shape[0], np.bool_)))
                    CL = np.concatenate((CL, np.empty(cap - CL.shape[0])))
                j = nn
                nn += 1
                X[j] = xt
                U[j] = u
                CL[j] = ct
                if dense:
                    grid[gi] = j
                else:
                    keys[h] = key
                    vals[h] = j
                    n_keys += 1
            Q[j] = qn
            G[j] = gn
            par[j] = i
            if hsize + 1 >= hcap:
                hcap *= 2
                hf = np.concatenate((hf, np.empty(hcap - hf.shape[0])))
                hn = np.concatenate((hn, np.empty(hcap - hn.shape[0], np.int64)))
            if w_g > 0.0:
                hg = _octile(x0 - xg[0], x1 - xg[1], x2 - xg[2])
            else:
                hg = np.sqrt((x0 - xg[0]) ** 2 + (x1 - xg[1]) ** 2 + (x2 - xg[2]) ** 2)
            hsize = _push(hf, hn, hsize, w_g * gn * (1.0 - TIE) + hg, j)
            if not dense and 2 * n_keys > keys.shape[0]:
                keys, vals = _ht_grow(keys, vals)
    out_stats[0] = expanded
    out_stats[1] = generated
    out_stats[2] = best
    out_stats[3] = 1.0 if found else 0.0
    out_stats[4] = stop
    if dense:  # hand the index back clean
        for t in range(n_bad):
            grid[bad[t]] = _EMPTY
        for t in range(2, nn):
            grid[(U[t, 0] * n1 + U[t, 1]) * n2 + U[t, 2]] = _EMPTY
    if not found:
        return np.empty((0, 3)), np.empty((0, dof))
    k = 0
    j = 1
    while j >= 0:
        k += 1
        j = par[j]
    PX = np.empty((k, 3))
    PQ = np.empty((k, dof))
    j = 1
    for t in range(k - 1, -1, -1):
        PX[t] = X[j]
        PQ[t] = Q[j]
        j = par[j]
    return PX, PQ
