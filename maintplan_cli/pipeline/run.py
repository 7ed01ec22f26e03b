"""``maintplan run``: the whole chain relgraph -> ... -> compile-dsl from one config.

Each stage is the stage's own command run in-process through the typer app
(:func:`invoke`), so messages and exit codes are exactly the stage's. A stage whose
command line, input files and recorded inputs are unchanged since it last succeeded
is skipped (:mod:`maintplan_cli.pipeline.cache`); the first stage that fails stops the
run with its message and exit code, and everything written before it stays valid, so
the next run resumes there.
"""

from __future__ import annotations

import io
import json
import time
import traceback
from collections.abc import Callable
from contextlib import redirect_stderr, redirect_stdout
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

from maintplan_cli.errors import InputError
from maintplan_cli.pipeline.cache import Hasher, Manifest, code_fingerprint, relative_argv, stage_key
from maintplan_cli.pipeline.config import prepare
from maintplan_cli.pipeline.stages import CHAIN, STAGE_BY_NAME, RunContext, command_params, option_argv

REPORT_OUTPUTS = ("report.html", "scene.glb")


@dataclass
class StageResult:
    stage: str
    status: str  # ok | cached | failed | crashed | disabled
    output: str | None = None
    time: float = 0.0
    cpu: float = 0.0  # CPU time of this process in the stage (wall time on a shared machine misleads)
    exit_code: int = 0
    message: str = ""
    counts: dict[str, Any] = field(default_factory=dict)


@dataclass
class RunSummary:
    config: str
    outdir: str
    status: str = "ok"
    exit_code: int = 0
    time: float = 0.0
    cpu: float = 0.0
    stages: list[StageResult] = field(default_factory=list)

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)


# --------------------------------------------------------------------------- invoking a stage
def invoke(argv: list[str]) -> tuple[int, str, str]:
    """Run ``maintplan ARGV`` in-process; (exit code, stdout, stderr). Bugs come back as exit 1 + traceback."""
    from maintplan_cli.cli.main import app
    from maintplan_cli.errors import MaintplanError
    from maintplan_cli.pipeline.stages import click_group

    # the click group is built once: typer's app(...) rebuilds it (type hints of every command) per call
    group = click_group(app)
    out, err = io.StringIO(), io.StringIO()
    with redirect_stdout(out), redirect_stderr(err):
        try:
            rv = group.main(args=list(argv), prog_name="maintplan", standalone_mode=False)
            code = rv if isinstance(rv, int) else 0
        except SystemExit as exc:
            code = exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 1)
        except MaintplanError as exc:
            err.write(f"error: {exc}\n")
            code = exc.exit_code
        except Exception as exc:  # click usage errors carry their own exit code (2)
            if hasattr(exc, "exit_code") and hasattr(exc, "format_message"):
                err.write(f"error: {exc.format_message()}\n")
                code = int(exc.exit_code)
            else:
                err.write(traceback.format_exc())
                code = -1
    return code, out.getvalue(), err.getvalue()


def _message(stderr: str) -> str:
    """The stage's own one-line message: its last error line, else its last line."""
    lines = [ln.strip() for ln in stderr.splitlines() if ln.strip()]
    for ln in reversed(lines):
        if ln.startswith(("error:", "no solution:")):
            return ln
    return lines[-1] if lines else ""


def last_summary(stdout: str) -> dict[str, Any]:
    """The stage's --json summary: the last line of its stdout that is a JSON object."""
    for line in reversed(stdout.strip().splitlines()):
        try:
            doc = json.loads(line)
        except ValueError:
            continue
        if isinstance(doc, dict):
            return doc
    return {}


def _counts(stdout: str) -> dict[str, Any]:
    """Scalar fields of the stage's --json summary (its key counts)."""
    # paths of the outputs are dropped: they are not counts, and they would tie a summary to a folder
    return {k: v for k, v in last_summary(stdout).items()
            if (isinstance(v, (int, float, str, bool)) or v is None) and k not in ("output", "program")}


# --------------------------------------------------------------------------- the chain
def stage_argv(ctx: RunContext, name: str, app: Any) -> list[str]:
    """The full command line of one stage (without the pipeline's --json/--quiet)."""
    st = STAGE_BY_NAME[name]
    argv = [st.cmd, *st.argv(ctx), "-o", str(ctx.out(name))]
    params = command_params(app, st.cmd)
    if st.seeded and "--seed" in params:
        argv += ["--seed", str(ctx.data.seed)]
    cfg = ctx.data.stages.get(name)
    if cfg is not None and cfg.options:
        argv += option_argv(name, cfg.options, params, "data")
    return argv


def _check_upstream(ctx: RunContext, name: str) -> None:
    st = STAGE_BY_NAME[name]
    for up in st.needs + tuple(o for o in st.optional if o in ctx.enabled):
        p = ctx.out(up)
        if not p.exists():
            raise InputError(
                f"{p}: missing; run the {up} stage first (maintplan run {ctx.config_file} -o {ctx.outdir} --stage {up})"
            )


def _input_hashes(argv: list[str], outputs: set[str], hasher: Hasher) -> dict[str, str]:
    found = {}
    for tok in argv[1:]:
        if tok in outputs or tok.startswith("-"):
            continue
        p = Path(tok)
        if p.is_absolute() and p.exists():
            found[tok] = hasher.path(p)
    return found


def run_pipeline(
    config_file: Path,
    outdir: Path,
    *,
    only: list[str] | None = None,
    force: bool = False,
    on_start: Callable[[str], None] | None = None,
    on_done: Callable[[StageResult], None] | None = None,
) -> RunSummary:
    """Run (or skip) every enabled stage in order; stop at the first failure.

    Parameters
    ----------
    config_file : path of the ``maintplan.runconfig`` file.
    outdir : folder for the artifacts (created).
    only : run just these stages (their inputs must exist); None = the whole chain + report.
    force : rerun even when nothing changed.
    """
    from maintplan_cli.cli.main import app

    t0, c0 = time.perf_counter(), time.process_time()
    ctx = prepare(config_file, outdir, app)
    summary = RunSummary(config=str(config_file), outdir=str(outdir))
    manifest = Manifest(ctx.outdir)
    hasher = Hasher()
    outputs = {str(ctx.out(s.name)) for s in CHAIN}
    selected = [s.name for s in CHAIN if only is None or s.name in only]
    for name in selected:
        if name not in ctx.enabled:
            summary.stages.append(StageResult(name, "disabled"))
            continue
        argv = stage_argv(ctx, name, app)
        _check_upstream(ctx, name)
        out = ctx.out(name)
        key = stage_key(relative_argv(argv, ctx.outdir), _input_hashes(argv, outputs | {str(out)}, hasher),
                        code_fingerprint())
        if not force and manifest.is_current(name, key, out, hasher):
            entry = manifest.stages[name]
            res = StageResult(name, "cached", out.name, counts=entry.get("summary", {}))
            summary.stages.append(res)
            if on_done:
                on_done(res)
            continue
        if on_start:
            on_start(name)
        manifest.forget(name)
        ts, cs = time.perf_counter(), time.process_time()
        params = command_params(app, STAGE_BY_NAME[name].cmd)
        extra = [f for f in ("--json", "--quiet") if f in params]
        code, stdout, stderr = invoke(argv + extra)
        res = StageResult(name, "ok", out.name, time=time.perf_counter() - ts, cpu=time.process_time() - cs,
                          exit_code=code)
        _write_log(ctx.outdir, name, argv, stdout, stderr)
        if code == 0 and not out.exists():
            code, res.exit_code = 1, 1
            stderr += f"error: {name} exited 0 but wrote no {out.name}\n"
        if code != 0:
            res.status = "crashed" if code < 0 else "failed"
            res.exit_code = 1 if code < 0 else code
            res.message = _message(stderr) if code > 0 else stderr.strip().splitlines()[-1]
            summary.stages.append(res)
            summary.status, summary.exit_code = "failed", res.exit_code
            if on_done:
                on_done(res)
            summary.time, summary.cpu = time.perf_counter() - t0, time.process_time() - c0
            return summary
        res.counts = _counts(stdout)
        manifest.record(name, key, out, hasher, res.counts)
        summary.stages.append(res)
        if on_done:
            on_done(res)
    if only is None or "report" in only:
        _report(ctx, manifest, hasher, summary, force, on_start, on_done)
    summary.time, summary.cpu = time.perf_counter() - t0, time.process_time() - c0
    return summary


def _write_log(outdir: Path, name: str, argv: list[str], stdout: str, stderr: str) -> None:
    logs = outdir / "logs"
    logs.mkdir(exist_ok=True)
    text = "$ maintplan " + " ".join(argv) + "\n" + stderr + ("\n--- stdout\n" + stdout if stdout else "")
    (logs / f"{name}.log").write_text(text, encoding="utf-8")


def _report(ctx, manifest, hasher, summary, force, on_start, on_done) -> None:
    """report.html and scene.glb from whatever the chain produced, cached like a stage."""
    cfg = ctx.data.report
    if not (cfg.html or cfg.glb):
        return
    inputs = {s.output: hasher.path(ctx.out(s.name)) for s in CHAIN if ctx.out(s.name).exists()}
    key = stage_key(["report", str(cfg.html), str(cfg.glb)], inputs, code_fingerprint())
    out = ctx.outdir / (REPORT_OUTPUTS[0] if cfg.html else REPORT_OUTPUTS[1])
    if not force and manifest.is_current("report", key, out, hasher):
        res = StageResult("report", "cached", out.name, counts=manifest.stages["report"].get("summary", {}))
    else:
        if on_start:
            on_start("report")
        from maintplan_cli.pipeline.report import write_outputs

        ts, cs = time.perf_counter(), time.process_time()
        counts = write_outputs(ctx, html=cfg.html, glb=cfg.glb)
        res = StageResult("report", "ok", out.name, time=time.perf_counter() - ts, cpu=time.process_time() - cs,
                          counts=counts)
        manifest.record("report", key, out, hasher, counts)
    summary.stages.append(res)
    if on_done:
        on_done(res)


def print_commands(config_file: Path, outdir: Path) -> list[str]:
    """The shell commands equivalent to the run (one per enabled stage)."""
    import shlex

    from maintplan_cli.cli.main import app

    ctx = prepare(config_file, outdir, app)
    return [
        "maintplan " + " ".join(shlex.quote(t) for t in stage_argv(ctx, s.name, app))
        for s in CHAIN
        if s.name in ctx.enabled
    ]
