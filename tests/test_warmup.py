"""``maintplan warmup``: every kernel family runs (loads or compiles) in its own process."""

from __future__ import annotations

import pytest
from typer.testing import CliRunner

from maintplan_cli.cli.main import app
from maintplan_cli.errors import UsageError
from maintplan_cli.warmup import JOBS, STAGES, warm


def test_every_job_is_in_one_stage_and_stage_one_feeds_the_planners():
    flat = [j for stage in STAGES for j in stage]
    assert sorted(flat) == sorted(JOBS) and len(flat) == len(set(flat))
    assert "robot" in STAGES[0] and {"lattice", "birrt", "rrt"} <= set(STAGES[1])


def test_warm_runs_the_chosen_jobs_and_reports_each():
    seen = []
    done = warm(["robot", "rrt"], workers=2, progress=lambda name, s: seen.append(name))
    assert sorted(done) == ["robot", "rrt"] and seen == ["robot", "rrt"]  # stage order
    assert all(s >= 0 for s in done.values())


def test_unknown_job_is_a_usage_error():
    with pytest.raises(UsageError, match="unknown job 'astar'"):
        warm(["astar"])
    r = CliRunner().invoke(app, ["warmup", "astar", "-q"])
    assert r.exit_code == 2 and "unknown job 'astar'" in r.output


def test_a_job_done_for_these_sources_is_skipped_until_forced(tmp_path, monkeypatch):
    from maintplan_cli import warmup
    from maintplan_cli.jit import kernel_jobs

    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path))
    assert warmup.pending() == kernel_jobs()  # a fresh cache: every job to run
    warmup._marker("rrt").write_text("1.0 s\n")  # as warm() leaves it after the job's end
    assert "rrt" not in warmup.pending() and "robot" in warmup.pending()
    assert warm(["rrt"], workers=1, force=False) == {}  # nothing run
    r = CliRunner().invoke(app, ["warmup", "rrt"])
    assert r.exit_code == 0 and "already compiled" in r.output
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path / "other"))  # other sources: another cache
    assert "rrt" in warmup.pending()
