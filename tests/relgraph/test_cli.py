"""``maintplan relgraph``: outputs, determinism, options and bad input (exit 1, one line)."""

from __future__ import annotations

import json
import shutil

import pytest
import yaml
from typer.testing import CliRunner

from maintplan_cli.cli.main import app

runner = CliRunner()


def _run(*args):
    return runner.invoke(app, ["relgraph", *map(str, args)])


def test_model_to_relgraph(samples, tmp_path):
    out = tmp_path / "rg.json"
    res = _run(samples / "valve" / "assembly.yaml", "-o", out, "--samples", "1000", "--json", "-q")
    assert res.exit_code == 0, res.output
    summary = json.loads(res.stdout)
    assert summary["components"]["connector"] == "lin"
    doc = json.loads(out.read_text())
    assert doc["kind"] == "maintplan.relgraph"
    assert doc["params"] == {"seed": 0, "n_samples": 1000, "verify": False}
    assert doc["inputs"][0]["path"].endswith("assembly.yaml")
    assert runner.invoke(app, ["validate", str(out)]).exit_code == 0


def test_deterministic_except_timing(samples, tmp_path):
    docs = []
    for name in ("a.json", "b.json"):
        res = _run(samples / "puzzle" / "assembly.yaml", "-o", tmp_path / name, "--seed", "3", "-n", "500", "-q")
        assert res.exit_code == 0
        doc = json.loads((tmp_path / name).read_text())
        doc.pop("timing")
        docs.append(doc)
    assert docs[0] == docs[1]


def test_verify_and_plot(samples, tmp_path):
    res = _run(samples / "block" / "assembly.yaml", "-o", tmp_path / "rg.yaml", "-n", "500", "--verify",
               "--plot", tmp_path / "plots", "--json", "-q")
    assert res.exit_code == 0, res.output
    assert json.loads(res.stdout)["verify_passed"] is True
    pngs = sorted((tmp_path / "plots").iterdir())
    assert [p.name for p in pngs] == ["base.png", "block.png"]
    assert all(p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" for p in pngs)
    doc = yaml.safe_load((tmp_path / "rg.yaml").read_text())
    assert all(v["passed"] for v in doc["data"]["verify"])


def test_mesh_folder_and_emit_model(samples, tmp_path):
    folder = tmp_path / "parts"
    folder.mkdir()
    for f in (samples / "screwed_block").glob("*.stl"):
        shutil.copy(f, folder / f.name)
    res = _run(folder, "-o", tmp_path / "rg.json", "--emit-model", tmp_path / "model.yaml", "-n", "500", "--json",
               "-q")
    assert res.exit_code == 0, res.output
    sdof = json.loads(res.stdout)["components"]
    assert sdof == {"base": "fix", "block": "fix", "screw_1": "rot", "screw_2": "rot"}
    model = yaml.safe_load((tmp_path / "model.yaml").read_text())
    assert model["kind"] == "maintplan.assembly"
    assert {c["mesh"] for c in model["data"]["components"]} == {f"parts/{p}.stl" for p in sdof}
    again = _run(tmp_path / "model.yaml", "-o", tmp_path / "rg2.json", "-n", "500", "--json", "-q")
    assert json.loads(again.stdout)["components"] == sdof
    _run(folder, "-o", tmp_path / "rg3.json", "-n", "500", "-q")
    one, two = (json.loads((tmp_path / n).read_text()) for n in ("rg.json", "rg3.json"))
    one.pop("timing"), two.pop("timing")
    assert one == two  # same meshes and seed: the same artifact


def test_unit_guess_warns(tmp_path):
    import trimesh

    folder = tmp_path / "mm_parts"
    folder.mkdir()
    trimesh.creation.box(bounds=[[0, 0, 0], [25, 25, 10]]).export(folder / "plate.stl")
    trimesh.creation.box(bounds=[[0, 0, 10], [10, 10, 20]]).export(folder / "cube.stl")
    res = runner.invoke(app, ["relgraph", str(folder), "-o", str(tmp_path / "rg.json"), "-n", "300", "--json"])
    assert res.exit_code == 0, res.output
    assert "read as mm" in res.stderr
    assert json.loads(res.stdout)["components"] == {"cube": "agpp", "plate": "agpp"}


def _bad_model(tmp_path, connections, components=None):
    doc = {
        "kind": "maintplan.assembly",
        "schema_version": 1,
        "data": {"components": components or [{"id": "a"}, {"id": "b"}], "connections": connections},
    }
    p = tmp_path / "bad.yaml"
    p.write_text(yaml.safe_dump(doc))
    return p


PLANE = {"ssr": "congruent", "fg": "plane", "origin": [0, 0, 0], "axis": [0, 0, 1]}


@pytest.mark.parametrize(
    "connections,needle",
    [
        ([{"a": "a", "b": "ghost", "features": [PLANE]}], "ghost"),
        ([{"a": "a", "b": "b", "features": [{**PLANE, "ssr": "glued"}]}], "ssr"),
        ([{"a": "a", "b": "b", "features": [{**PLANE, "fg": "sphere"}]}], "fg"),
        ([{"a": "a", "b": "b", "features": [{**PLANE, "axis": [0, 0, 0]}]}], "zero vector"),
        ([{"a": "a", "b": "b", "features": [{**PLANE, "axis": [0, float("nan"), 1]}]}], "axis"),
    ],
)
def test_bad_model_exit_1_one_line(tmp_path, connections, needle):
    out = tmp_path / "rg.json"
    res = runner.invoke(app, ["relgraph", str(_bad_model(tmp_path, connections)), "-o", str(out)])
    assert res.exit_code == 1
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and needle in lines[0] and "bad.yaml" in lines[0]
    assert not out.exists()


def test_bad_mesh_exit_1(tmp_path):
    folder = tmp_path / "parts"
    folder.mkdir()
    (folder / "broken.stl").write_bytes(b"solid x\nfacet nonsense\n")
    (folder / "empty.obj").write_text("# nothing\n")
    res = runner.invoke(app, ["relgraph", str(folder), "-o", str(tmp_path / "rg.json")])
    assert res.exit_code == 1
    line = res.stderr.strip().splitlines()
    assert len(line) == 1 and ("broken.stl" in line[0] or "empty.obj" in line[0])


def test_missing_mesh_in_model_for_verify(tmp_path):
    comps = [{"id": "a", "mesh": "nope.stl"}, {"id": "b"}]
    p = _bad_model(tmp_path, [{"a": "a", "b": "b", "features": [PLANE]}], comps)
    res = runner.invoke(app, ["relgraph", str(p), "-o", str(tmp_path / "rg.json"), "--verify"])
    assert res.exit_code == 1 and "nope.stl" in res.stderr and "components[0].mesh" in res.stderr


def test_usage_errors(samples, tmp_path):
    res = _run(samples / "block" / "assembly.yaml", "-o", tmp_path / "rg.json", "--emit-model", tmp_path / "m.yaml")
    assert res.exit_code == 2 and "mesh folder" in res.stderr
    res = _run(samples / "block" / "assembly.yaml", "-o", tmp_path / "rg.json", "--unit", "inch")
    assert res.exit_code == 2


def test_empty_folder(tmp_path):
    res = runner.invoke(app, ["relgraph", str(tmp_path), "-o", str(tmp_path / "rg.json")])
    assert res.exit_code == 1 and "no STL/OBJ" in res.stderr
