"""``pathplan --ompl-log`` and the benchmark's log, read by OMPL's own ``ompl_benchmark_statistics``
(it ships in the ``ompl`` wheel): run counts, status labels and clearance land in its database."""

from __future__ import annotations

import json
import shutil
import sqlite3
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from scipy.spatial import cKDTree
from typer.testing import CliRunner

from maintplan_cli.cli.main import app
from tests.pathplan.helpers import ORIGIN, RES, wall_grid, write_problem

runner = CliRunner()


def ompl_statistics() -> str:
    pytest.importorskip("ompl", reason="the ompl wheel is not installed (pip install ompl)")
    exe = shutil.which("ompl_benchmark_statistics") or str(Path(sys.executable).with_name("ompl_benchmark_statistics"))
    if not Path(exe).exists():
        pytest.skip("ompl is installed without its ompl_benchmark_statistics script")
    return exe


def database(log: Path, tmp_path: Path) -> sqlite3.Connection:
    db = tmp_path / "bench.db"
    r = subprocess.run([ompl_statistics(), str(log), "-d", str(db)], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0 and db.exists(), r.stdout + r.stderr
    return sqlite3.connect(db)


def test_pathplan_ompl_log_makes_a_planner_arena_database(tmp_path):
    ompl_statistics()  # skip before planning when the script is absent
    prob = write_problem(tmp_path)
    queries = [{"name": f"q{i}", "start": [0.1, 0.3, 0.3 - 0.05 * i], "goal": [0.7, 0.3 - 0.04 * i, 0.3]}
               for i in range(3)]
    (tmp_path / "q.json").write_text(json.dumps(queries))
    out, log = tmp_path / "paths.json", tmp_path / "runs.log"
    r = runner.invoke(app, ["pathplan", str(prob), "--robot", "sphere:0.03", "--queries", str(tmp_path / "q.json"),
                            "--planner", "astar", "-o", str(out), "--ompl-log", str(log)])
    assert r.exit_code == 0, r.stderr
    con = database(log, tmp_path)
    name, runcount, timelimit, seed = con.execute("SELECT name, runcount, timelimit, seed FROM experiments").fetchone()
    assert (name, runcount, timelimit, seed) == ("paths", 3, 5.0, "0")
    planners = con.execute("SELECT name FROM plannerConfigs").fetchall()
    assert planners == [("geometric_Astar_adaptive",)]
    rows = con.execute("SELECT e.description, r.solved, r.solution_length, r.solution_clearance, r.graph_states "
                       "FROM runs r JOIN enums e ON e.name = 'status' AND e.value = r.status").fetchall()
    assert len(rows) == 3 and all(row[0] == "Exact solution" and row[1] == 1 for row in rows)
    paths = json.loads(out.read_text())["data"]["paths"]
    occupied = ORIGIN + (np.argwhere(wall_grid()) + 0.5) * RES
    tree = cKDTree(occupied)
    for row, p in zip(rows, paths):
        assert row[2] == pytest.approx(p["metrics"]["length"]) and row[4] == p["metrics"]["vertices"]
        # brute force: nearest occupied voxel centre to the smoothed path, less half a voxel and the radius
        brute = tree.query(np.asarray(p["smoothed"]))[0].min() - 0.5 * RES - 0.03
        assert 0 < row[3] and abs(row[3] - brute) <= RES  # the map's field is voxel-exact


def test_failed_query_is_logged_as_infeasible_and_exits_3(tmp_path):
    ompl_statistics()
    prob = write_problem(tmp_path, hole=False)  # a closed wall: no path
    log = tmp_path / "runs.log"
    r = runner.invoke(app, ["pathplan", str(prob), "--robot", "sphere:0.03", "--planner", "astar",
                            "-o", str(tmp_path / "p.json"), "--ompl-log", str(log)])
    assert r.exit_code == 3 and not (tmp_path / "p.json").exists()
    con = database(log, tmp_path)
    status = con.execute("SELECT e.description, r.solved FROM runs r JOIN enums e ON e.name = 'status' "
                         "AND e.value = r.status").fetchall()
    assert status in ([("Infeasible", 0)], [("Timeout", 0)])


def test_benchmark_log_counts_runs_per_planner(tmp_path):
    ompl_statistics()
    from maintplan_cli.pathplan.bench import ompl_log, run_benchmark
    from maintplan_cli.robots.load import load_robot
    from tests.pathplan.helpers import ROOM_GOAL, ROOM_START, room_map

    res = run_benchmark(room_map(), load_robot("sphere:0.03"), ROOM_START, ROOM_GOAL, planners=("astar", "birrt"),
                        runs_search=2, runs_sampling=3, self_collision=False, time_limit=2.0)
    log = tmp_path / "bench.log"
    log.write_text(ompl_log(res, "room", 2.0, seed=0))
    con = database(log, tmp_path)
    assert con.execute("SELECT runcount FROM experiments").fetchone() == (-1,)  # 2 and 3 runs: no one count
    per = dict(con.execute("SELECT p.name, COUNT(*) FROM runs r JOIN plannerConfigs p ON p.id = r.plannerid "
                           "GROUP BY p.name").fetchall())
    assert per == {f"geometric_{n}_{s}": k for n, k in (("Astar", 2), ("RRTConnect", 3))
                   for s in ("min", "adaptive", "max")}
    labels = {d for (d,) in con.execute("SELECT e.description FROM runs r JOIN enums e ON e.name = 'status' "
                                        "AND e.value = r.status")}
    assert labels <= {"Exact solution", "Timeout", "Infeasible"} and "Exact solution" in labels
    clear = [c for (c,) in con.execute("SELECT solution_clearance FROM runs WHERE solved = 1")]
    assert clear and all(c > 0 for c in clear)
