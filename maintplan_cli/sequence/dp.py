"""Exact solver: bitmask dynamic programming over precedence-feasible states, with bounding.

Held-Karp's recursion ``g(S, j) = min_i g(S \\ {j}, i) + c[i, j]`` runs layer by layer (t
visited nodes), only over *ideals* of the precedence order (a node joins S only after all its
predecessors), and a state is kept only while ``g + h < UB``, with UB the cost of a known path
(the local search's) and ``h`` the completion bound of :func:`kernels_dp.completion_bound`.
Every complete path passes through exactly one state of each layer, so when the last layer
is reached the best completion is optimal; when it is empty the incumbent was optimal.

The ``(S, last)`` state space is also what the paper's A* searches; this is the breadth-first
form of it with duplicates merged and with pruning against an upper bound, which is what lets
20-30 node instances be proved.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from maintplan_cli.sequence.problem import Problem

MAX_NODES = 63  # masks are int64 bit sets
DEFAULT_MAX_STATES = 3_000_000  # per layer; about 100 MB for the hash table and the layer
FRONTIER_MAX = 50_000  # states: above this the reported bound is the root bound (saves time)
RATE_GUESS = 2e7  # children x nodes per second, before a layer has been timed (2 shared cores)


@dataclass
class Exact:
    """Outcome of an exact search.

    ``optimal`` is True when the search finished (``path`` is then optimal); otherwise
    ``path`` is the incumbent (or None) and ``lower_bound`` the bound proved so far.
    """

    path: np.ndarray | None
    cost: float
    optimal: bool
    lower_bound: float
    expanded: int = 0
    generated: int = 0
    reason: str = ""


def pred_masks(problem: Problem) -> np.ndarray:
    """``predm`` (n,) int64: bit i of ``predm[j]`` set when node i must precede node j."""
    predm = np.zeros(problem.n, dtype=np.int64)
    for j in range(problem.n):
        for i in np.nonzero(problem.before[:, j])[0]:
            predm[j] |= np.int64(1) << np.int64(i)
    return predm


def bound_data(problem: Problem) -> tuple:
    """``(cr, u, v, in_order, out_order, rin_order, rout_order)`` for ``completion_bound``."""
    from maintplan_cli.sequence.bounds import ap_duals

    c = problem.costs
    _, u, v, cr = ap_duals(problem)

    def orders(m):
        return (np.ascontiguousarray(np.argsort(m, axis=0, kind="stable").T),
                np.ascontiguousarray(np.argsort(m, axis=1, kind="stable")))

    return (cr, u, v, *orders(c), *orders(cr))


def root_bound(problem: Problem) -> float:
    """The completion bound from the start (at least the AP bound): a lower bound on any path."""
    from maintplan_cli.sequence import kernels_dp as K

    if problem.n > 1500:
        return 0.0
    bd = bound_data(problem)
    return float(K.completion_bound(problem.costs, bd[0], bd[1], bd[2], np.int64(1), 0, problem.n, *bd[3:]))


def solve_sequence_dp(
    problem: Problem,
    *,
    incumbent: np.ndarray | None = None,
    time_limit: float | None = None,
    max_states: int = DEFAULT_MAX_STATES,
    use_bound: bool = True,
) -> Exact:
    """Bounded bitmask DP; proves optimality when it finishes within the limits.

    Parameters
    ----------
    problem : Problem
        At most 63 nodes.
    incumbent : (n,) int, optional
        A feasible path whose cost is the initial upper bound (the tighter, the fewer states).
    time_limit : float, optional
        Seconds; checked between layers.
    max_states : int
        Give up (``optimal=False``) when a layer would keep more states.
    use_bound : bool
        False gives plain Held-Karp over the feasible ideals (pruned by the incumbent only).
    """
    from maintplan_cli.sequence import kernels_dp as K

    t0 = time.perf_counter()
    n = problem.n
    c = problem.costs
    if n > MAX_NODES:
        lb = root_bound(problem)
        return Exact(incumbent, _cost(problem, incumbent), False, lb, reason=f"more than {MAX_NODES} nodes")
    predm = pred_masks(problem)
    bd = bound_data(problem)
    inc_cost = _cost(problem, incumbent)
    # only strictly better paths are searched for: the incumbent already gives inc_cost
    ub = problem.big if incumbent is None else min(problem.big, inc_cost - 1e-9 * max(1.0, abs(inc_cost)))
    best_path = incumbent
    root = float(K.completion_bound(c, bd[0], bd[1], bd[2], np.int64(1), 0, n, *bd[3:]))
    masks = np.array([1], dtype=np.int64)
    lasts = np.array([0], dtype=np.int64)
    gs = np.zeros(1)
    layers: list[tuple[np.ndarray, np.ndarray]] = [(lasts, np.array([-1], dtype=np.int64))]
    expanded = generated = 0
    rate = RATE_GUESS / n  # each child costs one O(n) bound
    measured = 0.0
    for _t in range(1, n - 1):
        budget = 2**62
        if time_limit is not None:
            left = time_limit - (time.perf_counter() - t0)
            budget = int(max(0.0, left) * rate * 0.6)  # margin: children differ in cost
            if budget <= 0:
                lb = _frontier_bound(K, c, masks, lasts, gs, bd, inc_cost, root)
                return Exact(best_path, inc_cost, False, lb, expanded, generated, "time limit")
        expanded += len(masks)
        ts = time.perf_counter()
        nm, nl, ng, npar, gen, overflow = K.expand_layer(
            c, predm, masks, lasts, gs, ub, bd, use_bound, max_states, budget
        )
        took = time.perf_counter() - ts
        generated += int(gen)
        if gen > 1000 and took > 5e-3:
            # generated children per second; the best layer so far, as a slow layer is more
            # often a hiccup of a shared machine than a change of pace
            measured = max(measured, gen / took)
            rate = measured
        if overflow:
            lb = _frontier_bound(K, c, masks, lasts, gs, bd, inc_cost, root)
            why = "time limit" if overflow == 2 else f"more than {max_states} states in a layer"
            return Exact(best_path, inc_cost, False, lb, expanded, generated, why)
        masks, lasts, gs = nm, nl, ng
        layers.append((nl, npar))
        if len(masks) == 0:
            break
    if len(masks):
        total = gs + c[lasts, n - 1]
        k = int(np.argmin(total))
        if total[k] < ub:
            best_path = _backtrack(layers, k, n)
            inc_cost = float(total[k])
    expanded += len(masks)
    if best_path is None:
        return Exact(None, float("inf"), True, float("inf"), expanded, generated, "infeasible")
    return Exact(np.asarray(best_path, dtype=np.int64), inc_cost, True, inc_cost, expanded, generated)


def _cost(problem: Problem, path: np.ndarray | None) -> float:
    return float("inf") if path is None else problem.path_cost(path)


def _backtrack(layers: list[tuple[np.ndarray, np.ndarray]], k: int, n: int) -> np.ndarray:
    path = [n - 1]
    for lasts, parents in reversed(layers):
        path.append(int(lasts[k]))
        k = int(parents[k])
    return np.array(path[::-1], dtype=np.int64)


def _frontier_bound(K, c, masks, lasts, gs, bd, inc_cost, root) -> float:
    """min over the last complete layer of g + h: every better path passes through one of them."""
    if len(masks) == 0:
        return inc_cost
    if len(masks) > FRONTIER_MAX:
        return float(min(inc_cost, root))
    f = K.layer_bound(c, masks, lasts, gs, bd)
    return float(min(inc_cost, max(root, f)))
