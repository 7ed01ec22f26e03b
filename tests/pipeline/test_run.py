"""maintplan run: config errors with key paths, stable artifacts, skipping, failure and resume."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
import yaml
from typer.testing import CliRunner

from maintplan_cli.cli.main import app
from tests.conftest import SAMPLES

runner = CliRunner()


def write_config(folder: Path, **data) -> Path:
    doc = {"kind": "maintplan.runconfig", "schema_version": 1,
           "data": {"assembly": str(SAMPLES / "block" / "assembly.yaml"), "target": "block",
                    "stages": {"relgraph": {"options": {"samples": 500}}}, "report": {"html": False, "glb": False},
                    **data}}
    p = folder / "run.yaml"
    p.write_text(yaml.safe_dump(doc, sort_keys=False))
    return p


def run(*args: str):
    return runner.invoke(app, ["run", *args])


@pytest.mark.parametrize(
    ("data", "expected"),
    [
        ({"assembly": "nowhere/assembly.yaml"}, "data.assembly: nowhere/assembly.yaml does not exist"),
        ({"target": "gearbox"}, "data.target: 'gearbox' is not a component of"),
        ({"stages": {"relgraph": {"options": {"samplez": 5}}}}, "data.stages.relgraph.options.samplez: unknown option"),
        ({"stages": {"relgraf": {}}}, "data.stages.relgraf: Extra inputs are not permitted"),
        ({"kb": "missing_kb.yaml"}, "data.kb: missing_kb.yaml does not exist"),
        ({"colour": "red"}, "data.colour: Extra inputs are not permitted"),
    ],
)
def test_bad_config_exit_1_with_key_path(tmp_path, data, expected):
    cfg = write_config(tmp_path, **data)
    res = run(str(cfg), "-o", str(tmp_path / "out"))
    assert res.exit_code == 1, res.output
    lines = [ln for ln in res.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1 and expected in lines[0], res.stderr
    assert not (tmp_path / "out" / "relgraph.json").exists()


def test_run_writes_stable_names_then_skips_everything(tmp_path, monkeypatch):
    cfg = write_config(tmp_path)
    out = tmp_path / "out"
    res = run(str(cfg), "-o", str(out), "--json", "--stage", "relgraph")
    assert res.exit_code == 0, res.stderr
    summary = json.loads(res.stdout)
    st = {s["stage"]: s for s in summary["stages"]}
    assert st["relgraph"]["status"] == "ok" and st["relgraph"]["counts"]["connections"] == 1
    assert (out / "relgraph.json").exists() and (out / "logs" / "relgraph.log").exists()
    before = (out / "relgraph.json").stat().st_mtime_ns

    from maintplan_cli.pipeline import run as engine

    def no_work(name, request):  # a current stage must not be run at all
        raise AssertionError(f"stage ran although nothing changed: {name} {request}")

    monkeypatch.setattr(engine, "execute", no_work)
    res = run(str(cfg), "-o", str(out), "--json", "--stage", "relgraph")
    assert res.exit_code == 0, res.stderr
    assert json.loads(res.stdout)["stages"][0]["status"] == "cached"
    assert (out / "relgraph.json").stat().st_mtime_ns == before
    monkeypatch.undo()

    # a changed option, and a changed input file the artifact records, both rerun the stage
    cfg = write_config(tmp_path, stages={"relgraph": {"options": {"samples": 600}}})
    res = run(str(cfg), "-o", str(out), "--json", "--stage", "relgraph")
    assert json.loads(res.stdout)["stages"][0]["status"] == "ok"
    res = run(str(cfg), "-o", str(out), "--json", "--stage", "relgraph", "--force")
    assert json.loads(res.stdout)["stages"][0]["status"] == "ok"


def test_recorded_input_change_reruns(tmp_path):
    import shutil

    asm = tmp_path / "block"
    shutil.copytree(SAMPLES / "block", asm)
    cfg = write_config(tmp_path, assembly=str(asm / "assembly.yaml"))
    out = tmp_path / "out"
    assert run(str(cfg), "-o", str(out), "--stage", "relgraph").exit_code == 0
    from maintplan_cli.pipeline.cache import Manifest

    recorded = Manifest(out).stages["relgraph"]["recorded_inputs"]
    assert str((asm / "assembly.yaml").resolve()) in recorded
    text = (asm / "assembly.yaml").read_text()
    (asm / "assembly.yaml").write_text(text + "\n# edited\n")
    res = run(str(cfg), "-o", str(out), "--json", "--stage", "relgraph")
    assert json.loads(res.stdout)["stages"][0]["status"] == "ok"


def test_failing_stage_stops_run_keeps_earlier_artifacts_and_resumes(tmp_path):
    bad_kb = tmp_path / "kb.yaml"
    bad_kb.write_text("kind: maintplan.kb\nschema_version: 1\ndata: {rules: 7}\n")
    cfg = write_config(tmp_path, kb=str(bad_kb))
    out = tmp_path / "out"
    res = run(str(cfg), "-o", str(out), "--json", "--stage", "relgraph", "--stage", "mp-plan")
    assert res.exit_code == 1, res.stderr
    summary = json.loads(res.stdout)
    st = {s["stage"]: s for s in summary["stages"]}
    assert summary["status"] == "failed" and st["mp-plan"]["status"] == "failed"
    assert "kb.yaml" in st["mp-plan"]["message"]
    assert "mp-plan failed (exit 1)" in res.stderr
    assert not (out / "mpset.json").exists()
    assert runner.invoke(app, ["validate", str(out / "relgraph.json")]).exit_code == 0
    cfg = write_config(tmp_path)  # fixed: the packaged knowledge base
    res = run(str(cfg), "-o", str(out), "--json", "--stage", "relgraph", "--stage", "mp-plan")
    assert res.exit_code == 0, res.stderr
    st = {s["stage"]: s for s in json.loads(res.stdout)["stages"]}
    assert st["relgraph"]["status"] == "cached" and st["mp-plan"]["status"] == "ok"
    assert (out / "mpset.json").exists()


def test_missing_upstream_names_the_stage_to_run(tmp_path):
    cfg = write_config(tmp_path)
    res = run(str(cfg), "-o", str(tmp_path / "out"), "--stage", "mp-plan")
    assert res.exit_code == 1
    assert "relgraph.json: missing; run the relgraph stage first" in res.stderr


def test_print_commands_and_unknown_stage(tmp_path):
    cfg = write_config(tmp_path)
    res = run(str(cfg), "-o", str(tmp_path / "out"), "--print-commands")
    assert res.exit_code == 0
    first = res.stdout.splitlines()[0]
    assert first.startswith("maintplan relgraph ") and "--samples 500" in first and "--seed 0" in first
    res = run(str(cfg), "-o", str(tmp_path / "out"), "--stage", "teleport")
    assert res.exit_code == 2 and "--stage teleport: unknown stage" in res.stderr


def test_makefile_chain_has_a_file_target_per_stage():
    """The Makefile's demo chain names every stage output with the stage that writes it."""
    import re

    from maintplan_cli.pipeline.stages import CHAIN
    from tests.conftest import REPO

    text = (REPO / "Makefile").read_text()
    rules = dict(re.findall(r"^\$\(OUT\)/(\S+):.*\n\t\$\(STAGE\) (\S+)", text, re.M))
    assert rules == {**{s.output: s.name for s in CHAIN}, "report.html": "report"}
