"""``maintplan run``: the whole chain relgraph -> ... -> compile-dsl from one config.

Each stage is the stage's runner called in-process with the request the config gives
(:func:`execute`), the same call its command makes, so artifacts, messages and exit
codes are exactly the stage's. A stage whose request (its parameters), input files and
recorded inputs are unchanged since it last succeeded is skipped
(:mod:`maintplan_cli.pipeline.cache`); the first stage that fails stops the run with its
message and exit code, and everything written before it stays valid, so the next run
resumes there.
"""

from __future__ import annotations

import json
import os
import shlex
import time
import traceback
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

from maintplan_cli.errors import InputError, MaintplanError
from maintplan_cli.pipeline.cache import Hasher, Manifest, code_fingerprint, stage_key
from maintplan_cli.pipeline.config import prepare
from maintplan_cli.pipeline.report import write_outputs
from maintplan_cli.pipeline.stages import CHAIN, STAGE_BY_NAME, RunContext, load, stage_request
from maintplan_cli.runner import Collect, StageRequest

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


# --------------------------------------------------------------------------- running a stage
@dataclass
class Outcome:
    """How one stage call ended: exit code (0 ok, -1 a bug), its one-line message, summary and log."""

    code: int
    message: str = ""
    summary: dict[str, Any] = field(default_factory=dict)
    log: str = ""


def execute(name: str, request: StageRequest) -> Outcome:
    """Call the stage's runner; a MaintplanError becomes its exit code and line, a bug exit -1 + traceback."""
    log = Collect()
    try:
        res = load(STAGE_BY_NAME[name].runner)(request, log=log)
    except MaintplanError as exc:
        label = "no solution" if exc.exit_code == 3 else "error"
        line = f"{label}: " + str(exc).replace("\n", " ")
        return Outcome(exc.exit_code, line, log="\n".join([*log.lines, line]))
    except Exception:
        tb = traceback.format_exc()
        return Outcome(-1, tb.strip().splitlines()[-1], log="\n".join([*log.lines, tb]))
    # the summary as --json prints it: sorted keys, JSON types
    summary = json.loads(json.dumps(res.summary, sort_keys=True))
    return Outcome(0, summary=summary, log="\n".join(log.lines))


def counts_of(summary: dict[str, Any]) -> dict[str, Any]:
    """Scalar fields of a stage's summary (its key counts)."""
    # paths of the outputs are dropped: they are not counts, and they would tie a summary to a folder
    return {k: v for k, v in summary.items()
            if (isinstance(v, (int, float, str, bool)) or v is None) and k not in ("output", "program")}


def command_line(name: str, request: StageRequest) -> list[str]:
    """The ``maintplan`` command line equivalent to a stage's request."""
    return [STAGE_BY_NAME[name].cmd, *request.argv()]


def request_key(request: StageRequest, outdir: Path, outputs: set[str], hasher: Hasher) -> str:
    """The cache key of a request: its parameters (paths relative to OUTDIR) and the hashes of its input files."""
    params: dict[str, Any] = {}
    inputs: dict[str, str] = {}
    for k, v in request.model_dump().items():
        items = v if isinstance(v, list) else [v]
        shown = []
        for item in items:
            if isinstance(item, Path):
                p = item if str(item) == "-" else item.resolve()
                if str(p) not in outputs and p.exists():
                    inputs[k if len(items) == 1 else f"{k}[{len(shown)}]"] = hasher.path(p)
                shown.append(os.path.relpath(p, outdir) if p.is_absolute() else str(p))
            else:
                shown.append(item)
        params[k] = shown if isinstance(v, list) else shown[0]
    return stage_key({"stage": type(request).__name__, "params": params}, inputs, code_fingerprint())


def _check_upstream(ctx: RunContext, name: str) -> None:
    st = STAGE_BY_NAME[name]
    for up in st.needs + tuple(o for o in st.optional if o in ctx.enabled):
        p = ctx.out(up)
        if not p.exists():
            raise InputError(
                f"{p}: missing; run the {up} stage first (maintplan run {ctx.config_file} -o {ctx.outdir} --stage {up})"
            )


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
    t0, c0 = time.perf_counter(), time.process_time()
    ctx = prepare(config_file, outdir)
    summary = RunSummary(config=str(config_file), outdir=str(outdir))
    manifest = Manifest(ctx.outdir)
    hasher = Hasher()
    outputs = {str(ctx.out(s.name)) for s in CHAIN}
    selected = [s.name for s in CHAIN if only is None or s.name in only]
    for name in selected:
        if name not in ctx.enabled:
            summary.stages.append(StageResult(name, "disabled"))
            continue
        request = stage_request(ctx, name, f"{config_file}: data")
        _check_upstream(ctx, name)
        out = ctx.out(name)
        key = request_key(request, ctx.outdir, outputs | {str(out)}, hasher)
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
        done = execute(name, request)
        code = done.code
        res = StageResult(name, "ok", out.name, time=time.perf_counter() - ts, cpu=time.process_time() - cs,
                          exit_code=code)
        if code == 0 and not out.exists():
            code = res.exit_code = 1
            done.message = f"error: {name} exited 0 but wrote no {out.name}"
            done.log += "\n" + done.message
        _write_log(ctx.outdir, name, command_line(name, request), done)
        if code != 0:
            res.status = "crashed" if code < 0 else "failed"
            res.exit_code = 1 if code < 0 else code
            res.message = done.message
            summary.stages.append(res)
            summary.status, summary.exit_code = "failed", res.exit_code
            if on_done:
                on_done(res)
            summary.time, summary.cpu = time.perf_counter() - t0, time.process_time() - c0
            return summary
        res.counts = counts_of(done.summary)
        manifest.record(name, key, out, hasher, res.counts)
        summary.stages.append(res)
        if on_done:
            on_done(res)
    if only is None or "report" in only:
        _report(ctx, manifest, hasher, summary, force, on_start, on_done)
    summary.time, summary.cpu = time.perf_counter() - t0, time.process_time() - c0
    return summary


def _write_log(outdir: Path, name: str, argv: list[str], done: Outcome) -> None:
    logs = outdir / "logs"
    logs.mkdir(exist_ok=True)
    text = "$ maintplan " + " ".join(shlex.quote(t) for t in argv) + "\n" + done.log
    if done.code == 0:
        text += "\n--- summary\n" + json.dumps(done.summary, sort_keys=True) + "\n"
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
    ctx = prepare(config_file, outdir, create=False)
    where = f"{config_file}: data"
    return ["maintplan " + " ".join(shlex.quote(t) for t in command_line(s.name, stage_request(ctx, s.name, where)))
            for s in CHAIN if s.name in ctx.enabled]
