"""maintplan batch: expected rows on the samples (one broken), resume, engines agree, print-commands."""

from __future__ import annotations

import json
import os
from pathlib import Path

import pytest
from typer.testing import CliRunner

from maintplan_cli.cli.main import app
from maintplan_cli.pipeline.batch import job_seed
from maintplan_cli.pipeline.batch_results import load_rows
from tests.conftest import SAMPLES

runner = CliRunner()


def strip_times(obj):
    """Rows without their timings: the part that must not depend on engine or worker count."""
    if isinstance(obj, dict):
        return {k: strip_times(v) for k, v in obj.items() if k != "time"}
    if isinstance(obj, list):
        return [strip_times(v) for v in obj]
    return obj


@pytest.fixture(scope="module")
def dataset(tmp_path_factory) -> Path:
    root = tmp_path_factory.mktemp("dataset")
    for name in ("block", "screwed_block"):
        os.symlink(SAMPLES / name, root / name)
    broken = root / "broken"
    broken.mkdir()
    (broken / "assembly.yaml").write_text(
        "kind: maintplan.assembly\nschema_version: 1\ndata:\n  components: [{id: a}, {id: b}]\n"
        "  connections: [{a: a, b: ghost, features: [{ssr: congruent, fg: plane, origin: [0,0,0], axis: [0,0,1]}]}]\n"
    )
    (root / "notes").mkdir()
    (root / "notes" / "README.txt").write_text("not an assembly")
    (root / "batch.yaml").write_text("options:\n  relgraph: {samples: 400}\n  mp-plan: {fcl: false}\n")
    return root


def batch(*args: str):
    return runner.invoke(app, ["batch", *args])


@pytest.fixture(scope="module")
def first_run(dataset, tmp_path_factory):
    out = tmp_path_factory.mktemp("results")
    res = batch(str(dataset), "-o", str(out), "--workers", "2", "--seed", "3", "--json")
    assert res.exit_code == 0, res.stderr
    return out, json.loads(res.stdout)


def test_expected_rows_and_summary(first_run):
    out, summary = first_run
    rows = load_rows(out / "results.jsonl")
    key = {(r["job"], r["target"]): r for r in rows}
    # one row per (assembly, target), every component tried; the broken one is a row, not a crash
    assert sorted(key) == [("block", "base"), ("block", "block"), ("broken", "a"), ("broken", "b"),
                           ("screwed_block", "base"), ("screwed_block", "block"), ("screwed_block", "screw_1"),
                           ("screwed_block", "screw_2")]
    for t in ("a", "b"):
        bad = key[("broken", t)]
        assert bad["status"] == "failed" and bad["failed_stage"] == "relgraph" and bad["exit_code"] == 1
        assert "'ghost' is not in components" in bad["reason"] and bad["stages"]["mp-plan"]["status"] == "skipped"
    blk = key[("screwed_block", "block")]
    assert blk["status"] == "ok" and blk["counts"]["primitives"] == 5 and blk["counts"]["blocked"] == 2
    assert key[("block", "block")]["counts"] == {"components": 2, "connections": 1, "primitives": 1, "blocked": 0}
    assert all(r["seed"] == job_seed(3, r["job"]) for r in rows)
    assert summary["skipped_folders"] == [{"folder": "notes", "reason": "no maintplan.assembly model and no "
                                                                         "top-level mesh files"}]
    assert summary["stages"]["relgraph"]["attempted"] == 8 and summary["stages"]["relgraph"]["ok"] == 6
    assert summary["failure_reasons"][0]["count"] == 2
    csv_lines = (out / "results.csv").read_text().splitlines()
    assert len(csv_lines) == 9 and csv_lines[0].startswith("job,assembly,target,seed,status")
    html = (out / "summary.html").read_text()
    assert 'id="stages"' in html and "data:image/png;base64," in html


def test_resume_redoes_nothing_and_loses_nothing(dataset, first_run):
    out, _ = first_run
    before = load_rows(out / "results.jsonl")
    results = sorted((out / "jobs").glob("*/result.json"))
    stamps = {p: p.stat().st_mtime_ns for p in results}
    # an interrupted batch: one job's result never got written
    lost = out / "jobs" / "block" / "result.json"
    lost.unlink()
    res = batch(str(dataset), "-o", str(out), "--workers", "2", "--seed", "3", "--resume", "--quiet")
    assert res.exit_code == 0, res.stderr
    assert strip_times(load_rows(out / "results.jsonl")) == strip_times(before)
    for p in results:
        if p != lost:
            assert p.stat().st_mtime_ns == stamps[p], f"{p} was redone"
    assert lost.exists()
    # a changed parameter is a different job: the seed changes every job's key
    res = batch(str(dataset), "-o", str(out), "--seed", "4", "--resume", "--quiet", "--job", "block", "--workers", "1")
    assert res.exit_code == 0
    assert json.loads(lost.read_text())["rows"][0]["seed"] == job_seed(4, "block")


def test_rows_do_not_depend_on_workers_or_engine(dataset, first_run, tmp_path):
    out, _ = first_run
    reference = strip_times(load_rows(out / "results.jsonl"))
    pytest.importorskip("distributed", reason="Dask engine not installed (pip install 'dask[distributed]')")
    # the reference ran on 2 local processes; here 1 Dask worker on loopback
    res = batch(str(dataset), "-o", str(tmp_path / "dask"), "--scheduler", "local", "--workers", "1", "--seed", "3",
                "--quiet", "--no-html")
    assert res.exit_code == 0, res.stderr
    assert strip_times(load_rows(tmp_path / "dask" / "results.jsonl")) == reference


def test_print_commands_one_per_job(dataset, tmp_path):
    res = batch(str(dataset), "-o", str(tmp_path / "r"), "--print-commands", "--seed", "3")
    assert res.exit_code == 0, res.stderr
    lines = res.stdout.splitlines()
    assert len(lines) == 3 and all(" --job " in ln and "--seed 3" in ln for ln in lines)
    assert lines[0].endswith("--job block")


def test_bad_stage_list_is_a_usage_error(dataset, tmp_path):
    res = batch(str(dataset), "-o", str(tmp_path / "r"), "--stages", "mp-plan")
    assert res.exit_code == 2 and "mp-plan needs relgraph" in res.stderr
    res = batch(str(dataset), "-o", str(tmp_path / "r"), "--stages", "relgraph,teleport")
    assert res.exit_code == 2 and "unknown stage 'teleport'" in res.stderr


def test_shared_mesh_assemblies(shared_data, tmp_path):
    """Mesh folders (unit from assembly.json) are jobs too; peg-in-hole only, to stay quick."""
    root = tmp_path / "ds"
    root.mkdir()
    os.symlink(shared_data / "assemblies" / "factory_round_peg_hole_8mm", root / "peg_hole")
    res = batch(str(root), "-o", str(tmp_path / "r"), "--workers", "1", "--stages", "relgraph", "--quiet")
    assert res.exit_code == 0, res.stderr
    rows = load_rows(tmp_path / "r" / "results.jsonl")
    assert [(r["job"], r["target"]) for r in rows] == [("peg_hole", "hole"), ("peg_hole", "peg")]
    assert all(r["status"] == "ok" and r["counts"]["components"] == 2 for r in rows), rows


def test_generated_dataset_is_seeded_and_runs(tmp_path):
    ds = tmp_path / "gen"
    assert batch(str(ds), "--generate", "3", "--seed", "5", "--quiet").exit_code == 0
    again = tmp_path / "gen2"
    assert batch(str(again), "--generate", "3", "--seed", "5", "--quiet").exit_code == 0
    names = sorted(p.name for p in ds.iterdir())
    assert names == ["gen_00000", "gen_00001", "gen_00002"]
    for n in names:
        assert (ds / n / "assembly.json").read_text() == (again / n / "assembly.json").read_text()
    res = batch(str(ds), "--generate", "3", "--quiet")
    assert res.exit_code == 1 and "not empty" in res.stderr
    res = batch(str(ds), "-o", str(tmp_path / "r"), "--max-targets", "1", "--workers", "1", "--quiet", "--json",
                "--no-html")
    assert res.exit_code == 0, res.stderr
    summary = json.loads(res.stdout)
    assert summary["rows"] == 3 and summary["ok"] == 3, summary


def test_bad_folder_config_met_mid_scan_exits_1_naming_it(tmp_path):
    """The pool reads the dataset while jobs run: a bad batch.yaml found on the way still stops with exit 1."""
    root = tmp_path / "ds"
    root.mkdir()
    for name in ("a_block", "b_block"):
        os.symlink(SAMPLES / "block", root / name)
    bad = root / "c_bad"
    bad.mkdir()
    (bad / "assembly.yaml").write_text((SAMPLES / "block" / "assembly.yaml").read_text())
    (bad / "batch.yaml").write_text("targetz: [a]\n")
    res = batch(str(root), "-o", str(tmp_path / "out"), "--stages", "relgraph", "--workers", "2")
    assert res.exit_code == 1
    assert "c_bad/batch.yaml: targetz" in res.stderr and "Traceback" not in res.stderr
    assert not (tmp_path / "out" / "results.jsonl").exists()


def test_results_of_another_batch_are_refused_unless_resume_or_force(dataset, first_run, tmp_path):
    import shutil

    out = tmp_path / "results"
    shutil.copytree(first_run[0], out)
    (out / "jobs" / "stale_job").mkdir()  # a job of the earlier batch
    res = batch(str(dataset), "-o", str(out), "--workers", "1", "--seed", "3")
    assert res.exit_code == 1 and "holds the results of another batch" in res.stderr and "--force" in res.stderr
    assert (out / "jobs" / "stale_job").is_dir()  # refused before touching anything
    assert batch(str(dataset), "-o", str(out), "--resume", "--force").exit_code == 2
    res = batch(str(dataset), "-o", str(out), "--workers", "1", "--seed", "3", "--force", "--json")
    assert res.exit_code == 0, res.stderr
    assert not (out / "jobs" / "stale_job").exists() and (out / "results.jsonl").exists()
    assert strip_times(load_rows(out / "results.jsonl")) == strip_times(load_rows(first_run[0] / "results.jsonl"))
