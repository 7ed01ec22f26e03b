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

from maintplan_cli.sequence.kernels_nn import path_cost, successors

EPS = 1e-9


@njit(cache=True)
def _apply(p, pos, i, j, k, buf):
    """p[i+1..k] <- p[j+1..k] + p[i+1..j]; positions updated."""
    m1 = j - i
    for t in range(m1):
        buf[t] = p[i + 1 + t]
    for t in range(k - j):
        p[i + 1 + t] = p[j + 1 + t]
    for t in range(m1):
        p[i + 1 + (k - j) + t] = buf[t]
    for t in range(i + 1, k + 1):
        pos[p[t]] = t


@njit(cache=True)
def descent(c, p, pos, ptr, idx, sptr, sidx, mark, buf, stack, queued, top, maxseg):
    """Path-preserving 3-exchange descent driven by a stack of *dirty* nodes.

    A move breaks the arcs leaving positions i < j < k and moves segment ``p[j+1..k]`` in
    front of ``p[i+1..j]``. Only moves that break an arc which changed since the last local
    optimum can have become improving, so for each dirty node x (at position q) the moves
    with q = i, q = j or q = k are tried; an improving move is applied at once and the tails
    of its three new arcs become dirty. ``stack[:top]`` holds the dirty nodes (``queued``
    flags them). The shorter of the two segments has at most ``maxseg`` nodes (``maxseg`` >= n:
    the full neighbourhood; small values give Or-opt-like moves at O(n * maxseg) per node).
    Returns the gain.
    """
    n = len(p)
    last = n - 2  # k <= n-2: the end never moves
    gain = 0.0
    stamp = mark.max()
    while top > 0:
        top -= 1
        x = stack[top]
        queued[x] = False
        q = pos[x]
        if q > last:
            continue
        best_i = -1
        # role i = q
        stamp += 1
        a = p[q]
        a1 = p[q + 1]
        for j in range(q + 1, last):
            pj = p[j]
            mark[pj] = stamp
            pj1 = p[j + 1]
            base = c[a, a1] + c[pj, pj1]
            add = c[a, pj1]
            kend = last + 1 if j - q <= maxseg else min(last + 1, j + 1 + maxseg)
            for k in range(j + 1, kend):
                b = p[k]
                bad = False
                for t in range(ptr[b], ptr[b + 1]):
                    if mark[idx[t]] == stamp:
                        bad = True
                        break
                if bad:
                    break
                if add + c[b, a1] + c[pj, p[k + 1]] - base - c[b, p[k + 1]] < -EPS:
                    best_i, best_j, best_k = q, j, k
                    break
            if best_i >= 0:
                break
        # role j = q
        if best_i < 0 and 1 <= q < last:
            stamp += 1
            pq = p[q]
            pq1 = p[q + 1]
            for i in range(q - 1, -1, -1):
                mark[p[i + 1]] = stamp
                a = p[i]
                a1 = p[i + 1]
                base = c[a, a1] + c[pq, pq1]
                add = c[a, pq1]
                kend = last + 1 if q - i <= maxseg else min(last + 1, q + 1 + maxseg)
                for k in range(q + 1, kend):
                    b = p[k]
                    bad = False
                    for t in range(ptr[b], ptr[b + 1]):
                        if mark[idx[t]] == stamp:
                            bad = True
                            break
                    if bad:
                        break
                    if add + c[b, a1] + c[pq, p[k + 1]] - base - c[b, p[k + 1]] < -EPS:
                        best_i, best_j, best_k = i, q, k
                        break
                if best_i >= 0:
                    break
        # role k = q
        if best_i < 0 and q >= 2:
            stamp += 1
            s2 = stamp  # marks seg2 = p[j+1..q], growing as j decreases
            b = p[q]
            bk1 = p[q + 1]
            for j in range(q - 1, 0, -1):
                mark[p[j + 1]] = s2
                pj = p[j]
                pj1 = p[j + 1]
                base = c[pj, pj1] + c[b, bk1]
                add = c[pj, bk1]
                iend = -1 if q - j <= maxseg else max(-1, j - 1 - maxseg)
                for i in range(j - 1, iend, -1):
                    u = p[i + 1]  # joins seg1 = p[i+1..j]
                    bad = False
                    for t in range(sptr[u], sptr[u + 1]):
                        if mark[sidx[t]] == s2:
                            bad = True
                            break
                    if bad:
                        break
                    a = p[i]
                    if add + c[a, pj1] + c[b, u] - base - c[a, u] < -EPS:
                        best_i, best_j, best_k = i, j, q
                        break
                if best_i >= 0:
                    break
        if best_i >= 0:
            i, j, k = best_i, best_j, best_k
            d = (c[p[i], p[j + 1]] + c[p[k], p[i + 1]] + c[p[j], p[k + 1]]
                 - c[p[i], p[i + 1]] - c[p[j], p[j + 1]] - c[p[k], p[k + 1]])
            tails_i, tails_k, tails_j = p[i], p[k], p[j]
            _apply(p, pos, i, j, k, buf)
            gain -= d
            for y in (x, tails_i, tails_k, tails_j):
                if not queued[y]:
                    queued[y] = True
                    stack[top] = y
                    top += 1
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
def _push_all(p, stack, queued):
    n = len(p)
    for t in range(n):
        stack[t] = p[n - 1 - t]
        queued[p[n - 1 - t]] = True
    return n


@njit(cache=True)
def iterated_local_search(c, cur, best, ptr, idx, kicks, seed, kick_len, restart_after, slack, maxseg, polish, p_shuffle):
    """Iterated local search: a random local double bridge (``X A B C Y -> X C B A Y`` within
    ``3 .. kick_len + 2`` positions), or with probability ``p_shuffle`` (and when no feasible
    bridge is found) a random precedence-feasible shuffle of a short window, then the dirty-node 3-exchange :func:`descent` (shorter segment
    at most ``maxseg`` nodes; a new best is polished with the full neighbourhood). A path is
    accepted when it is at most ``slack * best`` worse; after ``restart_after`` rejected kicks
    in a row the search goes back to the best path. ``cur`` and ``best`` are updated in place;
    returns ``(cost(cur), cost(best))``."""
    np.random.seed(seed)
    n = len(cur)
    mark = np.zeros(n, dtype=np.int64)
    buf = np.empty(n, dtype=np.int64)
    inwin = np.zeros(n, dtype=np.bool_)
    missing = np.zeros(n, dtype=np.int64)
    stack = np.empty(n, dtype=np.int64)
    queued = np.zeros(n, dtype=np.bool_)
    sptr, sidx = successors(ptr, idx, n)
    pos = np.empty(n, dtype=np.int64)
    for t in range(n):
        pos[cur[t]] = t
    descent(c, cur, pos, ptr, idx, sptr, sidx, mark, buf, stack, queued, _push_all(cur, stack, queued), n)
    cur_cost = path_cost(c, cur)
    best_cost = path_cost(c, best)
    if cur_cost < best_cost - EPS:
        best[:] = cur
        best_cost = cur_cost
    trial = cur.copy()
    tpos = pos.copy()
    inner = n - 2
    if inner < 3:
        return cur_cost, best_cost
    stall = 0
    for _it in range(kicks):
        trial[:] = cur
        ok = False
        s = 1
        length = 3
        la = lb = lc = 1
        tries = 20 if np.random.random() >= p_shuffle else 0
        for _ in range(tries):
            length = min(inner, 3 + np.random.randint(0, kick_len))
            s = 1 + np.random.randint(0, inner - length + 1)
            la = 1 + np.random.randint(0, length - 2)
            lb = 1 + np.random.randint(0, length - la - 1)
            lc = length - la - lb
            if double_bridge(trial, s, la, lb, lc, ptr, idx, mark, mark.max() + 1, buf):
                ok = True
                break
        if not ok:
            length = min(inner, 3 + np.random.randint(0, 8))
            s = 1 + np.random.randint(0, inner - length + 1)
            shuffle_window(trial, s, length, ptr, idx, inwin, missing)
        for t in range(s, s + length):
            tpos[trial[t]] = t
        top = 0
        if ok:
            # only the four arcs X-C, C-B, B-A, A-Y changed: their tails are dirty
            for t in (s - 1, s - 1 + lc, s - 1 + lc + lb, s - 1 + length):
                y = trial[t]
                if not queued[y]:
                    queued[y] = True
                    stack[top] = y
                    top += 1
        else:
            for t in range(s - 1, s + length):
                y = trial[t]
                if not queued[y]:
                    queued[y] = True
                    stack[top] = y
                    top += 1
        descent(c, trial, tpos, ptr, idx, sptr, sidx, mark, buf, stack, queued, top, maxseg)
        tc = path_cost(c, trial)
        if polish and tc < best_cost - EPS and maxseg < n:
            descent(c, trial, tpos, ptr, idx, sptr, sidx, mark, buf, stack, queued, _push_all(trial, stack, queued), n)
            tc = path_cost(c, trial)
        if (slack >= 0 and tc <= cur_cost + EPS + slack * best_cost) or (slack < 0 and tc <= best_cost * (1 - slack) + EPS):
            if tc < cur_cost - EPS:
                stall = 0
            cur[:] = trial
            cur_cost = tc
            pos[:] = tpos
            if tc < best_cost - EPS:
                best[:] = trial
                best_cost = tc
        else:
            stall += 1
            trial[:] = cur
            tpos[:] = pos
        if stall > restart_after:
            cur[:] = best
            cur_cost = best_cost
            for t in range(n):
                pos[cur[t]] = t
            tpos[:] = pos
            stall = 0
    return cur_cost, best_cost
