"""Regression cases: inputs the fuzzing found accepted, crashing or hanging, kept as small files.

Each must be refused with exit 1 and one line on stderr that names the file (and says
what is wrong); nothing may be written. A few run as separate processes, so that the
real stderr (warnings, tracebacks, typer's usage output) is what is judged. The batch
case checks that a dataset folder whose assembly.yaml is broken fails its job instead of
being derived from the meshes beside it.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from tests.fuzz.harness import Case, run_case

CASES = Path(__file__).parent / "cases"
REPO = Path(__file__).resolve().parents[2]

# file -> (command, words the error line must hold besides the file name)
REGRESSIONS = {
    "beliefs_probability_1.5.json": (["validate"], ["less than or equal to 1"]),
    "sequence_order_lost_entry.json": (["validate"], ["steps"]),
    "mpset_negative_force.json": (["validate"], ["force"]),
    "mpset_requires_cycle.json": (["validate"], ["precedence cycle"]),
    "mpset_dangling_requires.json": (["validate"], ["pull:ghost"]),
    "detections_list_id.json": (["validate"], ["component"]),
    "voxelmap_shape_payload.json": (["validate"], ["log_odds"]),
    "asdmap_occupancy.json": (["validate"], ["occupancy"]),
    "nan_vertex.stl": (["voxelize", "--box", "0,0,0,0.1,0.1,0.1", "--resolution", "0.02", "--unit", "m", "-o", "@out.json",
                        "--mesh"], ["non-finite vertex"]),
    "run_negative_seed.yaml": (["run", "-o", "@runout", "--stage", "relgraph"], ["data.seed", "greater than or equal to 0"]),
    "voxelmap_clamp_order.json": (["asd", "-o", "@out.json"], ["clamp_min 0.98 must be below clamp_max"]),
    "mpset_deep_nesting.json": (["validate"], ["nested deeper"]),
    "overflow_1e300.atsp": (["sequence", "--time-limit", "1", "-o", "@out.json", "--tsplib"], ["add up"]),
    "inf_weight.atsp": (["sequence", "-o", "@out.json", "--tsplib"], ["not finite"]),
    "precedence_cycle.sop": (["sequence", "-o", "@out.json", "--tsplib"], ["precedence cycle: "]),
    "zero_area_meshes": (["relgraph", "--unit", "m", "-n", "200", "-o", "@out.json"], ["block.stl", "zero area"]),
}


@pytest.mark.parametrize("name", sorted(REGRESSIONS))
def test_regression_case_refused(name, tmp_path):
    src = CASES / name
    if src.is_dir():
        shutil.copytree(src, tmp_path / name)
    else:
        shutil.copy(src, tmp_path / name)
    argv, words = REGRESSIONS[name]
    case = Case("regression", name, argv + [f"@{name}"], expect="reject", names=(name,))
    out = run_case(case, tmp_path)
    assert not out.problems, out.problems
    assert out.code == 1, out.stderr
    for w in words:
        assert w in out.stderr, out.stderr


SUBPROCESS = [
    (["validate", "mpset_deep_nesting.json"], "mpset_deep_nesting.json"),
    (["sequence", "--tsplib", "overflow_1e300.atsp", "--time-limit", "1", "-o", "o.json"], "overflow_1e300.atsp"),
    (["sequence", "--tsplib", "precedence_cycle.sop", "-o", "o.json"], "precedence_cycle.sop"),
    (["sequence", "--tsplib", "inf_weight.atsp", "-o", "inf_weight.atsp"], "inf_weight.atsp"),  # output = input
    (["sequence", "--tsplib", "inf_weight.atsp", "--time-limit", "abc", "-o", "o.json"], "--time-limit"),
    (["sequence", "--tsplib", "inf_weight.atsp", "--time-limit", "1e400", "-o", "o.json"], "--time-limit"),
]


@pytest.mark.parametrize("argv,named", SUBPROCESS, ids=[" ".join(a[:3]) + f" {i}" for i, (a, _) in enumerate(SUBPROCESS)])
def test_as_a_process_one_line_no_file(argv, named, tmp_path):
    for f in CASES.iterdir():
        if f.is_file():
            shutil.copy(f, tmp_path / f.name)
    before = {p.name: p.stat().st_mtime_ns for p in tmp_path.iterdir()}
    env = {**os.environ, "PYTHONPATH": str(REPO)}
    r = subprocess.run([sys.executable, "-m", "maintplan_cli", *argv], cwd=tmp_path, capture_output=True, text=True,
                       timeout=120, env=env)
    lines = [ln for ln in r.stderr.splitlines() if ln.strip()]
    assert r.returncode in (1, 2), r.stderr
    assert len(lines) == 1 and named in lines[0] and "Traceback" not in r.stderr, r.stderr
    assert {p.name: p.stat().st_mtime_ns for p in tmp_path.iterdir()} == before


def test_batch_with_a_broken_model_fails_its_job(tmp_path):
    """A folder whose assembly.yaml is broken is a failed job, not a model derived from its meshes."""
    data = tmp_path / "data"
    shutil.copytree(REPO / "sample_assemblies" / "block", data / "block", ignore=shutil.ignore_patterns("*.md"))
    text = (data / "block" / "assembly.yaml").read_text()
    (data / "block" / "assembly.yaml").write_text(text.replace("maintplan.assembly", "maintplan.scene"))
    from typer.testing import CliRunner

    from maintplan_cli.cli.main import app

    r = CliRunner().invoke(app, ["batch", str(data), "-o", str(tmp_path / "out"), "--stages", "relgraph",
                                 "--workers", "1", "--no-html", "-q"])
    rows = [json.loads(ln) for ln in (tmp_path / "out" / "results.jsonl").read_text().splitlines()]
    assert rows and all(row.get("status") != "ok" for row in rows), (r.output, rows)
