"""The batch stage: the chosen stages over a whole dataset, one row per (assembly, target).

``run_batch(request)`` is what ``maintplan batch`` calls: it scans the dataset, makes a
task per assembly (:mod:`maintplan_cli.pipeline.batch`), runs them on the local process
pool or a Dask cluster, and writes results.jsonl, results.csv and summary.html.
"""

from __future__ import annotations

import os
import shlex
import time
from pathlib import Path
from typing import Optional

from pydantic import Field

from maintplan_cli.errors import UsageError
from maintplan_cli.pipeline import batch as engine
from maintplan_cli.pipeline.batch_results import write_results
from maintplan_cli.pipeline.cache import Hasher
from maintplan_cli.pipeline.dask_engine import run_dask
from maintplan_cli.pipeline.dataset import generate, scan
from maintplan_cli.pipeline.pool import prestart, run_pool
from maintplan_cli.pipeline.stages import CHAIN, STAGE_BY_NAME
from maintplan_cli.runner import SILENT, Log, StageRequest, StageResult


class BatchRequest(StageRequest):
    """Options of ``maintplan batch``; times in seconds."""

    positional = ("dataset",)

    dataset: Path = Field(description="dataset folder: one sub-folder per assembly (model or meshes)")
    output: Optional[Path] = Field(None, description="results folder")
    stages: str = Field("relgraph,mp-plan", description="comma-separated stages to run")
    config: Optional[Path] = Field(None, description="dataset-wide batch.yaml (default: DATASET/batch.yaml)")
    workers: int = Field(os.cpu_count() or 1, ge=1, description="local worker processes")
    scheduler: Optional[str] = Field(None, description="Dask scheduler address, or 'local' for a loopback cluster")
    job_timeout: Optional[float] = Field(None, ge=0.001, description="seconds per job; past it the job fails")
    resume: bool = Field(False, description="reuse results of jobs whose inputs are unchanged")
    force: bool = Field(False, description="replace the results of another batch in the output folder")
    job: Optional[list[str]] = Field(None, description="run only these jobs")
    print_commands: bool = Field(False, description="only list one shell command per job (summary['commands'])")
    generate: Optional[int] = Field(None, ge=1, description="first write N generated assemblies into the dataset")
    max_targets: Optional[int] = Field(None, ge=1, description="at most K targets per assembly (seeded choice)")
    html: bool = Field(True, description="write summary.html with plots")
    seed: int = 0


class Progress:
    """Where a batch reports its progress: ``total`` jobs expected, one ``advance`` per job done."""

    def total(self, n: int) -> None:
        """The number of jobs (known once the dataset is scanned)."""

    def advance(self) -> None:
        """One job finished (or was reused)."""


def chosen_stages(text: str) -> list[str]:
    """The stages of ``--stages``, in chain order; UsageError for an unknown one or a missing upstream."""
    names = [s.strip() for s in text.split(",") if s.strip()]
    for n in names:
        if n not in STAGE_BY_NAME:
            raise UsageError(f"--stages: unknown stage {n!r} (one of {', '.join(STAGE_BY_NAME)})")
    for n in names:
        for up in STAGE_BY_NAME[n].needs:
            if up not in names:
                raise UsageError(f"--stages: {n} needs {up} (add it: --stages {','.join([up, *names])})")
    return [s.name for s in CHAIN if s.name in names]


def _commands(req: BatchRequest, chosen: list[str], tasks: list[dict]) -> list[str]:
    base = ["maintplan", "batch", str(req.dataset), "-o", str(req.output), "--stages", ",".join(chosen),
            "--seed", str(req.seed), "--resume", "--quiet"]
    if req.config:
        base += ["--config", str(req.config)]
    if req.job_timeout:
        base += ["--job-timeout", f"{req.job_timeout:g}"]
    if req.max_targets:
        base += ["--max-targets", str(req.max_targets)]
    return [" ".join(shlex.quote(x) for x in [*base, "--workers", "1", "--job", t["name"]]) for t in tasks]


def run_batch(req: BatchRequest, log: Log = SILENT, progress: Progress | None = None) -> StageResult:
    """Run the batch; the summary is the results' summary (or the commands, or the generated count)."""
    bar = progress or Progress()
    chosen = chosen_stages(req.stages)
    dataset, output = req.dataset, req.output
    if req.generate is not None:
        made = generate(dataset, req.generate, req.seed)
        log.info(f"generated {len(made)} assemblies in {dataset}")
        if output is None and not req.print_commands:
            return StageResult(None, None, {"generated": len(made), "dataset": str(dataset)})
    if output is None:
        raise UsageError("-o/--output: give the results folder")
    if not req.scheduler and not req.print_commands:
        prestart()  # the workers' imports run while the dataset is scanned
    skipped: list[tuple[str, str]] = []
    if req.resume and req.force:
        raise UsageError("--resume reuses the results in -o, --force replaces them: give one")
    if not req.print_commands:
        engine.claim_results(output, resume=req.resume, force=req.force, partial=bool(req.job))
    found = scan(dataset, req.config, seed=req.seed, max_targets=req.max_targets, skipped=skipped)
    output.mkdir(parents=True, exist_ok=True)
    out_root = output.resolve()
    # The local pool reads the dataset while the first jobs run (the scan was the batch's largest
    # serial part); --job, --print-commands and Dask need the whole list first.
    stream = not (req.job or req.print_commands or req.scheduler)
    results: dict[str, dict] = {}
    tasks: list[dict] = []
    resumed: list[str] = []
    if not stream:
        entries = list(found)
        if req.job:
            unknown = sorted(set(req.job) - {e.name for e in entries})
            if unknown:
                raise UsageError(f"--job {unknown[0]}: no such assembly in {dataset}")
            entries = [e for e in entries if e.name in set(req.job)]
        tasks = engine.make_tasks(entries, chosen, req.seed, out_root)
    if req.print_commands:
        return StageResult(None, None, {"commands": _commands(req, chosen, tasks)})
    t0 = time.perf_counter()
    bar.total(found.folders if stream else len(tasks))

    def todo_of(ts):
        for t in ts:
            if stream:
                tasks.append(t)
            prev = engine.previous_result(t) if req.resume else None
            if prev is not None:
                results[t["name"]] = prev
                resumed.append(t["name"])
                bar.advance()
            else:
                yield t

    def on_result(task, result, failure):
        if result is None:
            result = engine.failed_result(task, failure or "failed")
        results[task["name"]] = result
        bar.advance()

    def counted() -> str:
        return (f"{len(tasks)} jobs ({len(resumed)} already done), "
                f"{sum(len(t['targets']) for t in tasks)} rows, stages {','.join(chosen)}")

    if req.scheduler:
        todo = list(todo_of(tasks))
        log.info(counted())
        if todo:
            run_dask(todo, req.scheduler, workers=req.workers, timeout=req.job_timeout, on_result=on_result)
    else:
        hasher = Hasher()
        source = (engine.make_task(e, chosen, req.seed, out_root, hasher) for e in found) if stream else tasks
        run_pool(todo_of(source), "maintplan_cli.pipeline.batch:run_task", workers=req.workers,
                 timeout=req.job_timeout, on_result=on_result)
    bar.total(len(tasks))
    if skipped:
        log.info(f"skipped {len(skipped)} folders: " + ", ".join(f"{n} ({why})" for n, why in skipped[:5]))
    if not req.scheduler:
        log.info(counted())
    wall = time.perf_counter() - t0
    ordered = [results[t["name"]] for t in tasks if t["name"] in results]
    if req.job:
        log.info(f"{len(ordered)} job results in {output}/jobs (collect them with: maintplan batch {dataset} "
                 f"-o {output} --resume)")
        return StageResult(Path(output), None, {"jobs": len(ordered), "wall": wall})
    summary = write_results(output, ordered, chosen, skipped, wall, html=req.html)
    return StageResult(Path(output), None, summary)
