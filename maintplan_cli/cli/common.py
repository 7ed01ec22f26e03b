"""Options shared by every command, the error boundary and output helpers.

Kept free of heavy imports: ``maintplan --help`` must answer in well under 0.5 s, so
numpy, pydantic models and stage libraries are imported inside command bodies.
"""

from __future__ import annotations

import json
import sys
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Annotated, Any, Optional

import typer
from rich.console import Console

err_console = Console(stderr=True, highlight=False, soft_wrap=True)

OutputOpt = Annotated[
    Path, typer.Option("-o", "--output", help="Output file (.json or .yaml; '-' for stdout).", show_default=False)
]
OptOutputOpt = Annotated[
    Optional[Path], typer.Option("-o", "--output", help="Output file (.json or .yaml; '-' for stdout).")
]
SeedOpt = Annotated[int, typer.Option("--seed", help="Random seed (recorded in params).")]
FormatOpt = Annotated[
    Optional[str],
    typer.Option("--format", help="json|yaml (default: from the output's extension).", show_default=False),
]
QuietOpt = Annotated[bool, typer.Option("--quiet", "-q", help="No progress or messages on stderr.")]
JsonOpt = Annotated[bool, typer.Option("--json", help="Print a machine-readable summary on stdout.")]


class State:
    quiet = False


def info(msg: str) -> None:
    """A message for the user on stderr (suppressed by --quiet)."""
    if not State.quiet:
        err_console.print(msg)


def warn(msg: str) -> None:
    if not State.quiet:
        err_console.print(f"[yellow]warning:[/] {msg}")


@contextmanager
def user_errors(quiet: bool = False) -> Iterator[None]:
    """Turn MaintplanError into one line on stderr and its exit code; bugs keep tracebacks."""
    from maintplan_cli.errors import MaintplanError

    State.quiet = quiet
    try:
        yield
    except MaintplanError as exc:
        from rich.markup import escape

        text = escape(str(exc).replace("\n", " "))  # user text may hold [x, y, z]: not markup
        label = "no solution" if getattr(exc, "exit_code", 1) == 3 else "error"
        err_console.print(f"[red]{label}:[/] {text}", markup=True, highlight=False, emoji=False)
        raise typer.Exit(getattr(exc, "exit_code", 1)) from None
    except KeyboardInterrupt:
        err_console.print("[red]interrupted[/]: no output written")
        raise typer.Exit(130) from None


def check_format(fmt: Optional[str], allowed: tuple[str, ...] = ("json", "yaml")) -> Optional[str]:
    if fmt is not None and fmt not in allowed:
        raise typer.BadParameter(f"{fmt!r} is not one of {', '.join(allowed)}", param_hint="--format")
    return fmt


def emit_summary(enabled: bool, summary: dict[str, Any], output: Optional[Path] = None) -> None:
    """--json: one JSON object on stdout (unless the artifact itself goes to stdout)."""
    if not enabled:
        return
    if output is not None and str(output) == "-":
        return
    sys.stdout.write(json.dumps(summary, sort_keys=True) + "\n")


def progress(quiet: bool = False):
    """A rich progress bar on stderr (disabled with --quiet or when stderr is not a tty)."""
    from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn, TimeRemainingColumn

    return Progress(
        TextColumn("[bold]{task.description}"),
        BarColumn(),
        TextColumn("{task.completed}/{task.total}"),
        TimeElapsedColumn(),
        TimeRemainingColumn(),
        console=err_console,
        disable=quiet,
        transient=True,
    )


def cli_log():
    """The runner log of a command: notes and warnings on stderr (none with --quiet), plain text."""
    from rich.markup import escape

    from maintplan_cli.runner import Log

    class CliLog(Log):
        def info(self, msg: str) -> None:
            info(escape(msg))

        def warn(self, msg: str) -> None:
            warn(escape(msg))

        def done(self, label: str, msg: str) -> None:
            info(f"[green]{escape(label)}[/] {escape(msg)}")

    return CliLog()


def call_stage(runner: Any, request: Any, options: dict[str, Any], formats: tuple[str, ...] = ("json", "yaml")) -> None:
    """The body of a stage command: options -> the stage's request -> one runner call -> --json summary.

    ``options`` are the command's parameters (``locals()``), named as the request's
    fields; ``quiet`` and ``json_`` are the command's own.
    """
    opts = dict(options)
    quiet, json_ = bool(opts.pop("quiet", False)), bool(opts.pop("json_", False))
    with user_errors(quiet):
        from maintplan_cli.runner import make_request

        check_format(opts.get("fmt"), formats)
        res = runner(make_request(request, opts), log=cli_log())
        emit_summary(json_, res.summary, res.output)
