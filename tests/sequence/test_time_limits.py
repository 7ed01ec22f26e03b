"""Time limits of the sequencing solvers: kept by every solver, said when they stop a search."""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
import pytest

from maintplan_cli.sequence.solve import solve_sequence, warm_up
from tests.sequence.test_solvers import independent_cost, random_instance, respects

FTV33 = Path(__file__).resolve().parents[2] / ".." / "shared" / "data" / "tsplib" / "atsp" / "ftv33.atsp"


def test_astar_grows_its_tables_and_stays_exact():
    """13 primitives: up to 2^13 * 13 states, past the first table (4,096): the three A*
    variants grow their arrays and still match the DP's optimum (an independent exact method)."""
    rng = np.random.default_rng(7)
    for _ in range(2):
        c, before, problem = random_instance(rng, 13, p_prec=0.05)
        ref = solve_sequence(problem, "dp", time_limit=None, rng=np.random.default_rng(0))
        assert ref.optimal
        for solver in ("dijkstra", "astar-nn", "astar-mst"):
            sol = solve_sequence(problem, solver, time_limit=None, rng=np.random.default_rng(0))
            assert sol.optimal and respects(before, sol.path), solver
            assert independent_cost(c, sol.path) == pytest.approx(ref.cost), solver
        assert solve_sequence(problem, "dijkstra", time_limit=None, rng=np.random.default_rng(0)).expanded > 4096


@pytest.mark.skipif(not FTV33.exists(), reason="shared TSPLIB data not present")
@pytest.mark.parametrize("limit", [0.01, 0.2])
def test_astar_stops_at_its_time_limit_and_says_so(limit):
    from maintplan_cli.sequence.tsplib import read_tsplib

    warm_up("astar-mst")
    problem = read_tsplib(FTV33)
    t = time.perf_counter()
    sol = solve_sequence(problem, "astar-mst", time_limit=limit, rng=np.random.default_rng(0))
    took = time.perf_counter() - t
    assert took <= 1.1 * limit + 0.15  # (+0.15 s: a loaded 2-core machine deschedules for tens of ms)
    assert not sol.optimal and "time limit" in sol.note
    assert problem.path_cost(sol.path) == pytest.approx(sol.cost)  # a real, feasible order


def test_no_time_limit_local_search_ends_on_its_kick_budget_and_repeats():
    rng = np.random.default_rng(3)
    _, before, problem = random_instance(rng, 30, p_prec=0.05)
    a = solve_sequence(problem, "ls", time_limit=None, rng=np.random.default_rng(1))
    b = solve_sequence(problem, "ls", time_limit=None, rng=np.random.default_rng(1))
    assert a.kicks > 0 and a.kicks == b.kicks and np.array_equal(a.path, b.path)  # no clock in it
    assert respects(before, a.path) and "no time limit" in a.note
