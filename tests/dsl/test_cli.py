"""``maintplan compile-dsl``: exit codes, file:line:col reports, reformat, run and dry run."""

from __future__ import annotations

import json
import re

from typer.testing import CliRunner

from maintplan_cli.cli.main import app
from tests.dsl.fixtures import write_valve

runner = CliRunner()
LOCATED = re.compile(r"^\S+:\d+:\d+: error: ")


def _invoke(*args):
    return runner.invoke(app, ["compile-dsl", *map(str, args)])


def test_compile_check_run_round_trip(valve, tmp_path):
    out = tmp_path / "program.mpl"
    r = _invoke(valve["sequence"], "--paths", valve["paths"], "-o", out, "--json", "--seed", 3)
    assert r.exit_code == 0, r.output
    summary = json.loads(r.stdout.splitlines()[0])
    assert summary["statements"] == 16 and summary["guarded"] and summary["paths"]
    first = out.read_bytes()
    assert _invoke(valve["sequence"], "--paths", valve["paths"], "-o", out).exit_code == 0
    assert out.read_bytes() == first  # same inputs, same program
    assert _invoke("--check", out).exit_code == 0
    trace = tmp_path / "trace.json"
    r = _invoke("--run", out, "--trace", trace, "--dry-run", valve["voxelmap"])
    assert r.exit_code == 0, r.output
    art = json.loads(trace.read_text())
    assert art["kind"] == "maintplan.trace" and art["data"]["outcome"] == "completed" and art["data"]["dry_run"]
    assert runner.invoke(app, ["validate", str(trace)]).exit_code == 0
    again = tmp_path / "trace2.json"
    assert _invoke("--run", out, "--trace", again, "--dry-run", valve["voxelmap"]).exit_code == 0
    assert again.read_bytes() == trace.read_bytes()  # same program and map: byte-identical trace


def test_check_reports_every_error_with_caret_and_exit_1(valve_program):
    path, text = valve_program
    path.write_text(text.replace("with sd.M4 from screw_1", "with sd.M9 from screw_1").replace("pull valve", "pull vlave"))
    r = _invoke("--check", path)
    assert r.exit_code == 1
    lines = r.stderr.splitlines()
    located = [ln for ln in lines if LOCATED.match(ln)]
    assert len(located) == 3 and "unknown tool 'sd.M9'" in located[0] and "'vlave' is not in the assembly" in located[1]
    assert "the transition names 'valve' but the pull acts on 'vlave'" in located[2]
    assert lines[2].lstrip().startswith("^") and "Traceback" not in r.output


def test_syntax_error_in_check(tmp_path):
    p = tmp_path / "x.mpl"
    p.write_text("program x;\nmove to ;\n")
    r = _invoke("--check", p)
    assert r.exit_code == 1
    assert r.stderr.startswith(f"{p}:2:9: error: missing a name or a string before ';'")


def test_reformat_in_place_and_to_output(tmp_path):
    p = tmp_path / "x.mpl"
    p.write_text("program   x;  // keep\ntool g;pose a=[0,0,1.50];\n  move to a;\n")
    out = tmp_path / "y.mpl"
    assert _invoke("--reformat", p, "-o", out).exit_code == 0
    assert out.read_text() == "program x; // keep\n\ntool g;\n\npose a = [0, 0, 1.5];\n\nmove to a;\n"
    assert _invoke("--reformat", p).exit_code == 0
    assert p.read_text() == out.read_text()


def test_dry_run_failure_names_the_statement(tmp_path):
    files = write_valve(tmp_path, obstacle=True)
    out = tmp_path / "program.mpl"
    assert _invoke(files["sequence"], "--paths", files["paths"], "-o", out, "-q").exit_code == 0
    trace = tmp_path / "trace.json"
    r = _invoke("--run", out, "--dry-run", files["voxelmap"], "--trace", trace)
    assert r.exit_code == 1
    assert LOCATED.match(r.stderr) and "collision" in r.stderr.splitlines()[0]
    assert "move to connector.pull.approach" in r.stderr.splitlines()[1]
    assert json.loads(trace.read_text())["data"]["outcome"] == "failed"


def test_usage_and_input_errors(valve, tmp_path):
    assert _invoke().exit_code == 2
    assert _invoke("--check", tmp_path / "a.mpl", "--reformat", tmp_path / "b.mpl").exit_code == 2
    assert _invoke(valve["sequence"]).exit_code == 2  # no -o
    r = _invoke("--check", tmp_path / "none.mpl")
    assert r.exit_code == 1 and "no such file" in r.stderr and len(r.stderr.strip().splitlines()) == 1
    r = _invoke(valve["mpset"], "-o", tmp_path / "p.mpl")
    assert r.exit_code == 1 and "expected 'maintplan.sequence'" in r.stderr
    bad = tmp_path / "bin.mpl"
    bad.write_bytes(b"program x;\n\xff\xfe")
    r = _invoke("--check", bad)
    assert r.exit_code == 1 and f"{bad}:2:1: error: not UTF-8" in r.stderr


def test_robot_spelling_is_checked_before_the_header(valve, tmp_path):
    out = tmp_path / "p.mpl"
    r = _invoke(valve["sequence"], "--paths", valve["paths"], "-o", out, "--robot", "ur55")
    assert r.exit_code == 2 and "--robot ur55: not a known robot" in r.stderr and "did you mean 'ur5'" in r.stderr
    assert len(r.stderr.strip().splitlines()) == 1 and not out.exists()
    r = _invoke(valve["sequence"], "--paths", valve["paths"], "-o", out, "--robot", "sphere:-1")
    assert r.exit_code == 1 and "sphere" in r.stderr and not out.exists()
    r = _invoke(valve["sequence"], "--paths", valve["paths"], "-o", out, "--robot", "sphere:0.02")
    assert r.exit_code == 0, r.output
    assert "sphere:0.02" in out.read_text()
