"""Smoke test: the whole chain on a sample assembly in a small scene, then nothing to redo."""

from __future__ import annotations

import json

import pytest
import yaml
from typer.testing import CliRunner

from maintplan_cli.cli.main import app
from tests.conftest import SAMPLES

runner = CliRunner()


@pytest.mark.slow
def test_chain_on_screwed_block(tmp_path):
    model = SAMPLES / "screwed_block" / "assembly.yaml"
    scene = {"kind": "maintplan.scene", "schema_version": 1, "data": {
        "name": "block_cell", "robot": "sphere:0.01", "resolution": 0.02,
        "workspace": {"min": [-0.2, -0.2, -0.02], "max": [0.2, 0.2, 0.3]},
        "static": [{"name": "table", "box": [0.4, 0.4, 0.02], "pose": {"position": [0.0, 0.0, -0.01]}}],
        "assembly": {"model": str(model)},
        "cameras": [{"name": "cam", "pose": {"position": [0.0, 0.0, 0.6], "quaternion": [1, 0, 0, 0]}}]}}
    (tmp_path / "scene.yaml").write_text(yaml.safe_dump(scene))
    config = {"kind": "maintplan.runconfig", "schema_version": 1, "data": {
        "assembly": str(model), "target": "block", "scene": "scene.yaml",
        "stages": {"relgraph": {"options": {"samples": 2000}}, "mp-plan": {"options": {"fcl": False}},
                   "simulate": {"options": {"frames": 5}},
                   "pathplan": {"enabled": False}}}}
    cfg = tmp_path / "run.yaml"
    cfg.write_text(yaml.safe_dump(config))
    out = tmp_path / "out"
    res = runner.invoke(app, ["run", str(cfg), "-o", str(out), "--json"])
    assert res.exit_code == 0, res.stderr
    st = {s["stage"]: s for s in json.loads(res.stdout)["stages"]}
    ran = ["relgraph", "mp-plan", "simulate", "fuse", "sequence", "voxelize", "asd", "compile-dsl", "report"]
    assert [k for k, v in st.items() if v["status"] == "ok"] == ran
    assert st["pathplan"]["status"] == "disabled"
    artifacts = sorted(str(p) for p in out.glob("*.json") if not p.name.startswith("."))
    assert len(artifacts) == 7
    res = runner.invoke(app, ["validate", *artifacts, "--check-inputs"])
    assert res.exit_code == 0, res.stderr
    assert runner.invoke(app, ["compile-dsl", "--check", str(out / "program.mpl")]).exit_code == 0
    seq = json.loads((out / "sequence.json").read_text())["data"]["order"]
    assert seq[-1] == "pull:block" and len(seq) == 5
    html = (out / "report.html").read_text()
    assert 'id="program"' in html and "pull:block" in html and (out / "scene.glb").stat().st_size > 1000
    res = runner.invoke(app, ["run", str(cfg), "-o", str(out), "--json"])
    assert {s["status"] for s in json.loads(res.stdout)["stages"]} == {"cached", "disabled"}
