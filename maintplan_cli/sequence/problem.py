"""The sequencing problem every solver reads: an asymmetric path with precedences (Eq. 8).

Every input (an MP set with a cost model, a TSPLIB ``.sop`` or ``.atsp`` file) becomes
one canonical *sequential ordering problem* (SOP): nodes ``0 .. n-1``, a Hamiltonian
path that starts at node 0 and ends at node ``n-1``, arc costs ``costs[i, j]`` and
precedences "i before j". The three sources map onto it as follows.

* MP set (open path from the robot's start): node 0 is the start pose, nodes
  ``1 .. m`` the primitives and node ``m+1`` a *dummy end* with zero cost from
  every node, which every primitive precedes.
* TSPLIB SOP: taken as is (node 1 is the start, node n the end).
* TSPLIB ATSP (closed tour): node 0 is the depot and a dummy end ``n`` is added with
  ``costs[i, n] = costs[i, 0]``, so the path cost equals the tour with its return arc.

Forbidden arcs (no path, or an arc that would break a precedence) get the finite cost
:func:`big_m`, larger than any feasible path, so numeric kernels need no infinities and
a path whose cost reaches it is infeasible.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

import numpy as np

from maintplan_cli.errors import InputError, NoSolution

Kind = Literal["open", "sop", "atsp"]


@dataclass
class Problem:
    """A canonical SOP instance.

    Attributes
    ----------
    costs : (n, n) float64
        Arc costs, ``costs[i, j]`` from node i to node j (s for robot plans, TSPLIB units
        otherwise). Forbidden arcs hold ``big``.
    before : (n, n) bool
        ``before[i, j]`` is True when node i must come before node j (direct precedences,
        start and end included).
    labels : list of str
        One label per node (primitive ids, ``start``/``end``, or TSPLIB 1-based numbers).
    kind : {"open", "sop", "atsp"}
        Where it came from; decides how the order is reported.
    big : float
        The cost that marks a forbidden arc.
    """

    costs: np.ndarray
    before: np.ndarray
    labels: list[str]
    kind: Kind = "open"
    big: float = 0.0
    closure: np.ndarray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        self.costs = np.ascontiguousarray(self.costs, dtype=np.float64)
        self.before = np.ascontiguousarray(self.before, dtype=bool)
        n = self.n
        if self.costs.shape != (n, n) or self.before.shape != (n, n) or len(self.labels) != n:
            raise ValueError("costs, before and labels must agree on the node count")
        self.closure = transitive_closure(self.before, self.labels)
        # an arc i -> j is impossible when j must (transitively) come before i
        self.costs[self.closure.T] = self.big
        np.fill_diagonal(self.costs, self.big)

    @property
    def n(self) -> int:
        return len(self.labels)

    def pred_lists(self) -> tuple[np.ndarray, np.ndarray]:
        """Direct predecessors in CSR form: ``idx[ptr[j]:ptr[j+1]]`` come before node j."""
        ptr = np.zeros(self.n + 1, dtype=np.int64)
        ptr[1:] = np.cumsum(self.before.sum(axis=0))
        idx = np.nonzero(self.before.T)[1].astype(np.int64)
        return ptr, idx

    def path_cost(self, path: np.ndarray | list[int]) -> float:
        p = np.asarray(path, dtype=np.int64)
        return float(self.costs[p[:-1], p[1:]].sum())

    def is_feasible(self, path: np.ndarray | list[int]) -> bool:
        """A permutation from 0 to n-1 that respects every precedence and uses no forbidden arc."""
        p = np.asarray(path, dtype=np.int64)
        if len(p) != self.n or p[0] != 0 or p[-1] != self.n - 1 or len(set(p.tolist())) != self.n:
            return False
        pos = np.empty(self.n, dtype=np.int64)
        pos[p] = np.arange(self.n)
        i, j = np.nonzero(self.before)
        if np.any(pos[i] >= pos[j]):
            return False
        return bool(np.all(self.costs[p[:-1], p[1:]] < self.big))


def big_m(costs: np.ndarray) -> float:
    """A finite cost larger than any path over the finite, non-negative arcs."""
    off = ~np.eye(costs.shape[0], dtype=bool)
    finite = np.abs(costs[off & np.isfinite(costs)])
    return float(4.0 * (finite.sum() + 1.0))


def transitive_closure(before: np.ndarray, labels: list[str]) -> np.ndarray:
    """Reachability of the precedence graph; a cycle is an ``InputError`` naming it.

    Kahn's topological order, then rows OR-ed in reverse order (numpy rows, O(n^2) row ops).
    """
    n = len(labels)
    indeg = before.sum(axis=0).astype(np.int64)
    succ = [np.nonzero(before[i])[0] for i in range(n)]
    order = []
    ready = [i for i in range(n) if indeg[i] == 0]
    while ready:
        i = ready.pop()
        order.append(i)
        for j in succ[i]:
            indeg[j] -= 1
            if indeg[j] == 0:
                ready.append(int(j))
    if len(order) < n:
        cycle = _find_cycle(before, {i for i in range(n) if indeg[i] > 0})
        names = [labels[a] for a in cycle] + [labels[cycle[0]]]
        raise InputError(f"precedence cycle: {' -> '.join(names)} (remove one of these requirements)")
    out = np.zeros((n, n), dtype=bool)
    for i in reversed(order):
        for j in succ[i]:
            out[i, j] = True
            out[i] |= out[j]
    return out


def _find_cycle(before: np.ndarray, left: set[int]) -> list[int]:
    """A cycle among the nodes Kahn's algorithm could not order (each has a predecessor there)."""
    node = min(left)
    seen: dict[int, int] = {}
    path: list[int] = []
    while node not in seen:
        seen[node] = len(path)
        path.append(node)
        node = next(int(i) for i in np.nonzero(before[:, node])[0] if int(i) in left)
    cyc = path[seen[node]:]
    return cyc[::-1]  # predecessors were followed: reverse to read "i before j"


def open_path_problem(travel: np.ndarray, before: np.ndarray, labels: list[str]) -> Problem:
    """An open path from node 0 (the start) over ``travel``'s nodes, with a dummy end.

    Parameters
    ----------
    travel : (m+1, m+1) float
        Costs between the start (row/column 0) and the m primitives; ``inf`` = no path.
    before : (m+1, m+1) bool
        Precedences among them (row/column 0 is the start).
    labels : list of str
        ``m+1`` labels, the start's first.
    """
    m1 = travel.shape[0]
    big = big_m(travel)
    c = np.full((m1 + 1, m1 + 1), big)
    t = np.where(np.isfinite(travel), travel, big)
    c[:m1, :m1] = t
    c[1:m1, m1] = 0.0
    if m1 == 1:
        c[0, m1] = 0.0
    b = np.zeros((m1 + 1, m1 + 1), dtype=bool)
    b[:m1, :m1] = before
    b[0, 1:] = True
    b[:m1, m1] = True
    np.fill_diagonal(b, False)
    return Problem(c, b, list(labels) + ["end"], kind="open", big=big)


def atsp_problem(costs: np.ndarray, labels: list[str] | None = None) -> Problem:
    """A closed tour through every node, as an SOP from node 0 to a copy of node 0."""
    n = costs.shape[0]
    big = big_m(costs)
    c = np.full((n + 1, n + 1), big)
    c[:n, :n] = np.where(np.isfinite(costs), costs, big)
    c[1:n, n] = c[1:n, 0]
    c[:, 0] = big
    b = np.zeros((n + 1, n + 1), dtype=bool)
    b[0, 1:] = True
    b[:n, n] = True
    np.fill_diagonal(b, False)
    labels = labels or [str(i + 1) for i in range(n)]
    return Problem(c, b, list(labels) + [labels[0]], kind="atsp", big=big)


def require_feasible(problem: Problem, path: np.ndarray, cost: float) -> None:
    """Raise ``NoSolution`` when the best path still uses a forbidden arc."""
    if cost >= problem.big or not problem.is_feasible(path):
        raise NoSolution("no order satisfies every precedence with finite costs (some arcs have no path)")
