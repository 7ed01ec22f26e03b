"""Command-line conventions: flags show no value, choices and OMPL planner names are checked
before any work (exit 2), "did you mean" for ids and config keys, shell completion."""

from __future__ import annotations

import json

import pytest
from typer.testing import CliRunner

from maintplan_cli.cli.main import COMMANDS, app
from maintplan_cli.errors import did_you_mean

runner = CliRunner()


@pytest.mark.parametrize("command", sorted(COMMANDS))
def test_flags_show_no_value_in_help(command):
    r = runner.invoke(app, [command, "--help"], terminal_width=200)
    assert r.exit_code == 0, r.output
    assert "<bool>" not in r.output
    if "--quiet" in r.output:  # a user who copies the help line gets a working command
        assert "--quiet" in r.output and "-q" in r.output


def test_shell_completion_is_offered():
    r = runner.invoke(app, ["--help"], terminal_width=200)
    assert "--install-completion" in r.output and "--show-completion" in r.output


def test_bad_planner_is_a_usage_error_before_any_file_is_read(tmp_path):
    r = runner.invoke(app, ["pathplan", str(tmp_path / "no_such_map.json"), "-o", str(tmp_path / "p.json"),
                            "--planner", "rrtstar", "--start", "0,0,0", "--goal", "1,1,1"])
    assert r.exit_code == 2 and "--planner rrtstar" in r.stderr and "RRTConnect" in r.stderr
    for opt, bad in (("--space", "jiont"), ("--step", "adaptiv")):
        r = runner.invoke(app, ["pathplan", str(tmp_path / "no_such_map.json"), "-o", str(tmp_path / "p.json"),
                                opt, bad])
        assert r.exit_code == 2 and "did you mean" in r.stderr, r.stderr


def test_ompl_planner_names_are_aliases(tmp_path):
    from tests.pathplan.helpers import write_problem

    prob = write_problem(tmp_path)
    out = tmp_path / "p.json"
    r = runner.invoke(app, ["pathplan", str(prob), "-o", str(out), "--planner", "RRTConnect"])
    assert r.exit_code == 0, r.stderr
    doc = json.loads(out.read_text())
    assert doc["params"]["planner"] == "birrt" and doc["data"]["paths"][0]["planner"] == "birrt"


def test_did_you_mean():
    assert did_you_mean("Valve", ["base", "valve"]) == " (did you mean 'valve'?)"
    assert did_you_mean("simulate-detections", ["simulate", "fuse", "mp_plan"]) == " (did you mean 'simulate'?)"
    assert did_you_mean("mp-plan", ["mp_plan"]) == " (did you mean 'mp_plan'?)"
    assert did_you_mean("zzz", ["base", "valve"]) == ""


def test_run_config_key_and_target_hints(tmp_path, samples):
    import shutil

    import yaml

    src = samples / "valve"
    for f in src.iterdir():
        if f.suffix in (".stl", ".yaml"):
            shutil.copy(f, tmp_path / f.name)
    cfg = yaml.safe_load((src / "run.yaml").read_text())
    cfg["data"]["stages"]["simulate-detections"] = cfg["data"]["stages"].pop("simulate")
    (tmp_path / "a.yaml").write_text(yaml.safe_dump(cfg))
    r = runner.invoke(app, ["run", str(tmp_path / "a.yaml"), "-o", str(tmp_path / "out")])
    assert r.exit_code == 1 and "simulate-detections" in r.stderr and "did you mean 'simulate'" in r.stderr
    cfg["data"]["stages"]["simulate"] = cfg["data"]["stages"].pop("simulate-detections")
    cfg["data"]["target"] = "Valve"
    (tmp_path / "b.yaml").write_text(yaml.safe_dump(cfg))
    r = runner.invoke(app, ["run", str(tmp_path / "b.yaml"), "-o", str(tmp_path / "out")])
    assert r.exit_code == 1 and "did you mean 'valve'" in r.stderr


def test_schema_and_warmup_have_quiet_and_json(tmp_path):
    r = runner.invoke(app, ["schema", "--list", "--json"])
    assert r.exit_code == 0 and "maintplan.paths" in json.loads(r.stdout)
    r = runner.invoke(app, ["schema", "--write-dir", str(tmp_path), "-q"])
    assert r.exit_code == 0 and r.stdout == "" and (tmp_path / "maintplan.paths.v1.json").exists()
    r = runner.invoke(app, ["warmup", "--help"])
    assert "--json" in r.output and "--quiet" in r.output


def test_simulate_takes_fov_like_voxelize():
    for cmd in ("simulate-detections", "voxelize"):
        assert "--fov" in runner.invoke(app, [cmd, "--help"], terminal_width=200).output


def test_pathplan_closes_with_an_ok_line(tmp_path):
    from tests.pathplan.helpers import write_problem

    r = runner.invoke(app, ["pathplan", str(write_problem(tmp_path)), "-o", str(tmp_path / "p.json"),
                            "--planner", "astar"])
    assert r.exit_code == 0 and r.stderr.strip().splitlines()[-1].startswith("ok 1 path")
    assert r.stderr.strip().endswith(f"-> {tmp_path / 'p.json'}")


def test_voxelize_clamp_is_spelt_as_fuse_does(tmp_path):
    docs = []
    for args in (["--clamp", "0.2,0.9"], ["--clamp-min", "0.2", "--clamp-max", "0.9"]):
        out = tmp_path / f"m{len(docs)}.json"
        r = runner.invoke(app, ["voxelize", "--box", "0,0,0,0.1,0.1,0.1", "--resolution", "0.02", "-o", str(out),
                                *args])
        assert r.exit_code == 0, r.stderr
        docs.append(json.loads(out.read_text())["data"]["sensor"])
    assert docs[0] == docs[1] and docs[0]["clamp_min"] == 0.2
    assert "--clamp" in runner.invoke(app, ["fuse", "--help"], terminal_width=200).output
