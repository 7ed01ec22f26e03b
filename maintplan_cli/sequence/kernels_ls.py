"""Compiled kernels of the precedence-aware local search (numba, cached on disk).

A path ``p`` is a permutation of ``0 .. n-1`` with ``p[0] = 0`` and ``p[n-1] = n-1`` fixed.
The neighbourhood is the *path-preserving 3-exchange* of SOP-3-exchange (Gambardella and
Dorigo, 2000): two adjacent segments ``p[i+1..j]`` and ``p[j+1..k]`` swap places, keeping
their orientation, so asymmetric costs inside the segments do not change. Or-opt (moving
a segment of 1-3 nodes) is the special case of a short segment. Feasibility is checked by
labelling: the nodes of the first segment carry the current stamp and a node of the second
segment may move in front of it only if none of its *direct* predecessors carries the
stamp; the first conflict ends the extension of the second segment (every longer one
contains it), which also makes checking transitive precedences unnecessary.
"""

from __future__ import annotations

import numpy as np
from numba import njit

EPS = 1e-9


@njit(cache=True)
def path_cost(c, p):
    """Sum of ``c[p[t], p[t+1]]``."""
    s = 0.0
    for t in range(len(p) - 1):
        s += c[p[t], p[t + 1]]
    return s


@njit(cache=True)
def nearest_neighbour(c, ptr, idx, start, greedy_k, seed):
    """Precedence-respecting nearest neighbour from ``start``; ``greedy_k > 1`` picks at random
    among the ``greedy_k`` cheapest available nodes (randomised restarts)."""
    n = c.shape[0]
    if seed >= 0:
        np.random.seed(seed)
    missing = np.empty(n, dtype=np.int64)
    for j in range(n):
        missing[j] = ptr[j + 1] - ptr[j]
    # successors, to decrement the missing-predecessor counters
    succ_cnt = np.zeros(n + 1, dtype=np.int64)
    for j in range(n):
        for t in range(ptr[j], ptr[j + 1]):
            succ_cnt[idx[t] + 1] += 1
    sptr = np.cumsum(succ_cnt)
    sidx = np.empty(sptr[n], dtype=np.int64)
    fill = sptr[:-1].copy()
    for j in range(n):
        for t in range(ptr[j], ptr[j + 1]):
            i = idx[t]
            sidx[fill[i]] = j
            fill[i] += 1
    visited = np.zeros(n, dtype=np.bool_)
    p = np.empty(n, dtype=np.int64)
    p[0] = start
    visited[start] = True
    for t in range(sptr[start], sptr[start + 1]):
        missing[sidx[t]] -= 1
    cand_c = np.empty(n)
    cand_j = np.empty(n, dtype=np.int64)
    for step in range(1, n):
        cur = p[step - 1]
        m = 0
        for j in range(n):
            if not visited[j] and missing[j] == 0:
                cand_c[m] = c[cur, j]
                cand_j[m] = j
                m += 1
        if m == 0:
            return p[:step]
        order = np.argsort(cand_c[:m])
        pick = 0
        if greedy_k > 1:
            pick = np.random.randint(0, min(greedy_k, m))
        nxt = cand_j[order[pick]]
        p[step] = nxt
        visited[nxt] = True
        for t in range(sptr[nxt], sptr[nxt + 1]):
            missing[sidx[t]] -= 1
    return p


@njit(cache=True)
def three_exchange(c, p, ptr, idx, mark, lo, hi, buf):
    """First-improvement path-preserving 3-exchange until no move improves.

    Only moves whose three broken arcs lie in positions ``lo .. hi`` are tried (the whole
    path for ``lo = 0, hi = n-1``). ``p`` is changed in place; returns the total gain.
    """
    n = len(p)
    hi = min(hi, n - 1)
    gain = 0.0
    stamp = mark.max() + 1
    i = lo
    while i <= hi - 3:
        a = p[i]
        a1 = p[i + 1]
        moved = False
        stamp += 1
        for j in range(i + 1, hi - 1):
            pj = p[j]
            mark[pj] = stamp
            pj1 = p[j + 1]
            base = c[a, a1] + c[pj, pj1]
            add = c[a, pj1]
            for k in range(j + 1, hi):
                b = p[k]
                conflict = False
                for t in range(ptr[b], ptr[b + 1]):
                    if mark[idx[t]] == stamp:
                        conflict = True
                        break
                if conflict:
                    break
                bk1 = p[k + 1]
                d = add + c[b, a1] + c[pj, bk1] - base - c[b, bk1]
                if d < -EPS:
                    # p[i+1..k] <- p[j+1..k] + p[i+1..j]
                    m1 = j - i
                    for t in range(m1):
                        buf[t] = p[i + 1 + t]
                    for t in range(k - j):
                        p[i + 1 + t] = p[j + 1 + t]
                    for t in range(m1):
                        p[i + 1 + (k - j) + t] = buf[t]
                    gain -= d
                    moved = True
                    break
            if moved:
                break
        if not moved:
            i += 1
        else:
            i = max(lo, i - 1)
    return gain


@njit(cache=True)
def shuffle_window(p, s, length, ptr, idx, inwin, missing):
    """Replace ``p[s:s+length]`` by a random order of the same nodes that keeps precedences."""
    for t in range(length):
        inwin[p[s + t]] = True
    for t in range(length):
        b = p[s + t]
        cnt = 0
        for q in range(ptr[b], ptr[b + 1]):
            if inwin[idx[q]]:
                cnt += 1
        missing[b] = cnt
    nodes = p[s:s + length].copy()
    left = length
    for t in range(length):
        # pick a random available node among the remaining ones
        m = 0
        for q in range(left):
            if missing[nodes[q]] == 0:
                m += 1
        r = np.random.randint(0, m)
        for q in range(left):
            if missing[nodes[q]] == 0:
                if r == 0:
                    b = nodes[q]
                    nodes[q] = nodes[left - 1]
                    left -= 1
                    break
                r -= 1
        p[s + t] = b
        inwin[b] = False
        # nodes whose predecessor b was: one fewer missing
        for q in range(left):
            x = nodes[q]
            for u in range(ptr[x], ptr[x + 1]):
                if idx[u] == b:
                    missing[x] -= 1


@njit(cache=True)
def double_bridge(p, s, la, lb, lc, ptr, idx, mark, stamp, buf):
    """X A B C Y -> X C B A Y for A = p[s:s+la], B, C following; False (p unchanged) when a
    precedence from an earlier to a later segment forbids it."""
    for t in range(s, s + la):
        mark[p[t]] = stamp
    for t in range(s + la, s + la + lb):
        b = p[t]
        for q in range(ptr[b], ptr[b + 1]):
            if mark[idx[q]] == stamp:
                return False
    for t in range(s + la, s + la + lb):
        mark[p[t]] = stamp
    for t in range(s + la + lb, s + la + lb + lc):
        b = p[t]
        for q in range(ptr[b], ptr[b + 1]):
            if mark[idx[q]] == stamp:
                return False
    m = 0
    for t in range(s + la + lb, s + la + lb + lc):
        buf[m] = p[t]
        m += 1
    for t in range(s + la, s + la + lb):
        buf[m] = p[t]
        m += 1
    for t in range(s, s + la):
        buf[m] = p[t]
        m += 1
    for t in range(m):
        p[s + t] = buf[t]
    return True


@njit(cache=True)
def iterated_local_search(c, cur, best, ptr, idx, kicks, seed, kick_len, restart_after):
    """Iterated local search: a random local double bridge (``X A B C Y -> X C B A Y`` within
    ``3 .. kick_len + 2`` positions; a random precedence-feasible shuffle of a short window when
    no feasible bridge is found), then 3-exchange down to a local optimum; the new path is
    accepted when it is not worse, and after ``restart_after`` rejected kicks in a row the
    search goes back to the best path. ``cur`` and ``best`` are
    updated in place; returns ``(cost(cur), cost(best))``."""
    np.random.seed(seed)
    n = len(cur)
    mark = np.zeros(n, dtype=np.int64)
    buf = np.empty(n, dtype=np.int64)
    inwin = np.zeros(n, dtype=np.bool_)
    missing = np.zeros(n, dtype=np.int64)
    three_exchange(c, cur, ptr, idx, mark, 0, n - 1, buf)
    cur_cost = path_cost(c, cur)
    best_cost = path_cost(c, best)
    if cur_cost < best_cost - EPS:
        best[:] = cur
        best_cost = cur_cost
    trial = cur.copy()
    inner = n - 2
    if inner < 2:
        return cur_cost, best_cost
    stall = 0
    for _it in range(kicks):
        trial[:] = cur
        ok = False
        for _ in range(20):
            length = min(inner, 3 + np.random.randint(0, kick_len))
            s = 1 + np.random.randint(0, inner - length + 1)
            la = 1 + np.random.randint(0, length - 2)
            lb = 1 + np.random.randint(0, length - la - 1)
            lc = length - la - lb
            stamp = mark.max() + 1
            if double_bridge(trial, s, la, lb, lc, ptr, idx, mark, stamp, buf):
                ok = True
                break
        if not ok:
            length = min(inner, 3 + np.random.randint(0, 8))
            s = 1 + np.random.randint(0, inner - length + 1)
            shuffle_window(trial, s, length, ptr, idx, inwin, missing)
        three_exchange(c, trial, ptr, idx, mark, 0, n - 1, buf)
        tc = path_cost(c, trial)
        if tc <= cur_cost + EPS:
            if tc < cur_cost - EPS:
                stall = 0
            cur[:] = trial
            cur_cost = tc
            if tc < best_cost - EPS:
                best[:] = trial
                best_cost = tc
        else:
            stall += 1
        if stall > restart_after:
            cur[:] = best
            cur_cost = best_cost
            stall = 0
    return cur_cost, best_cost
