"""``maintplan batch DATASET_DIR -o RESULTS_DIR``: the chosen stages over a whole dataset."""

from __future__ import annotations

import os
import shlex
import sys
import time
from pathlib import Path
from typing import Annotated, Optional

import typer

from maintplan_cli.cli.common import JsonOpt, QuietOpt, SeedOpt, emit_summary, info, user_errors


def _stages(text: str) -> list[str]:
    from maintplan_cli.errors import UsageError
    from maintplan_cli.pipeline.stages import CHAIN, STAGE_BY_NAME

    names = [s.strip() for s in text.split(",") if s.strip()]
    for n in names:
        if n not in STAGE_BY_NAME:
            raise UsageError(f"--stages: unknown stage {n!r} (one of {', '.join(STAGE_BY_NAME)})")
    for n in names:
        for up in STAGE_BY_NAME[n].needs:
            if up not in names:
                raise UsageError(f"--stages: {n} needs {up} (add it: --stages {','.join([up, *names])})")
    return [s.name for s in CHAIN if s.name in names]


def register(app: typer.Typer) -> None:
    @app.command("batch")
    def batch_cmd(
        dataset: Annotated[Path, typer.Argument(help="Dataset folder: one sub-folder per assembly (model or meshes).")],
        output: Annotated[Optional[Path], typer.Option("-o", "--output", help="Results folder.")] = None,
        stages: Annotated[str, typer.Option("--stages", help="Comma-separated stages to run.")] = "relgraph,mp-plan",
        config: Annotated[
            Optional[Path], typer.Option("--config", help="Dataset-wide batch.yaml (default: DATASET/batch.yaml).")
        ] = None,
        workers: Annotated[int, typer.Option("--workers", min=1, help="Local worker processes.")] = os.cpu_count() or 1,
        scheduler: Annotated[
            Optional[str], typer.Option("--scheduler", help="Dask scheduler ADDRESS, or 'local' for a loopback cluster.")
        ] = None,
        job_timeout: Annotated[
            Optional[float], typer.Option("--job-timeout", min=0.001, help="Seconds per job; past it the job fails.")
        ] = None,
        resume: Annotated[bool, typer.Option("--resume", help="Reuse results of jobs whose inputs are unchanged.")] = False,
        force: Annotated[bool, typer.Option("--force", help="Replace the results of another batch in the -o folder.")] = False,
        job: Annotated[Optional[list[str]], typer.Option("--job", help="Run only this job (repeatable).")] = None,
        print_commands: Annotated[
            bool, typer.Option("--print-commands", help="Print one shell command per job (GNU parallel, make) and exit.")
        ] = False,
        generate: Annotated[
            Optional[int], typer.Option("--generate", min=1, help="First write N generated assemblies into DATASET.")
        ] = None,
        max_targets: Annotated[
            Optional[int], typer.Option("--max-targets", min=1, help="At most K targets per assembly (seeded choice).")
        ] = None,
        html: Annotated[bool, typer.Option("--html/--no-html", help="Write summary.html with plots.")] = True,
        seed: SeedOpt = 0,
        quiet: QuietOpt = False,
        json_: JsonOpt = False,
    ) -> None:
        """Run the stages for every assembly and target of a dataset; results.jsonl, results.csv, summary.html.

        A job is one assembly (relgraph once, then the target stages for each target; by default every
        component is a target). A job that fails, crashes or passes --job-timeout is recorded and the batch
        goes on. Rows depend only on the data, the options and --seed, never on --workers or the engine.
        """
        with user_errors(quiet):
            from maintplan_cli.errors import UsageError
            from maintplan_cli.pipeline import batch as engine
            from maintplan_cli.pipeline.batch_results import summary_table, write_results
            from maintplan_cli.pipeline.dataset import generate as gen
            from maintplan_cli.pipeline.dataset import scan

            chosen = _stages(stages)
            if generate is not None:
                made = gen(dataset, generate, seed)
                info(f"generated {len(made)} assemblies in {dataset}")
                if output is None and not print_commands:
                    emit_summary(json_, {"generated": len(made), "dataset": str(dataset)})
                    return
            if output is None:
                raise UsageError("-o/--output: give the results folder")
            if not scheduler and not print_commands:
                from maintplan_cli.pipeline.pool import prestart

                prestart()  # the workers' imports run while the dataset is scanned
            skipped: list[tuple[str, str]] = []
            if resume and force:
                raise UsageError("--resume reuses the results in -o, --force replaces them: give one")
            if not print_commands:
                engine.claim_results(output, resume=resume, force=force, partial=bool(job))
            found = scan(dataset, config, seed=seed, max_targets=max_targets, skipped=skipped)
            output.mkdir(parents=True, exist_ok=True)
            out_root = output.resolve()
            # The local pool reads the dataset while the first jobs run (the scan was the batch's largest
            # serial part); --job, --print-commands and Dask need the whole list first.
            stream = not (job or print_commands or scheduler)
            results: dict[str, dict] = {}
            tasks: list[dict] = []
            resumed: list[str] = []
            if not stream:
                entries = list(found)
                if job:
                    unknown = sorted(set(job) - {e.name for e in entries})
                    if unknown:
                        raise UsageError(f"--job {unknown[0]}: no such assembly in {dataset}")
                    entries = [e for e in entries if e.name in set(job)]
                tasks = engine.make_tasks(entries, chosen, seed, out_root)
            if print_commands:
                base = ["maintplan", "batch", str(dataset), "-o", str(output), "--stages", ",".join(chosen),
                        "--seed", str(seed), "--resume", "--quiet"]
                if config:
                    base += ["--config", str(config)]
                if job_timeout:
                    base += ["--job-timeout", f"{job_timeout:g}"]
                if max_targets:
                    base += ["--max-targets", str(max_targets)]
                for t in tasks:
                    sys.stdout.write(" ".join(shlex.quote(x) for x in [*base, "--workers", "1", "--job", t["name"]])
                                     + "\n")
                return
            t0 = time.perf_counter()
            from maintplan_cli.cli.common import progress
            from maintplan_cli.pipeline.cache import Hasher

            with progress(quiet) as bar:
                task_id = bar.add_task("batch", total=found.folders if stream else len(tasks))

                def todo_of(ts):
                    for t in ts:
                        if stream:
                            tasks.append(t)
                        prev = engine.previous_result(t) if resume else None
                        if prev is not None:
                            results[t["name"]] = prev
                            resumed.append(t["name"])
                            bar.advance(task_id)
                        else:
                            yield t

                def on_result(task, result, failure):
                    if result is None:
                        result = engine.failed_result(task, failure or "failed")
                    results[task["name"]] = result
                    bar.advance(task_id)

                if scheduler:
                    from maintplan_cli.pipeline.dask_engine import run_dask

                    todo = list(todo_of(tasks))
                    info(f"{len(tasks)} jobs ({len(resumed)} already done), "
                         f"{sum(len(t['targets']) for t in tasks)} rows, stages {','.join(chosen)}")
                    if todo:
                        run_dask(todo, scheduler, workers=workers, timeout=job_timeout, on_result=on_result)
                else:
                    from maintplan_cli.pipeline.pool import run_pool

                    hasher = Hasher()
                    source = (engine.make_task(e, chosen, seed, out_root, hasher) for e in found) if stream else tasks
                    run_pool(todo_of(source), "maintplan_cli.pipeline.batch:run_task", workers=workers,
                             timeout=job_timeout, on_result=on_result)
                bar.update(task_id, total=len(tasks), completed=len(results))
            if skipped:
                info(f"skipped {len(skipped)} folders: " + ", ".join(f"{n} ({why})" for n, why in skipped[:5]))
            if not scheduler:
                info(f"{len(tasks)} jobs ({len(resumed)} already done), "
                     f"{sum(len(t['targets']) for t in tasks)} rows, stages {','.join(chosen)}")
            wall = time.perf_counter() - t0
            ordered = [results[t["name"]] for t in tasks if t["name"] in results]
            if job:
                info(f"{len(ordered)} job results in {output}/jobs (collect them with: maintplan batch {dataset} "
                     f"-o {output} --resume)")
                emit_summary(json_, {"jobs": len(ordered), "wall": wall})
                return
            summary = write_results(output, ordered, chosen, skipped, wall, html=html)
            if not quiet:
                from rich.console import Console

                Console(file=sys.stderr, highlight=False).print(summary_table(summary))
                info(f"results in {output}/results.jsonl, results.csv" + (", summary.html" if html else ""))
            emit_summary(json_, summary)
