"""Anytime heuristics: nearest neighbour and an iterated SOP-3-exchange local search.

Both respect precedences by construction. The local search runs in deterministic chunks of
kicks (the chunk sizes do not depend on the clock), so two runs with the same seed give the
same order unless the time limit cuts them after a different number of chunks.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from maintplan_cli.sequence.problem import Problem

# kick: a double bridge over at most KICK_LEN + 2 consecutive positions (local enough for the
# descent to repair, wide enough to leave a basin); back to the best path after RESTART_AFTER * n rejected kicks
KICK_LEN = 30
RESTART_AFTER = 10
# acceptance: a kicked path may be up to SLACK_PPM * 1e-6 * best worse than the current one (a
# slow random walk over near-optimal paths; a stricter rule leaves the walk stuck in its basin)
SLACK_PPM = 10000
# after a kick the shorter segment of a 3-exchange has at most MAXSEG nodes (8: Or-opt plus)
MAXSEG = 8
# polish every new best with the unrestricted neighbourhood (off: it costs more time than it gains)
POLISH = False
# share of kicks (ppm) that reorder a short window at random (feasibly) instead of a double bridge
SHUFFLE_PPM = 300_000  # 30 %: the shuffles reach reorderings no double bridge makes; most kicks stay bridges
# a trajectory restarts from a randomised NN after this many kicks without a new best of its own
RESTART_KICKS = 8  # x n
# trajectories run side by side over the first PORTFOLIO_SHARE of the budget (two hedge against
# a poor first basin; a fifth of the budget tells them apart and leaves the rest to the best)
PORTFOLIO = 2
PORTFOLIO_SHARE = 0.2


@dataclass
class Heuristic:
    """Result of a heuristic: best path (node indices), its cost and the work done."""

    path: np.ndarray
    cost: float
    kicks: int = 0
    restarts: int = 0


def solve_sequence_nn(problem: Problem) -> tuple[np.ndarray, float]:
    """Nearest neighbour (the paper's NN): from node 0 always the cheapest available node.

    "Available" means all its predecessors are done, so the order is precedence-feasible.
    O(n^2) time.

    Returns
    -------
    order : (n,) int64, node indices from 0 to n-1
    cost : float, path cost (>= ``problem.big`` when it had to take a forbidden arc)
    """
    from maintplan_cli.sequence import kernels_nn as N

    ptr, idx = problem.pred_lists()
    p = N.nearest_neighbour(problem.costs, ptr, idx, 0, 1, -1)
    return p, float(N.path_cost(problem.costs, p))


def solve_sequence_ls(
    problem: Problem,
    *,
    time_limit: float = 1.0,
    rng: np.random.Generator,
    initial: np.ndarray | None = None,
    max_kicks: int | None = None,
    target: float | None = None,
) -> Heuristic:
    """Iterated local search with path-preserving 3-exchange (SOP-3-exchange), seeded by NN.

    Parameters
    ----------
    problem : Problem
    time_limit : float
        Wall-clock budget, s; checked between chunks of kicks (a chunk is sized to take a
        small fraction of it).
    rng : numpy.random.Generator
        Source of the kernel seeds (from the request's seed; required).
    initial : (n,) int, optional
        Feasible start path (else nearest neighbour).
    max_kicks : int, optional
        Stop after this many kicks (a deterministic budget).
    target : float, optional
        Stop as soon as this cost (a proved lower bound) is reached.

    Notes
    -----
    A kick is a random double bridge inside a window of at most ``KICK_LEN + 2`` positions
    (or, when precedences forbid every tried bridge, a random feasible reordering of a short
    window); the dirty-node 3-exchange descent repairs it and the result is accepted when it
    is at most ``SLACK_PPM`` ppm of the best worse than the current path (a slow random walk).
    ``PORTFOLIO`` trajectories (the first from ``initial``, the others from randomised
    nearest neighbours) share the first ``PORTFOLIO_SHARE`` of the budget, then the best
    goes on alone. A trajectory whose best has not improved for ``RESTART_KICKS * n`` kicks (it sits in a poor
    basin) restarts from a randomised nearest
    neighbour; the best path over all trajectories is returned.
    """
    from maintplan_cli.sequence import kernels_ls as K
    from maintplan_cli.sequence import kernels_nn as N

    t0 = time.perf_counter()
    ptr, idx = problem.pred_lists()
    c = problem.costs
    n = problem.n
    if initial is None:
        initial, _ = solve_sequence_nn(problem)
    first = np.array(initial, dtype=np.int64)
    best = first.copy()
    best_cost = float(N.path_cost(c, best))
    if n <= 3 or (time_limit <= 0 and max_kicks is None):
        return Heuristic(best, best_cost)

    def fresh():
        p = N.nearest_neighbour(c, ptr, idx, 0, 3, int(rng.integers(0, 2**31 - 1)))
        return [p, p.copy(), float(N.path_cost(c, p)), 0]  # cur, its best, best cost, last gain

    # a portfolio of trajectories shares the first PORTFOLIO_SHARE of the budget round-robin,
    # then only the best one goes on (a poor first basin is the main risk of a short budget)
    trajs = [[first, first.copy(), best_cost, 0]] + [fresh() for _ in range(PORTFOLIO - 1)]
    restarts = 0
    kicks_done = 0
    chunk = 8
    deadline = t0 + time_limit
    turn = 0
    while True:
        if target is not None and best_cost <= target + 1e-9:
            break
        if max_kicks is not None:
            chunk = min(chunk, max_kicks - kicks_done)
            if chunk <= 0:
                break
        if len(trajs) > 1:
            spent = kicks_done / max_kicks if max_kicks else (time.perf_counter() - t0) / time_limit
            if spent >= PORTFOLIO_SHARE:
                trajs = [min(trajs, key=lambda tr: tr[2])]
        tr = trajs[turn % len(trajs)]
        turn += 1
        seed = int(rng.integers(0, 2**31 - 1))
        ts = time.perf_counter()
        _, tc = K.iterated_local_search(c, tr[0], tr[1], ptr, idx, chunk, seed, KICK_LEN, RESTART_AFTER * n,
                                        SLACK_PPM * 1e-6, MAXSEG, POLISH, SHUFFLE_PPM * 1e-6)
        kicks_done += chunk
        if tc < tr[2] - 1e-9:
            tr[2], tr[3] = float(tc), kicks_done
        if tr[2] < best_cost - 1e-9:
            best[:] = tr[1]
            best_cost = tr[2]
        if len(trajs) == 1 and kicks_done - tr[3] > RESTART_KICKS * n:
            trajs = [fresh()]
            trajs[0][3] = kicks_done
            restarts += 1
        now = time.perf_counter()
        per_kick = (now - ts) / max(chunk, 1)
        if turn % len(trajs) == 0:
            chunk = min(2 * chunk, 256)
        if max_kicks is None:
            # near the deadline the chunk shrinks so the limit is kept within a few percent
            while chunk > 1 and now + 1.5 * per_kick * chunk > deadline:
                chunk //= 2
            if now + 1.5 * per_kick * chunk > deadline:
                break
    return Heuristic(best, best_cost, kicks=kicks_done, restarts=restarts)
