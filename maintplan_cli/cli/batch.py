"""``maintplan batch DATASET_DIR -o RESULTS_DIR``: the chosen stages over a whole dataset."""

from __future__ import annotations

import os
import sys
from pathlib import Path
from typing import Annotated, Optional

import typer

from maintplan_cli.cli.common import JsonOpt, QuietOpt, SeedOpt, cli_log, emit_summary, info, progress, user_errors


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
        opts = dict(locals())
        with user_errors(quiet):
            from maintplan_cli.pipeline.batch_results import summary_table
            from maintplan_cli.pipeline.batch_run import BatchRequest, Progress, run_batch
            from maintplan_cli.runner import make_request

            req = make_request(BatchRequest, {k: v for k, v in opts.items() if k not in ("quiet", "json_")})
            with progress(quiet) as bar:
                task_id = bar.add_task("batch", total=None)

                class Bar(Progress):
                    def total(self, n: int) -> None:
                        bar.update(task_id, total=n)

                    def advance(self) -> None:
                        bar.advance(task_id)

                res = run_batch(req, log=cli_log(), progress=Bar())
            if "commands" in res.summary:
                for line in res.summary["commands"]:
                    sys.stdout.write(line + "\n")
                return
            if "failure_reasons" in res.summary and not quiet:
                from rich.console import Console

                Console(file=sys.stderr, highlight=False).print(summary_table(res.summary))
                info(f"results in {output}/results.jsonl, results.csv" + (", summary.html" if html else ""))
            emit_summary(json_, res.summary)
