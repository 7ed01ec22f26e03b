"""Interpreter: statements -> skill primitives, guards, aborts, retries and the dry run."""

from __future__ import annotations

import pytest

from maintplan_cli.dsl.checker import check_program
from maintplan_cli.dsl.interpreter import interpret
from maintplan_cli.dsl.skills import load_skills
from maintplan_cli.errors import InputError
from tests.dsl.fixtures import PLACEMENT, write_valve


def _run(text, base, replayer=None):
    r = check_program(text, base_dir=base)
    assert r.ok, r.issues
    return interpret(r.program, r.context, r.units, load_skills(), replayer=replayer)


def test_pull_maps_to_approach_grasp_retract_release_in_world_si(valve_program):
    path, text = valve_program
    run = _run(text, path.parent)
    assert run["outcome"] == "completed"
    guard = run["steps"][0]
    assert guard["kind"] == "guard" and guard["branch"] == "then" and guard["belief"] == pytest.approx(0.95)
    pull = next(s for s in run["steps"] if s.get("primitive") == "pull:airhose_1")
    assert [c["skill"] for c in pull["skills"]] == ["approach", "grasp", "retract", "release"]
    retract = pull["skills"][2]["params"]
    assert retract["force"] == 15.0 and retract["control"] == "force"
    assert retract["goal"] == pytest.approx([0.05 + PLACEMENT[0], 0.0, 0.11 + PLACEMENT[2]])


def test_units_are_converted_to_si(tmp_path):
    text = ("program x;\nunits mm, deg;\ntool sd;\npose a = [10, 0, 0];\npose b = [10, 0, 5];\n"
            "twist s with sd from a to b torque 1 rotate 180 : rot(s) -> fits(s);\n")
    run = _run(text, tmp_path)
    screw = run["steps"][0]["skills"][2]["params"]
    assert screw["goal"] == pytest.approx([0.01, 0.0, 0.005]) and screw["angle"] == pytest.approx(3.14159265)


def test_failed_guard_takes_else_and_aborts(valve_program):
    path, text = valve_program
    run = _run(text.replace(">= 0.9 {", ">= 0.99 {"), path.parent)
    assert run["outcome"] == "aborted" and "not confirmed" in run["message"]
    assert [s["kind"] for s in run["steps"]] == ["guard", "abort"]


def test_dry_run_passes_on_free_map_and_names_the_colliding_statement(tmp_path, valve_program):
    from maintplan_cli.dsl.dryrun import make_replayer

    path, text = valve_program
    ok = _run(text, path.parent, make_replayer(path.parent / "voxelmap.json", "sphere:0.02"))
    assert ok["outcome"] == "completed"
    assert all(s.get("checked_points", 1) > 0 for s in ok["steps"] if s["kind"] in ("move", "primitive"))
    (tmp_path / "b").mkdir()
    blocked = write_valve(tmp_path / "b", obstacle=True)
    bad = _run(text, path.parent, make_replayer(blocked["voxelmap"], "sphere:0.02"))
    line = next(i for i, ln in enumerate(text.splitlines(), 1) if "move to connector.pull.approach" in ln)
    assert bad["outcome"] == "failed" and bad["failed_line"] == line
    assert bad["steps"][-1]["status"] == "collision"


def test_retry_retries_a_failing_dry_run_then_fails(tmp_path):
    from maintplan_cli.dsl.dryrun import make_replayer

    files = write_valve(tmp_path, paths=False)
    text = ("program x;\nscene \"scene.json\";\npose far = [5, 0, 0];\n"
            "retry 3 { move to far; }\n")
    run = _run(text, tmp_path, make_replayer(files["voxelmap"], "sphere:0.02"))
    assert run["outcome"] == "failed" and run["steps"][0]["attempts"] == 3
    assert run["steps"][-1]["status"] == "unreachable"


def test_skill_library_is_validated(tmp_path):
    bad = tmp_path / "s.yaml"
    bad.write_text("skills:\n  pull: []\n")
    with pytest.raises(InputError, match="skills.pull: expected a non-empty list"):
        load_skills(bad)
    bad.write_text("skills:\n  jump: [{skill: hop}]\n")
    with pytest.raises(InputError, match="skills.jump: unknown op"):
        load_skills(bad)
    assert set(load_skills().skills) == {"move", "twist", "pull", "put"}
