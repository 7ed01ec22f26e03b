"""Compiled kernels shared by the heuristics: path cost, successor lists, nearest neighbour."""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True)
def path_cost(c, p):
    """Sum of ``c[p[t], p[t+1]]``."""
    s = 0.0
    for t in range(len(p) - 1):
        s += c[p[t], p[t + 1]]
    return s


@njit(cache=True)
def successors(ptr, idx, n):
    """Direct successors in CSR form from the predecessor lists ``(ptr, idx)``."""
    cnt = np.zeros(n + 1, dtype=np.int64)
    for j in range(n):
        for t in range(ptr[j], ptr[j + 1]):
            cnt[idx[t] + 1] += 1
    sptr = np.cumsum(cnt)
    sidx = np.empty(sptr[n], dtype=np.int64)
    fill = sptr[:-1].copy()
    for j in range(n):
        for t in range(ptr[j], ptr[j + 1]):
            i = idx[t]
            sidx[fill[i]] = j
            fill[i] += 1
    return sptr, sidx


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
    sptr, sidx = successors(ptr, idx, n)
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
