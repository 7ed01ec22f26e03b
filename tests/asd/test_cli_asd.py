"""maintplan asd through CliRunner: defaults, artifact contents, plots, bad input."""

from __future__ import annotations

import json

import numpy as np
import pytest
from typer.testing import CliRunner

from maintplan_cli.artifacts.asdmap import ASDMap
from maintplan_cli.artifacts.io import check_inputs, read_artifact, write_artifact
from maintplan_cli.asd.lookup import ASDResult
from maintplan_cli.cli.main import app
from maintplan_cli.mapping.grid import VoxelGrid

runner = CliRunner()


@pytest.fixture
def voxelmap(tmp_path):
    occ = np.zeros((40, 32, 24), bool)
    occ[:, :, :3] = True
    occ[20:26, 10:14, 3:15] = True
    p = tmp_path / "map.json"
    write_artifact(p, VoxelGrid.from_occupancy(occ, [-0.2, -0.16, 0.0], 0.01).to_artifact())
    return p


def test_defaults_give_a_useful_division(tmp_path, voxelmap):
    out = tmp_path / "sub" / "asd.json"
    out.parent.mkdir()
    r = runner.invoke(app, ["asd", str(voxelmap), "-o", str(out), "--plot", str(tmp_path / "plots"), "--json"])
    assert r.exit_code == 0, r.stderr
    s = json.loads(r.stdout)
    assert s["leaves"] > 8 and s["max_depth"] == 3 and len(s["leaves_per_depth"]) == 4
    art = read_artifact(out, ASDMap)
    assert art.data.voxelmap == "../map.json" and art.inputs[0].role == "voxelmap"
    check_inputs(out, art.inputs)
    assert art.data.s_min == pytest.approx(art.data.params.s_max / 8)
    assert {"read_s", "divide_s"} <= set(art.timing)
    res = ASDResult.load(out)
    assert res.step_at([[0.03, -0.04, 0.06]])[0] == pytest.approx(art.data.s_min)  # next to the obstacle
    for f in s["plots"]:
        assert open(f, "rb").read(8) == b"\x89PNG\r\n\x1a\n"


def test_explicit_parameters_are_recorded(tmp_path, voxelmap):
    out = tmp_path / "a.json"
    r = runner.invoke(app, ["asd", str(voxelmap), "-o", str(out), "--s-max", "0.2", "--rho-limit", "0.3",
                            "--max-depth", "2", "--unknown", "free"])
    assert r.exit_code == 0, r.stderr
    d = read_artifact(out, ASDMap).data
    assert d.params.s_max == 0.2 and d.params.rho_limit == 0.3 and d.params.max_depth == 2
    assert d.params.unknown == "free" and max(lf.depth for lf in d.leaves) <= 2


@pytest.mark.parametrize("args, text", [
    (["--s-max", "0"], "--s-max"), (["--s-max", "-1"], "--s-max"), (["--rho-limit", "1.2"], "--rho-limit"),
    (["--rho-limit", "-0.1"], "--rho-limit"), (["--max-depth", "-1"], "--max-depth"), (["--unknown", "maybe"], "unknown"),
])
def test_bad_parameters_are_usage_errors_one_line(tmp_path, voxelmap, args, text):
    r = runner.invoke(app, ["asd", str(voxelmap), "-o", str(tmp_path / "a.json"), *args])
    assert r.exit_code == 2, r.stderr  # a bad option value: usage
    lines = [ln for ln in r.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1 and text in lines[0] and "Traceback" not in r.stderr
    assert not (tmp_path / "a.json").exists()


def test_empty_or_wrong_map(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({"kind": "maintplan.voxelmap", "schema_version": 1, "data": {
        "origin": [0, 0, 0], "resolution": 0.1, "shape": [0, 2, 2],
        "log_odds": {"dtype": "float32", "shape": [0, 2, 2], "data": "eJwDAAAAAAE="},
        "known": {"dtype": "bool", "shape": [0, 2, 2], "data": "eJwDAAAAAAE="}}}))
    r = runner.invoke(app, ["asd", str(bad), "-o", str(tmp_path / "a.json")])
    assert r.exit_code == 1 and "empty" in r.stderr
    r = runner.invoke(app, ["asd", str(tmp_path / "none.json"), "-o", str(tmp_path / "a.json")])
    assert r.exit_code == 1 and "no such file" in r.stderr
