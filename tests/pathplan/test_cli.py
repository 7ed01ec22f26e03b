"""``maintplan pathplan``: exit codes 0/1/2/3, one-line errors, artifacts that validate."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from maintplan_cli.cli.main import app
from tests.pathplan.helpers import write_problem

runner = CliRunner()


def _run(*args):
    return runner.invoke(app, ["pathplan", *map(str, args)])


def test_plans_a_reference_problem_and_repeats(tmp_path: Path):
    prob = write_problem(tmp_path)
    a, b = tmp_path / "a.json", tmp_path / "b.json"
    r = _run(prob, "-o", a, "--planner", "astar", "--json")
    assert r.exit_code == 0, r.output
    assert _run(prob, "-o", b, "--planner", "astar").exit_code == 0
    from maintplan_cli.artifacts.io import read_artifact
    from maintplan_cli.artifacts.paths import Paths

    art = read_artifact(a, Paths)
    p = art.data.paths[0]
    assert p.metrics.success and p.metrics.length > 0.6 and p.trajectory.points[-1].time_from_start.sec + p.trajectory.points[-1].time_from_start.nanosec > 0
    assert f"{p.name}.t_p" in art.timing and art.params["seed"] == 0
    da, db = json.loads(a.read_text()), json.loads(b.read_text())
    da.pop("timing"), db.pop("timing")
    assert da == db  # only timing may differ between two runs


def test_start_goal_options_and_bad_ends(tmp_path: Path):
    prob = write_problem(tmp_path)
    out = tmp_path / "o.json"
    r = _run(prob, "-o", out, "--start", "0.1,0.3,0.3", "--goal", "0.7,0.3,0.3", "--planner", "birrt")
    assert r.exit_code == 0, r.output
    r = _run(prob, "-o", out, "--start", "0.4,0.1,0.1", "--goal", "0.7,0.3,0.3", "--quiet")
    assert r.exit_code == 1 and "--start" in r.output and "clearance" in r.output
    assert len(r.output.strip().splitlines()) == 1
    r = _run(prob, "-o", out, "--start", "0.1,0.3,0.3")
    assert r.exit_code == 2
    # a wrong length is refused before any progress line (not "planning query" first)
    for ends in (["--start", "0.1,0.3", "--goal", "0.7,0.3,0.3"], ["--start", "0.1,0.3,0.3", "--goal", "0.7,0.3,0.3,1"]):
        r = _run(prob, "-o", out, *ends)
        assert r.exit_code == 1 and len(r.output.strip().splitlines()) == 1, r.output
        assert ("--start" if ends[1] == "0.1,0.3" else "--goal") in r.output and "got" in r.output
    r = _run(prob, "-o", out, "--start", "nan,0.3,0.3", "--goal", "0.7,0.3,0.3")
    assert r.exit_code == 1 and len(r.output.strip().splitlines()) == 1 and "finite" in r.output, r.output


def test_no_path_is_exit_3_with_progress(tmp_path: Path):
    prob = write_problem(tmp_path, hole=False, name="closed")
    out = tmp_path / "o.json"
    r = _run(prob, "-o", out, "--planner", "astar")
    assert r.exit_code == 3 and "closest distance reached" in r.output
    assert not out.exists()


def test_bad_dh_table_names_the_line(tmp_path: Path):
    prob = write_problem(tmp_path)
    dh = tmp_path / "arm.yaml"
    dh.write_text("dh:\n  - [0, 0, 0.3, 0, -3, 3]\n  - [0.4, 0, 0]\n")
    r = _run(prob, "-o", tmp_path / "o.json", "--robot", dh)
    assert r.exit_code == 1 and "arm.yaml:3" in r.output and "columns" in r.output


def test_pairwise_cost_matrix_and_sequence_legs(tmp_path: Path):
    from maintplan_cli.artifacts.io import read_artifact, write_artifact
    from maintplan_cli.artifacts.mpset import MPSet
    from maintplan_cli.artifacts.paths import Paths
    from maintplan_cli.artifacts.sequence import CostMatrix, Sequence

    prob = write_problem(tmp_path)

    def prim(pid, a, t):
        d = (np.array(t) - np.array(a)) / np.linalg.norm(np.array(t) - np.array(a))
        return {"id": pid, "op": "pull", "component": pid.split(":")[1], "tool": "gripper", "pre": "lin",
                "post": "free", "pose": {"approach": a, "direction": d.tolist(),
                                         "distance": float(np.linalg.norm(np.array(t) - np.array(a))), "target": t}}

    mp = MPSet(data={"target": "b", "primitives": [prim("pull:a", [0.1, 0.3, 0.3], [0.1, 0.3, 0.4]),
                                                     prim("pull:b", [0.7, 0.3, 0.3], [0.7, 0.3, 0.4])]})
    mp_path = tmp_path / "mp.json"
    write_artifact(mp_path, mp)
    cm = tmp_path / "cm.json"
    r = _run(prob, "-o", cm, "--mpset", mp_path, "--pairwise")
    assert r.exit_code == 0, r.output
    c = read_artifact(cm, CostMatrix).data
    assert c.ids == ["start", "pull:a", "pull:b"] and c.unit == "m"
    assert c.costs[1][2] == c.costs[2][1] and c.costs[1][2] >= 0.6
    seq = Sequence(data={"order": ["pull:a", "pull:b"], "cost": 1.0, "solver": "test", "optimal": True,
                         "lower_bound": None, "start": [0.1, 0.2, 0.2]})
    seq_path = tmp_path / "seq.json"
    write_artifact(seq_path, seq)
    out = tmp_path / "paths.json"
    r = _run(prob, "-o", out, "--sequence", seq_path, "--mpset", mp_path)
    assert r.exit_code == 0, r.output
    names = [p.name for p in read_artifact(out, Paths).data.paths]
    assert names == ["leg:start->pull:a", "pull:a", "leg:pull:a->pull:b", "pull:b"]


@pytest.mark.parametrize("name", ["bin", "clutter"])
def test_reference_problems_birrt(shared_data, name):
    from maintplan_cli.pathplan.planner import PlanOptions, plan_path
    from maintplan_cli.pathplan.world import load_reference_problem
    from maintplan_cli.robots.load import load_robot
    from tests.pathplan.helpers import independent_point_check

    pm, meta = load_reference_problem(shared_data / "scenes" / f"{name}_1cm.json")
    res = plan_path(pm, load_robot("sphere:0.03"), meta["start"], meta["goal"],
                    PlanOptions(planner="birrt"), np.random.default_rng(0))
    for path in (res.raw, res.smoothed):
        assert np.linalg.norm(path[0] - meta["start"]) <= 0.005 and np.linalg.norm(path[-1] - meta["goal"]) <= 0.005
        assert independent_point_check(path, pm.occupied, pm.origin, pm.resolution, 0.03)


def test_reference_ur5_joint_space(shared_data):
    from maintplan_cli.pathplan.planner import PlanOptions, plan_path
    from maintplan_cli.pathplan.world import load_reference_problem
    from maintplan_cli.robots.collision import CollisionChecker
    from maintplan_cli.robots.dh import robot_from_reference

    pm, meta = load_reference_problem(shared_data / "scenes" / "bin_1cm_ur5_problem.json")
    r = robot_from_reference(meta)
    pr = meta["problem"]
    res = plan_path(pm, r, pr["q_start"], pr["q_goal"], PlanOptions(planner="birrt", space="joint",
                                                                    self_collision=False), np.random.default_rng(0))
    np.testing.assert_allclose(res.raw_q[0], pr["q_start"])
    np.testing.assert_allclose(res.smoothed_q[-1], pr["q_goal"])
    cc = CollisionChecker(pm, r, self_collision=False)
    assert cc.check_motion(res.raw_q) and cc.check_motion(res.smoothed_q)
    assert np.linalg.norm(res.smoothed[-1] - r.fk(np.array(pr["q_goal"]))[0, :3, 3]) <= 0.005


@pytest.mark.parametrize("planner", ["greedy", "astar", "rrt"])
def test_reference_ur5_cartesian_search_changes_ik_branch_first(shared_data, planner, monkeypatch):
    """The UR5 problem's start and goal lie in different wrist branches (q5 = -pi/2 and +pi/2).
    A Cartesian search warm-starts each node's IK from its parent, so it would stay in the
    start's branch, where the arm collides at the goal: the arm first changes branch where it
    stands (a checked joint motion), then searches. Without that change the no-path message
    names the branch as the reason."""
    from maintplan_cli.errors import NoSolution
    from maintplan_cli.pathplan.planner import PlanOptions, plan_path
    from maintplan_cli.pathplan.world import load_reference_problem
    from maintplan_cli.robots.collision import CollisionChecker
    from maintplan_cli.robots.dh import robot_from_reference

    pm, meta = load_reference_problem(shared_data / "scenes" / "bin_1cm_ur5_problem.json")
    r, pr = robot_from_reference(meta), meta["problem"]
    qs, qg = np.array(pr["q_start"]), np.array(pr["q_goal"])
    o = PlanOptions(planner=planner, self_collision=False, time_limit=5.0)
    res = plan_path(pm, r, qs, qg, o, np.random.default_rng(0))
    np.testing.assert_allclose(res.raw_q[0], qs)
    np.testing.assert_allclose(res.raw_q[-1], qg)
    assert np.sign(res.raw_q[1, 4]) == np.sign(qg[4]) != np.sign(qs[4])  # the wrist's branch, at the start
    np.testing.assert_allclose(res.raw[1], res.raw[0], atol=1e-4)  # ... where the TCP stands
    cc = CollisionChecker(pm, r, self_collision=False)
    assert cc.check_motion(res.raw_q) and cc.check_motion(res.smoothed_q)
    if planner != "greedy":
        return
    # no change of branch allowed (every joint motion refused): the search fails and says why
    monkeypatch.setattr(CollisionChecker, "check_motion", lambda self, qs, spacing=None: False)
    with pytest.raises(NoSolution, match="in the start's IK branch the arm collides at the goal"):
        plan_path(pm, r, qs, qg, PlanOptions(planner=planner, self_collision=False, time_limit=0.3))


def test_tcp_goal_takes_a_free_ik_branch(shared_data):
    """A TCP goal whose IK solution from the start's branch collides takes another, free one."""
    from maintplan_cli.errors import InputError
    from maintplan_cli.pathplan.planner import PlanOptions, plan_path, resolve_state
    from maintplan_cli.pathplan.world import load_reference_problem
    from maintplan_cli.robots.dh import robot_from_reference

    pm, meta = load_reference_problem(shared_data / "scenes" / "bin_1cm_ur5_problem.json")
    r, pr = robot_from_reference(meta), meta["problem"]
    qs = np.array(pr["q_start"])
    xg = r.fk(np.array(pr["q_goal"]))[0, :3, 3]
    o = PlanOptions(planner="astar", self_collision=False)
    with pytest.raises(InputError, match="--goal .* is not collision-free: link .* mm inside occupied voxels near"):
        resolve_state(r, pm, xg, "goal", q_hint=qs, options=o)
    x, q = resolve_state(r, pm, xg, "goal", q_hint=qs, options=o, branches=True)
    np.testing.assert_allclose(x, xg, atol=2e-4)
    res = plan_path(pm, r, qs, xg, o)
    assert np.linalg.norm(res.smoothed[-1] - xg) <= 0.005


def test_png_draws_the_paths_and_repeats(tmp_path: Path):
    prob = write_problem(tmp_path)
    a, b = tmp_path / "a.png", tmp_path / "b.png"
    r = _run(prob, "-o", tmp_path / "p.json", "--planner", "astar", "--png", a, "--json")
    assert r.exit_code == 0, r.output
    assert json.loads(r.stdout.strip().splitlines()[-1])["png"] == str(a)
    assert a.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and a.stat().st_size > 10_000
    assert _run(prob, "-o", tmp_path / "q.json", "--planner", "astar", "--png", b).exit_code == 0
    assert a.read_bytes() == b.read_bytes()  # same inputs, same picture


@pytest.mark.parametrize(("png", "message", "code"), [("file/p.png", "cannot make folder", 1),  # the file system
                                                       ("p.jpg", "ending in .png", 2)])  # the option: usage
def test_bad_png_is_refused_before_planning(tmp_path: Path, png, message, code):
    prob = write_problem(tmp_path)
    (tmp_path / "file").write_text("a file, not a folder")
    out = tmp_path / "out.json"
    r = _run(prob, "-o", out, "--png", tmp_path / png)
    assert r.exit_code == code and message in r.output
    assert not out.exists()  # nothing written


def test_png_with_pairwise_is_a_usage_error(tmp_path: Path):
    prob = write_problem(tmp_path)
    r = _run(prob, "-o", tmp_path / "c.json", "--pairwise", "--png", tmp_path / "c.png")
    assert r.exit_code == 2 and "--pairwise" in r.output and not (tmp_path / "c.json").exists()




def _queries(tmp_path: Path, n: int = 3) -> Path:
    q = tmp_path / "q.json"
    q.write_text(json.dumps([{"name": f"q{i}", "start": [0.1, 0.3, 0.3 - 0.05 * i], "goal": [0.7, 0.3 - 0.04 * i, 0.3]}
                             for i in range(n)]))
    return q


def test_queries_off_a_terminal_print_plain_lines_and_the_closing_ok(tmp_path: Path):
    prob, out = write_problem(tmp_path), tmp_path / "paths.json"
    r = runner.invoke(app, ["pathplan", str(prob), "--robot", "sphere:0.03", "--queries", str(_queries(tmp_path)),
                            "--planner", "astar", "-o", str(out)])
    assert r.exit_code == 0, r.stderr
    lines = r.stderr.strip().splitlines()
    assert [ln for ln in lines if ln.startswith("planning ")] == ["planning q0", "planning q1", "planning q2"]
    assert lines[-1].startswith("ok 3 paths") and lines[-1].endswith(f"-> {out}"), lines[-1]
    assert "\x1b[" not in r.stderr  # no bar, no colour codes in a pipe


def test_queries_on_a_terminal_drive_one_progress_bar(monkeypatch):
    from maintplan_cli.cli import common

    monkeypatch.setattr(common, "_styled", lambda: True)
    common.State.quiet = False
    log = common.cli_log()
    for k in (1, 2, 3):
        log.step(f"planning q{k - 1}", k, 3)
        task = log.bar.tasks[0]
        assert (task.description, task.completed, task.total) == (f"planning q{k - 1}", k - 1, 3)
    bar = log.bar
    log.close()  # call_stage closes it on an error too; done() closes it before its line
    assert log.bar is None and bar.finished is False and not bar.live.is_started
    common.State.quiet = True
    log.step("planning q0", 1, 3)
    assert log.bar is None  # --quiet: no bar
    common.State.quiet = False
