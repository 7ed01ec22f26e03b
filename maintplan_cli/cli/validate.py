"""``maintplan validate FILE...``: check any artifact against its kind's model."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from maintplan_cli.cli.common import JsonOpt, QuietOpt, emit_summary, info, user_errors


def register(app: typer.Typer) -> None:
    @app.command("validate")
    def validate_cmd(
        files: Annotated[list[Path], typer.Argument(help="Artifacts to check (JSON or YAML; '-' for stdin).")],
        check_inputs: Annotated[
            bool, typer.Option("--check-inputs/--no-check-inputs", help="Also check recorded input hashes.")
        ] = False,
        quiet: QuietOpt = False,
        json_: JsonOpt = False,
    ) -> None:
        """Check artifacts: kind, schema_version, every field and type; exit 1 on the first bad file."""
        with user_errors(quiet):
            from maintplan_cli.artifacts.io import check_inputs as _check
            from maintplan_cli.artifacts.io import display, read_artifact

            results = []
            for f in files:
                art = read_artifact(f)
                if check_inputs:
                    _check(f, art.inputs)
                results.append({"file": display(f), "kind": art.kind, "schema_version": art.schema_version})
                info(f"[green]ok[/] {display(f)} ({art.kind} v{art.schema_version})")
            emit_summary(json_, {"valid": results})
