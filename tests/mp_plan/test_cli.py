"""``maintplan mp-plan``: outputs, exit codes 0/1/3 and one-line errors."""

from __future__ import annotations

import json
import shutil

import pytest
import yaml
from typer.testing import CliRunner

from maintplan_cli.cli.main import app
from maintplan_cli.mp_plan.kb import DEFAULT_KB_PATH
from tests.conftest import SAMPLES
from tests.mp_plan.data import POCKET

runner = CliRunner()


def relgraph(tmp_path, name: str) -> tuple:
    src = tmp_path / name
    shutil.copytree(SAMPLES / name, src)
    out = tmp_path / f"{name}.rg.json"
    res = runner.invoke(app, ["relgraph", str(src / "assembly.yaml"), "-o", str(out), "-n", "2000", "-q"])
    assert res.exit_code == 0, res.output
    return src / "assembly.yaml", out


def one_line_error(res, code: int) -> str:
    assert res.exit_code == code, res.output
    lines = [ln for ln in res.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1 and "Traceback" not in res.output, res.stderr
    return lines[0]


def test_text_to_stdout(tmp_path):
    _, rg = relgraph(tmp_path, "screwed_block")
    res = runner.invoke(app, ["mp-plan", str(rg), "--target", "block", "--format", "text", "-q"])
    assert res.exit_code == 0, res.output
    assert res.stdout.splitlines()[-1] == "free(block) <= pull[gr.2f, agpp(block)]"
    assert len(res.stdout.splitlines()) == 5


def test_bare_call_prints_the_json_artifact_as_help_says(tmp_path):
    _, rg = relgraph(tmp_path, "screwed_block")
    res = runner.invoke(app, ["mp-plan", str(rg), "--target", "block", "-q"])
    assert res.exit_code == 0, res.output
    doc = json.loads(res.stdout)
    assert doc["kind"] == "maintplan.mpset"
    text = runner.invoke(app, ["mp-plan", str(rg), "--target", "block", "--format", "text", "-q"]).stdout
    assert len(doc["data"]["primitives"]) == len(text.splitlines())  # the same plan, one primitive a line
    helptext = " ".join(runner.invoke(app, ["mp-plan", "--help"], terminal_width=200).output.split())
    assert "on stdout json" in helptext and "text on stdout" not in helptext


def test_json_artifact_deterministic_and_valid(tmp_path):
    _, rg = relgraph(tmp_path, "valve")
    outs = []
    for i in range(2):
        out = tmp_path / f"mp{i}.json"
        res = runner.invoke(app, ["mp-plan", str(rg), "--target", "valve", "-o", str(out), "--seed", "4", "--json"])
        assert res.exit_code == 0, res.output
        assert json.loads(res.stdout)["primitives"][-1] == "pull:valve"
        doc = json.loads(out.read_text())
        doc.pop("timing")
        outs.append(doc)
    assert outs[0] == outs[1]
    assert outs[0]["params"]["seed"] == 4 and outs[0]["inputs"][0]["role"] == "relgraph"
    assert runner.invoke(app, ["validate", str(tmp_path / "mp0.json")]).exit_code == 0
    assert len(outs[0]["data"]["primitives"]) == 10 and outs[0]["params"]["fcl"] is True


def test_reassemble_yaml(tmp_path):
    _, rg = relgraph(tmp_path, "block")
    out = tmp_path / "re.yaml"
    res = runner.invoke(app, ["mp-plan", str(rg), "--target", "block", "--reassemble", "-o", str(out), "-q"])
    assert res.exit_code == 0, res.output
    doc = yaml.safe_load(out.read_text())
    assert doc["data"]["mode"] == "reassemble"
    assert doc["data"]["primitives"][0]["text"] == "lin(block) <= put[gr.2f, free(block)]"


def test_unknown_target(tmp_path):
    _, rg = relgraph(tmp_path, "block")
    out = tmp_path / "x.json"
    res = runner.invoke(app, ["mp-plan", str(rg), "--target", "nope", "-o", str(out)])
    assert "unknown component 'nope'" in one_line_error(res, 1)
    assert not out.exists()


def test_changed_assembly_is_refused(tmp_path):
    asm, rg = relgraph(tmp_path, "block")
    asm.write_text(asm.read_text() + "\n# edited\n")
    res = runner.invoke(app, ["mp-plan", str(rg), "--target", "block"])
    assert "changed since it was made" in one_line_error(res, 1)


def test_other_assembly_is_refused(tmp_path):
    _, rg = relgraph(tmp_path, "block")
    res = runner.invoke(app, ["mp-plan", str(rg), "--target", "block",
                              "--assembly", str(SAMPLES / "valve" / "assembly.yaml")])
    assert "different assembly" in one_line_error(res, 1)
    ok = runner.invoke(app, ["mp-plan", str(rg), "--target", "block", "-q", "--format", "text",
                             "--assembly", str(tmp_path / "block" / "assembly.yaml")])
    assert ok.exit_code == 0, ok.output


def test_looping_kb(tmp_path):
    _, rg = relgraph(tmp_path, "screwed_block")
    doc = yaml.safe_load(DEFAULT_KB_PATH.read_text())
    doc["data"]["transitions"][1] = {"sdof": "fits", "op": "twist", "effect": "unscrew", "post": "rot"}
    kb = tmp_path / "loop.yaml"
    kb.write_text(yaml.safe_dump(doc))
    res = runner.invoke(app, ["mp-plan", str(rg), "--target", "block", "--kb", str(kb)])
    line = one_line_error(res, 1)
    assert "loop.yaml" in line and "rules loop" in line


def test_kb_missing_rule(tmp_path):
    _, rg = relgraph(tmp_path, "screwed_block")
    doc = yaml.safe_load(DEFAULT_KB_PATH.read_text())
    doc["data"]["transitions"] = [t for t in doc["data"]["transitions"] if t["sdof"] != "rot"]
    kb = tmp_path / "kb.yaml"
    kb.write_text(yaml.safe_dump(doc))
    res = runner.invoke(app, ["mp-plan", str(rg), "--target", "block", "--kb", str(kb)])
    assert "in state rot" in one_line_error(res, 1)


def test_no_solution_exit_3(tmp_path):
    asm = tmp_path / "pocket.yaml"
    asm.write_text(yaml.safe_dump({"kind": "maintplan.assembly", "schema_version": 1, "data": POCKET}))
    rg = tmp_path / "rg.json"
    assert runner.invoke(app, ["relgraph", str(asm), "-o", str(rg), "-n", "500", "-q"]).exit_code == 0
    res = runner.invoke(app, ["mp-plan", str(rg), "--target", "part", "-o", str(tmp_path / "mp.json")])
    line = one_line_error(res, 3)
    assert "part is fixed" in line and "lid" in line
    assert not (tmp_path / "mp.json").exists()


@pytest.mark.parametrize("fmt", ["xml"])
def test_bad_format(tmp_path, fmt):
    _, rg = relgraph(tmp_path, "block")
    res = runner.invoke(app, ["mp-plan", str(rg), "--target", "block", "--format", fmt])
    assert res.exit_code == 2


def test_no_fcl_uses_bounds(tmp_path):
    _, rg = relgraph(tmp_path, "valve")
    out = tmp_path / "mp.json"
    res = runner.invoke(app, ["mp-plan", str(rg), "--target", "valve", "--no-fcl", "-o", str(out), "-q"])
    assert res.exit_code == 0, res.output
    checks = {p["check"] for p in json.loads(out.read_text())["data"]["primitives"]}
    assert checks == {"bounds", "axis"}
