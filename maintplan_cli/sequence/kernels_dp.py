"""Compiled kernels of the bounded dynamic programme (numba, cached on disk).

States are ``(mask, last)``: ``mask`` the set of visited nodes as bits of an int64 (so at
most 63 nodes), ``last`` the node the path ends at. Layer t holds the states with t visited
nodes; a state expands only to nodes whose predecessors are all in ``mask`` (the
precedence-feasible ideals), duplicates are merged keeping the cheapest ``g``, and a child
survives only when ``g + h < ub`` (Bellman's recursion with bounding).
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True)
def completion_bound(c, cr, u, v, mask, last, n, in_order, out_order, rin_order, rout_order):
    """Lower bound on the cost from ``last`` through every unvisited node to node ``n-1``.

    Every unvisited node (and the end) is entered once from ``last`` or another unvisited
    node, and every unvisited node (and ``last``) is left once towards an unvisited node or
    the end; each sum of cheapest such arcs bounds the remaining path. The same sums over the
    reduced costs ``cr`` of the assignment relaxation, plus the dual potentials ``u`` of the
    sources and ``v`` of the targets, bound it too (additive bounding); the largest is
    returned. ``in_order[j]`` / ``out_order[i]`` list the nodes by increasing ``c[., j]`` /
    ``c[i, .]``, ``rin_order`` / ``rout_order`` the same for ``cr``.
    """
    end = n - 1
    s_in = 0.0
    s_out = 0.0
    r_in = 0.0
    r_out = 0.0
    duals = 0.0
    for j in range(1, n):
        if j < end and (mask >> j) & 1:
            continue
        duals += v[j]
        for t in range(n):
            i = in_order[j, t]
            if i == last or (i != end and i != j and not ((mask >> i) & 1)):
                s_in += c[i, j]
                break
        for t in range(n):
            i = rin_order[j, t]
            if i == last or (i != end and i != j and not ((mask >> i) & 1)):
                r_in += cr[i, j]
                break
    for i in range(n - 1):
        if i != last and (mask >> i) & 1:
            continue
        duals += u[i]
        for t in range(n):
            w = out_order[i, t]
            if w == end or (w != i and not ((mask >> w) & 1)):
                s_out += c[i, w]
                break
        for t in range(n):
            w = rout_order[i, t]
            if w == end or (w != i and not ((mask >> w) & 1)):
                r_out += cr[i, w]
                break
    return max(max(s_in, s_out), duals + max(r_in, r_out))


@njit(cache=True)
def _hash(mask, last, cap):
    h = (mask * np.int64(-7046029254386353131)) ^ (last * np.int64(0x9E3779B1))
    h ^= h >> 29
    return h & (cap - 1)


@njit(cache=True)
def expand_layer(c, predm, masks, lasts, gs, ub, bd, use_bound, max_states, max_generated):
    """Children of one layer: returns ``(masks, lasts, gs, parents, generated, overflow)``.

    ``predm[j]`` is the bit set of node j's direct predecessors; ``bd`` the bound data
    ``(cr, u, v, in_order, out_order, rin_order, rout_order)``. Children with
    ``g + bound >= ub`` are dropped (``use_bound`` False drops nothing but the ``ub`` test on
    ``g`` itself). ``overflow`` is 1 when more than ``max_states`` children survive, 2 when more
    than ``max_generated`` are generated (the caller's work budget, from the time left).
    """
    n = c.shape[0]
    end = n - 1
    cr, u, v, in_order, out_order, rin_order, rout_order = bd
    cap = 1024
    while cap < 4 * len(masks):
        cap *= 2
    km = np.full(cap, -1, dtype=np.int64)
    kl = np.zeros(cap, dtype=np.int64)
    kg = np.zeros(cap)
    kp = np.zeros(cap, dtype=np.int64)
    size = 0
    generated = 0
    for s in range(len(masks)):
        mask = masks[s]
        last = lasts[s]
        g0 = gs[s]
        for j in range(1, end):
            if (mask >> j) & 1:
                continue
            if (predm[j] & ~mask) != 0:
                continue
            g = g0 + c[last, j]
            if g >= ub:
                continue
            nm = mask | (np.int64(1) << j)
            generated += 1
            if generated > max_generated:
                return masks[:0], lasts[:0], gs[:0], lasts[:0], generated, 2
            h = _hash(nm, j, cap)
            while km[h] != -1 and not (km[h] == nm and kl[h] == j):
                h = (h + 1) & (cap - 1)
            if km[h] != -1:
                if g < kg[h]:
                    kg[h] = g
                    kp[h] = s
                continue
            if use_bound and g + completion_bound(c, cr, u, v, nm, j, n, in_order, out_order, rin_order, rout_order) >= ub:
                continue
            km[h] = nm
            kl[h] = j
            kg[h] = g
            kp[h] = s
            size += 1
            if size > max_states:
                return masks[:0], lasts[:0], gs[:0], lasts[:0], generated, 1
            if 2 * size > cap:
                # grow the table and re-insert
                ncap = cap * 2
                nkm = np.full(ncap, -1, dtype=np.int64)
                nkl = np.zeros(ncap, dtype=np.int64)
                nkg = np.zeros(ncap)
                nkp = np.zeros(ncap, dtype=np.int64)
                for q in range(cap):
                    if km[q] != -1:
                        hh = _hash(km[q], kl[q], ncap)
                        while nkm[hh] != -1:
                            hh = (hh + 1) & (ncap - 1)
                        nkm[hh] = km[q]
                        nkl[hh] = kl[q]
                        nkg[hh] = kg[q]
                        nkp[hh] = kp[q]
                km, kl, kg, kp, cap = nkm, nkl, nkg, nkp, ncap
    om = np.empty(size, dtype=np.int64)
    ol = np.empty(size, dtype=np.int64)
    og = np.empty(size)
    op = np.empty(size, dtype=np.int64)
    m = 0
    for q in range(cap):
        if km[q] != -1:
            om[m] = km[q]
            ol[m] = kl[q]
            og[m] = kg[q]
            op[m] = kp[q]
            m += 1
    return om, ol, og, op, generated, 0


@njit(cache=True)
def layer_bound(c, masks, lasts, gs, bd):
    """min over states of g + completion bound (a lower bound on every path through them)."""
    n = c.shape[0]
    cr, u, v, in_order, out_order, rin_order, rout_order = bd
    best = np.inf
    for s in range(len(masks)):
        f = gs[s] + completion_bound(c, cr, u, v, masks[s], lasts[s], n, in_order, out_order, rin_order, rout_order)
        if f < best:
            best = f
    return best
