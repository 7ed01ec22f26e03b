"""Compiled A* over ``(visited set, last node)`` states, the paper's sequencing search (§III.C).

One kernel serves the three heuristics (``kind`` 0 = zero/Dijkstra, 1 = nearest unvisited
neighbour, 2 = minimum spanning tree); states are merged in a hash table keyed by
``(mask, last)`` and a state is re-opened only when reached with a smaller ``g``.
"""

from __future__ import annotations

import time

import numba
import numpy as np
from numba import njit

from maintplan_cli.codes import STOP_FOUND, STOP_INFEASIBLE, STOP_STATES, STOP_TIME


@njit(cache=True)
def past(deadline):
    """True once time.perf_counter() exceeds ``deadline`` (its own function: the clock read
    leaves compiled code, about 1 us)."""
    with numba.objmode(t="float64"):
        t = time.perf_counter()
    return t > deadline


@njit(cache=True)
def heuristic(c, sym, predm, mask, last, n, kind, inr, key):
    """Admissible, consistent estimate of the cost from ``last`` through the unvisited nodes.

    kind 1 (A*-NN): the cheapest arc from ``last`` to an unvisited node whose predecessors are
    done (the next arc must be one of them). kind 2 (A*-MST): that arc, plus a minimum spanning
    tree of the unvisited nodes under ``sym = min(c_ij, c_ji)`` (the rest of the path is a
    spanning path of them), plus the cheapest arc from an unvisited node to the end.
    """
    end = n - 1
    if kind == 0 or last == end:
        return 0.0
    m = 0
    first = np.inf
    to_end = np.inf
    for j in range(1, end):
        if (mask >> j) & 1:
            continue
        inr[m] = j
        m += 1
        if (predm[j] & ~mask) == 0 and c[last, j] < first:
            first = c[last, j]
        if c[j, end] < to_end:
            to_end = c[j, end]
    if m == 0:
        return c[last, end]
    if kind == 1:
        return first
    # Prim over inr[:m]
    for t in range(m):
        key[t] = np.inf
    key[0] = 0.0
    total = 0.0
    for _ in range(m):
        u = -1
        best = np.inf
        for t in range(m):
            if key[t] >= 0.0 and key[t] < best:
                best = key[t]
                u = t
        if u < 0:
            return np.inf
        total += best
        key[u] = -1.0
        a = inr[u]
        for t in range(m):
            if key[t] >= 0.0:
                w = sym[a, inr[t]]
                if w < key[t]:
                    key[t] = w
    return first + total + to_end


@njit(cache=True)
def _push(hf, hg, hs, size, f, g, s):
    i = size
    hf[i] = f
    hg[i] = g
    hs[i] = s
    while i > 0:
        p = (i - 1) // 2
        if hf[p] < hf[i] or (hf[p] == hf[i] and hg[p] >= hg[i]):
            break
        hf[p], hf[i] = hf[i], hf[p]
        hg[p], hg[i] = hg[i], hg[p]
        hs[p], hs[i] = hs[i], hs[p]
        i = p
    return size + 1


@njit(cache=True)
def _pop(hf, hg, hs, size):
    f, g, s = hf[0], hg[0], hs[0]
    size -= 1
    hf[0], hg[0], hs[0] = hf[size], hg[size], hs[size]
    i = 0
    while True:
        a = 2 * i + 1
        b = a + 1
        m = i
        if a < size and (hf[a] < hf[m] or (hf[a] == hf[m] and hg[a] > hg[m])):
            m = a
        if b < size and (hf[b] < hf[m] or (hf[b] == hf[m] and hg[b] > hg[m])):
            m = b
        if m == i:
            break
        hf[m], hf[i] = hf[i], hf[m]
        hg[m], hg[i] = hg[i], hg[m]
        hs[m], hs[i] = hs[i], hs[m]
        i = m
    return f, g, s, size


@njit(cache=True)
def _hash(mask, last, cap):
    h = (mask * np.int64(-7046029254386353131)) ^ (last * np.int64(0x9E3779B1))
    return (h ^ (h >> 29)) & (cap - 1)


@njit(cache=True)
def _rehash(smask, slast, nstates, cap):
    """The open-addressing table (``cap`` slots, a power of 2) of the first ``nstates`` states."""
    tm = np.full(cap, -1, dtype=np.int64)
    for t in range(nstates):
        h = _hash(smask[t], slast[t], cap)
        while tm[h] != -1:
            h = (h + 1) & (cap - 1)
        tm[h] = t
    return tm


@njit(cache=True)
def _grown_i(a, n):
    b = np.empty(n, dtype=np.int64)
    b[: len(a)] = a
    return b


@njit(cache=True)
def _grown_f(a, n):
    b = np.empty(n)
    b[: len(a)] = a
    return b


@njit(cache=True)
def astar(c, predm, kind, max_states, deadline, clock_every):
    """A* from ``({0}, 0)`` to ``(all, n-1)``; returns ``(path, cost, expanded, generated, stop)``.

    ``path`` is empty unless ``stop`` is STOP_FOUND: STOP_INFEASIBLE (no feasible path),
    STOP_STATES (more than ``max_states`` states) or STOP_TIME (``deadline``, a
    time.perf_counter() value, passed; <= 0 for none; the clock is read every
    ``clock_every`` expansions). The state arrays, the table and the heap start small and
    double when full (allocating for ``max_states`` up front took 0.15 s of a 0.01 s limit).
    """
    n = c.shape[0]
    end = n - 1
    sym = np.minimum(c, c.T)
    scap = min(max_states, 1 << 12)
    cap = 1 << 13
    while cap < 2 * scap:
        cap *= 2
    tm = np.full(cap, -1, dtype=np.int64)  # table: state id per slot
    smask = np.empty(scap + 1, dtype=np.int64)
    slast = np.empty(scap + 1, dtype=np.int64)
    sg = np.empty(scap + 1)
    spar = np.empty(scap + 1, dtype=np.int64)
    closed = np.zeros(scap + 1, dtype=np.bool_)
    hcap = 4 * scap + 16
    hf = np.empty(hcap)
    hg = np.empty(hcap)
    hs = np.empty(hcap, dtype=np.int64)
    inr = np.empty(n, dtype=np.int64)
    key = np.empty(n)
    full = (np.int64(1) << end) - 1
    nstates = 1
    smask[0] = 1
    slast[0] = 0
    sg[0] = 0.0
    spar[0] = -1
    hsize = _push(hf, hg, hs, 0, heuristic(c, sym, predm, 1, 0, n, kind, inr, key), 0.0, 0)
    expanded = 0
    generated = 0
    while hsize > 0:
        f, g, s, hsize = _pop(hf, hg, hs, hsize)
        if closed[s] or g > sg[s]:
            continue
        closed[s] = True
        mask = smask[s]
        last = slast[s]
        if last == end:
            path = np.empty(n, dtype=np.int64)
            k = n - 1
            while s >= 0:
                path[k] = slast[s]
                s = spar[s]
                k -= 1
            return path, g, expanded, generated, STOP_FOUND
        expanded += 1
        if deadline > 0.0 and (expanded == 1 or expanded % clock_every == 0) and past(deadline):
            return np.empty(0, dtype=np.int64), np.inf, expanded, generated, STOP_TIME
        if mask == full:
            cands = np.array([end], dtype=np.int64)
        else:
            cands = np.arange(1, end)
        for j in cands:
            if j != end and ((mask >> j) & 1 or (predm[j] & ~mask) != 0):
                continue
            ng = g + c[last, j]
            nm = mask if j == end else mask | (np.int64(1) << j)
            h = _hash(nm, j, cap)
            while tm[h] != -1 and not (smask[tm[h]] == nm and slast[tm[h]] == j):
                h = (h + 1) & (cap - 1)
            generated += 1
            t = tm[h]
            if t == -1:
                if nstates >= max_states:
                    return np.empty(0, dtype=np.int64), np.inf, expanded, generated, STOP_STATES
                if nstates >= scap:  # the state arrays and the table double
                    scap = min(2 * scap, max_states)
                    smask = _grown_i(smask, scap + 1)
                    slast = _grown_i(slast, scap + 1)
                    spar = _grown_i(spar, scap + 1)
                    sg = _grown_f(sg, scap + 1)
                    cl = np.zeros(scap + 1, dtype=np.bool_)
                    cl[: len(closed)] = closed
                    closed = cl
                    while cap < 2 * scap:
                        cap *= 2
                    tm = _rehash(smask, slast, nstates, cap)
                    h = _hash(nm, j, cap)
                    while tm[h] != -1:
                        h = (h + 1) & (cap - 1)
                t = nstates
                nstates += 1
                tm[h] = t
                smask[t] = nm
                slast[t] = j
            elif ng >= sg[t]:
                continue
            sg[t] = ng
            spar[t] = s
            closed[t] = False
            if hsize >= hcap:  # the heap doubles
                hcap *= 2
                hf = _grown_f(hf, hcap)
                hg = _grown_f(hg, hcap)
                hs = _grown_i(hs, hcap)
            hsize = _push(hf, hg, hs, hsize, ng + heuristic(c, sym, predm, nm, j, n, kind, inr, key), ng, t)
    return np.empty(0, dtype=np.int64), np.inf, expanded, generated, STOP_INFEASIBLE
