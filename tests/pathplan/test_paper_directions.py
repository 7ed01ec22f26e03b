"""The paper's experiment reduced (one run each, Greedy and A*): the directions of Tables II/III.

The full experiment is ``make paper`` (tests/bench/paper.py); this runs its library code on the
same scenes (UR5, Cartesian planning with IK at every node, both collision stages, d_T = 3) and
checks what the paper's tables show: with the adaptive step s_D, Greedy and A* do less work (state
checks, counted: tests never assert wall-clock times) and explore fewer vertices than with s_min in both scenarios, A* by the paper's factor or more in
scenario 1; t_c is measured inside the checker (within t_p, not above it); where a direction goes
the other way the report says so, with a reason.
"""

from __future__ import annotations

import pytest

from tests.bench import paper


@pytest.fixture(scope="module")
def results():
    return {name: paper.run_scenario(name, runs_search=1, runs_sampling=0, time_limit=20.0,
                                     planners=("greedy", "astar"), steps=("min", "adaptive"))
            for name in paper.SCENES}


@pytest.mark.parametrize("name", list(paper.SCENES))
def test_adaptive_step_is_faster_and_explores_less(results, name):
    c = results[name]["cols"]
    for p in ("greedy", "astar"):
        a, b = c[(p, "adaptive")], c[(p, "min")]
        assert a["success"] == 1 and b["success"] == 1
        assert a["vertices"] < b["vertices"], (p, a["vertices"], b["vertices"])  # deterministic
        # the work behind t_p, counted rather than timed (tests assert behaviour, never wall-clock
        # times; make paper times it): s_D makes fewer state checks than s_min
        ca, cb = a["runs"][0]["checks"], b["runs"][0]["checks"]
        assert 0 < ca < cb, (p, ca, cb)
        for col in (a, b):
            m = col["runs"][0]
            assert 0 < m["t_c"] <= m["t_p"]  # measured inside the planner's time
            assert m["raw_deviation"] >= 1.0 and m["deviation"] >= 1.0


def test_paths_are_of_the_papers_length_class(results):
    for name, res in results.items():
        for step in ("min", "adaptive"):
            m = res["cols"][("astar", step)]["runs"][0]
            assert 0.8 <= m["raw_length"] <= 2.6, (name, step, m["raw_length"])
            assert 1.1 <= m["raw_deviation"] <= 2.2, (name, step, m["raw_deviation"])


def test_a_star_ratio_in_scenario_1_reaches_the_papers(results):
    c = results["scenario1"]["cols"]
    # the ratio of the checks made (deterministic; make paper reports the timed ratio beside the paper's)
    checks = {s: c[("astar", s)]["runs"][0]["checks"] for s in ("adaptive", "min")}
    assert checks["adaptive"] / checks["min"] <= paper.A_STAR_GOAL["scenario1"], checks


def test_every_direction_is_reported_and_the_other_way_is_explained(results):
    for name, res in results.items():
        got = paper.directions(name, res)
        assert len(got) >= 4
        for ok, text in got:
            if not ok:
                assert " -- " in text or "found no path" in text, text  # says why
