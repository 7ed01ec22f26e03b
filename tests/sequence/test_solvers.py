"""Every solver respects precedences, its cost is recomputed, exact ones equal brute force."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from maintplan_cli.sequence.problem import open_path_problem
from maintplan_cli.sequence.solve import SOLVERS, solve_sequence

EXACT = ("dijkstra", "astar-nn", "astar-mst", "dp", "auto")


def random_instance(rng, m, p_prec=0.15):
    c = rng.integers(1, 101, size=(m + 1, m + 1)).astype(float)
    before = np.zeros((m + 1, m + 1), dtype=bool)
    perm = rng.permutation(m) + 1  # precedences along a hidden order: never cyclic
    for a in range(m):
        for b in range(a + 1, m):
            if rng.random() < p_prec:
                before[perm[a], perm[b]] = True
    return c, before, open_path_problem(c, before, ["start"] + [f"p{k}" for k in range(m)])


def brute_force(c, before, m):
    best = np.inf
    for q in itertools.permutations(range(1, m + 1)):
        pos = {node: k for k, node in enumerate(q)}
        if any(pos[i] > pos[j] for i, j in zip(*np.nonzero(before[1:, 1:])) for i, j in [(i + 1, j + 1)]):
            continue
        best = min(best, sum(c[a, b] for a, b in zip((0,) + q, q)))
    return best


def independent_cost(c, path):
    nodes = [int(k) for k in path[1:-1]]  # drop start and dummy end
    return sum(c[a, b] for a, b in zip([0] + nodes[:-1], nodes))


def respects(before, path):
    pos = {int(k): t for t, k in enumerate(path)}
    return all(pos[i] < pos[j] for i, j in zip(*np.nonzero(before)))


@pytest.mark.parametrize("m", [1, 2, 4, 6, 7])
def test_exact_solvers_agree_with_brute_force(m):
    rng = np.random.default_rng(100 + m)
    for _ in range(6):
        c, before, problem = random_instance(rng, m)
        ref = brute_force(c, before, m)
        for solver in EXACT:
            sol = solve_sequence(problem, solver, time_limit=2.0, rng=np.random.default_rng(0))
            assert sol.optimal, solver
            assert respects(before, sol.path), solver
            assert independent_cost(c, sol.path) == pytest.approx(ref), solver
            assert sol.cost == pytest.approx(ref), solver
            assert sol.lower_bound <= ref + 1e-9


@pytest.mark.parametrize("solver", SOLVERS)
def test_every_solver_feasible_and_cost_recomputed(solver):
    rng = np.random.default_rng(7)
    c, before, problem = random_instance(rng, 9, p_prec=0.3)
    sol = solve_sequence(problem, solver, time_limit=0.5, rng=np.random.default_rng(1))
    assert respects(before, sol.path)
    assert sorted(sol.path.tolist()) == list(range(problem.n))
    assert independent_cost(c, sol.path) == pytest.approx(sol.cost)
    if not sol.optimal:
        assert sol.lower_bound is None or sol.lower_bound <= sol.cost + 1e-9


def test_local_search_improves_on_nn_and_keeps_precedences():
    rng = np.random.default_rng(3)
    c, before, problem = random_instance(rng, 40, p_prec=0.05)
    nn = solve_sequence(problem, "nn", rng=np.random.default_rng(0))
    ls = solve_sequence(problem, "ls", time_limit=0.3, rng=np.random.default_rng(0))
    assert respects(before, ls.path) and ls.cost <= nn.cost
    assert independent_cost(c, ls.path) == pytest.approx(ls.cost)


def test_auto_keeps_time_limit_on_a_large_instance():
    import time

    rng = np.random.default_rng(4)
    _, before, problem = random_instance(rng, 70, p_prec=0.02)
    solve_sequence(problem, "ls", time_limit=0.05, rng=np.random.default_rng(0))  # compile outside the measurement
    t = time.perf_counter()
    sol = solve_sequence(problem, "auto", time_limit=0.6, rng=np.random.default_rng(0))
    took = time.perf_counter() - t
    assert respects(before, sol.path)
    assert took < 0.6 * 1.5  # generous: the machine is shared; the bench measures the 10 % rule


def test_auto_on_a_small_job_loads_no_local_search():
    """A maintenance job's 10-20 primitives are solved by NN + DP: a fresh process must not
    load (or, on a cold checkout, compile) the iterated local search for it."""
    import subprocess
    import sys

    code = (
        "import numpy as np\n"
        "from maintplan_cli.sequence import kernels_ls\n"
        "from maintplan_cli.sequence.problem import open_path_problem\n"
        "from maintplan_cli.sequence.solve import solve_sequence, warm_up\n"
        "warm_up('auto')\n"
        "c = np.random.default_rng(0).uniform(1, 9, (11, 11))\n"
        "s = solve_sequence(open_path_problem(c, np.zeros((11, 11), bool), [str(k) for k in range(11)]), 'auto', rng=np.random.default_rng(0))\n"
        "print(s.optimal, len(kernels_ls.iterated_local_search.signatures))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.split()
    assert out == ["True", "0"]
