"""``maintplan run CONFIG -o OUTDIR``: the whole pipeline from one config."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Annotated, Optional

import typer

from maintplan_cli.cli.common import JsonOpt, QuietOpt, emit_summary, user_errors

_STYLE = {"ok": "green", "cached": "cyan", "failed": "red", "crashed": "red", "disabled": "dim"}


def register(app: typer.Typer) -> None:
    @app.command("run")
    def run_cmd(
        config: Annotated[Path, typer.Argument(help="Run config (kind maintplan.runconfig, YAML or JSON).")],
        output: Annotated[Path, typer.Option("-o", "--output", help="Folder for every artifact, the report and the GLB.")],
        stage: Annotated[
            Optional[list[str]],
            typer.Option("--stage", help="Run only this stage (repeatable; 'report' for report.html/scene.glb)."),
        ] = None,
        force: Annotated[bool, typer.Option("--force", help="Rerun stages even when nothing changed.")] = False,
        print_commands: Annotated[
            bool, typer.Option("--print-commands", help="Print the equivalent shell command per stage and exit.")
        ] = False,
        quiet: QuietOpt = False,
        json_: JsonOpt = False,
    ) -> None:
        """Run relgraph, mp-plan, fuse, sequence, voxelize, asd, pathplan and compile-dsl; skip what is current.

        Artifacts get stable names in OUTDIR (relgraph.json, mpset.json, detections.json, beliefs.json,
        sequence.json, voxelmap.json, asdmap.json, paths.json, program.mpl, report.html, scene.glb). The first
        stage that fails stops the run with its own message and exit code; rerun to resume from there.
        """
        with user_errors(quiet):
            from rich.console import Console

            from maintplan_cli.errors import UsageError
            from maintplan_cli.pipeline import run as engine
            from maintplan_cli.pipeline.stages import STAGE_BY_NAME

            for s in stage or []:
                if s not in STAGE_BY_NAME and s != "report":
                    raise UsageError(f"--stage {s}: unknown stage (one of {', '.join([*STAGE_BY_NAME, 'report'])})")
            if print_commands:
                for line in engine.print_commands(config, output):
                    sys.stdout.write(line + "\n")
                return
            console = Console(file=sys.stderr, highlight=False, soft_wrap=True)
            status = {"live": None}

            def on_start(name: str) -> None:
                if quiet:
                    return
                status["live"] = console.status(f"[bold]{name}[/] ...")
                status["live"].start()

            def on_done(res) -> None:
                if status["live"] is not None:
                    status["live"].stop()
                    status["live"] = None
                if quiet and res.status not in ("failed", "crashed"):
                    return
                if res.status in ("failed", "crashed"):
                    console.print(f"[red]{res.stage} failed[/] (exit {res.exit_code}): {res.message}", markup=True)
                    if res.status == "crashed":
                        console.print(f"  traceback in {Path(output) / 'logs' / (res.stage + '.log')}")
                    return
                counts = ", ".join(f"{k}={v}" for k, v in list(res.counts.items())[:4])
                took = f"{res.time:6.2f} s" if res.status == "ok" else "       "
                color = _STYLE.get(res.status, "white")
                console.print(f"  [{color}]{res.status:8s}[/] {res.stage:12s} {took}  {res.output or ''}  [dim]{counts}[/]")

            try:
                summary = engine.run_pipeline(config, output, only=stage, force=force, on_start=on_start, on_done=on_done)
            finally:
                if status["live"] is not None:
                    status["live"].stop()
            if not quiet and summary.exit_code == 0:
                done = sum(1 for s in summary.stages if s.status == "ok")
                console.print(f"[bold]{done} ran, {sum(1 for s in summary.stages if s.status == 'cached')} current[/]"
                              f" in {summary.time:.2f} s -> {output}")
            emit_summary(json_, summary.to_dict())
            if summary.exit_code:
                raise typer.Exit(summary.exit_code)
