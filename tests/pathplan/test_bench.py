"""The paper-layout benchmark: every planner x step, per-run figures in the JSON, Tables II/III
text and an OMPL benchmark log whose run count matches."""

from __future__ import annotations

from maintplan_cli.pathplan.bench import format_table, ompl_log, run_benchmark, to_json
from maintplan_cli.robots.load import load_robot
from tests.pathplan.helpers import ROOM_GOAL, ROOM_START, room_map


def test_benchmark_layout_json_and_log():
    res = run_benchmark(room_map(), load_robot("sphere:0.03"), ROOM_START, ROOM_GOAL, planners=("astar", "birrt"),
                        runs_search=2, runs_sampling=3, self_collision=False)
    assert set(res) == {(p, s) for p in ("astar", "birrt") for s in ("min", "adaptive", "max")}
    js = to_json(res)
    for key, r in js.items():
        n = 2 if key.startswith("astar") else 3
        assert r["runs"] == n and len(r["t_p"]) == n and len(r["vertices"]) == n
        if r["success"] == 1.0:  # every run's figures, for the box plots of Fig. 9
            assert all(v > 0 for v in r["vertices"]) and r["median"]["vertices"] in r["vertices"]
    assert js["astar/adaptive"]["success"] == 1.0 and js["birrt/adaptive"]["success"] == 1.0
    assert js["astar/adaptive"]["median"]["vertices"] < js["astar/min"]["median"]["vertices"]
    table = format_table(res, "room")
    assert "A*(s_D)" in table and "bi-RRT(s_max)" in table and table.splitlines()[-1].startswith("S")
    log = ompl_log(res, "room", 1.0)
    assert "6 planners" in log and log.count("3 runs") == 3 and log.count("2 runs") == 3
