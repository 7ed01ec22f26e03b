"""The paper's A* family for sequencing (§III.C, Fig. 6): Dijkstra, A*-NN and A*-MST.

The search runs over states ``(visited set, last node)`` from ``({start}, start)``; its stop
condition is "every required state reached" (all primitives visited, then the end). Duplicate
states are merged, so the search is Held-Karp's state space explored best-first. With the
admissible heuristics of :func:`kernels_astar.heuristic` every variant returns an optimum.
"""

from __future__ import annotations

from typing import Literal

import numpy as np

from maintplan_cli.codes import STOP_WORDS
from maintplan_cli.sequence.dp import MAX_NODES, Exact, pred_masks
from maintplan_cli.sequence.problem import Problem
from maintplan_cli.timelimit import deadline

HEURISTICS = {"zero": 0, "nn": 1, "mst": 2}
DEFAULT_MAX_STATES = 2_000_000
# expansions between two reads of the clock (~1-5 us each): an MST expansion costs O(n^3) (a fraction
# of a millisecond at a few dozen nodes), a Dijkstra or NN one O(n) per successor: reads well under 1 ms apart
CLOCK_EVERY = {0: 64, 1: 8, 2: 1}


def solve_sequence_astar(
    problem: Problem,
    *,
    heuristic: Literal["zero", "nn", "mst"] = "mst",
    max_states: int = DEFAULT_MAX_STATES,
    time_limit: float | None = None,
) -> Exact:
    """A* with the zero (Dijkstra), nearest-unvisited-neighbour or MST heuristic.

    Parameters
    ----------
    problem : Problem
        At most 63 nodes.
    heuristic : {"zero", "nn", "mst"}
        ``zero``: h = 0. ``nn``: the cheapest arc from the last node to an available
        unvisited node. ``mst``: that arc plus a minimum spanning tree of the unvisited nodes
        over ``min(c_ij, c_ji)`` plus the cheapest arc into the end; all admissible for
        asymmetric costs.
    max_states : int
        Give up (``optimal=False``, no path) beyond this many distinct states.
    time_limit : float, optional
        Seconds; the search gives up (no path, ``reason`` "time limit") when they pass.

    Returns
    -------
    Exact
        ``path`` (node indices from 0 to n-1), ``cost``, ``optimal`` and the counts of
        expanded and generated states.
    """
    from maintplan_cli.sequence import kernels_astar as K

    if problem.n > MAX_NODES:
        return Exact(None, float("inf"), False, 0.0, reason=f"more than {MAX_NODES} nodes")
    predm = pred_masks(problem)
    m = problem.n - 2
    # at most 2^m * m distinct (set, last) states exist
    cap = max_states if m > 40 else int(min(max_states, (1 << m) * max(m, 1) + 16))
    kind = HEURISTICS[heuristic]
    path, cost, expanded, generated, stop = K.astar(problem.costs, predm, kind, cap, deadline(time_limit),
                                                    CLOCK_EVERY[kind])
    if len(path) == 0:
        return Exact(None, float("inf"), False, 0.0, int(expanded), int(generated), STOP_WORDS[int(stop)])
    cost = float(cost)
    return Exact(np.asarray(path), cost, True, cost, int(expanded), int(generated))
