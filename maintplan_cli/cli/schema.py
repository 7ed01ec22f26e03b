"""``maintplan schema KIND``: print the JSON Schema of an artifact kind."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Optional

import typer

from maintplan_cli.cli.common import user_errors


def register(app: typer.Typer) -> None:
    @app.command("schema")
    def schema_cmd(
        kind: Annotated[Optional[str], typer.Argument(help="Artifact kind, e.g. maintplan.relgraph.")] = None,
        list_: Annotated[bool, typer.Option("--list", help="List the known kinds.")] = False,
        write_dir: Annotated[
            Optional[Path], typer.Option("--write-dir", help="Write every kind's schema into this folder.")
        ] = None,
        quiet: Annotated[bool, typer.Option("--quiet", "-q", help="With --write-dir: no list of written files.")] = False,
        json_: Annotated[bool, typer.Option("--json", help="--list / --write-dir: a JSON list on stdout.")] = False,
    ) -> None:
        """Print the JSON Schema of KIND (or list kinds, or write them all with --write-dir)."""
        import json

        with user_errors(quiet):
            from maintplan_cli.artifacts import schemas
            from maintplan_cli.artifacts.registry import known_kinds
            from maintplan_cli.errors import InputError

            if list_:
                if json_:
                    typer.echo(json.dumps(known_kinds()))
                    return
                for k in known_kinds():
                    typer.echo(k)
                return
            if write_dir is not None:
                written = [str(p) for p in schemas.write_all(write_dir)]
                if json_:
                    typer.echo(json.dumps({"written": written}))
                elif not quiet:
                    for p in written:
                        typer.echo(p)
                return
            if kind is None:
                raise typer.BadParameter("give a KIND or --list", param_hint="KIND")
            short = kind if kind.startswith("maintplan.") else f"maintplan.{kind}"
            if short not in known_kinds():
                raise InputError(f"unknown kind {kind!r} (known: {', '.join(known_kinds())})")
            typer.echo(schemas.schema_text(short), nl=False)
