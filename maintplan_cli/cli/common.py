"""Options shared by every command, the error boundary and output helpers.

Kept free of heavy imports: ``maintplan --help`` must answer in well under 0.5 s, so
numpy, pydantic models and stage libraries are imported inside command bodies.
"""

from __future__ import annotations

import json
import os
import re
import sys
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Annotated, Any, Optional

import typer

_CONSOLE = None
# rich's console-markup tags (rich.markup.RE_TAGS): what plain() removes
_TAGS = re.compile(r"((\\*)\[([a-z#/@][^[]*?)])")


def _console():
    """The rich console on stderr, made at its first use: importing rich costs 60-150 ms, and
    messages to a pipe or a file (CI, Makefiles, the pipeline's logs) do not need it."""
    global _CONSOLE
    if _CONSOLE is None:
        from rich.console import Console

        _CONSOLE = Console(stderr=True, highlight=False, soft_wrap=True)
    return _CONSOLE


def __getattr__(name: str):  # ``err_console`` stays importable, made on first access
    if name == "err_console":
        return _console()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def plain(markup: str) -> str:
    """``markup`` without rich's tags, as rich prints it without colours (``\\[`` is a literal ``[``)."""
    out, pos = [], 0
    for m in _TAGS.finditer(markup):
        full, escapes, _tag = m.groups()
        out.append(markup[pos:m.start()])
        pos = m.end()
        if escapes:
            backslashes, escaped = divmod(len(escapes), 2)
            out.append("\\" * backslashes)
            if escaped:
                out.append(full[len(escapes):])
    out.append(markup[pos:])
    return "".join(out)


def _styled() -> bool:
    """Colours only for a terminal (or when asked for): otherwise the text is written as is."""
    if os.environ.get("FORCE_COLOR") or os.environ.get("TTY_COMPATIBLE") == "1":
        return True
    try:
        return sys.stderr.isatty()
    except (AttributeError, ValueError):
        return False


def _print_err(markup: str) -> None:
    if _CONSOLE is not None or _styled():
        _console().print(markup)
    else:
        sys.stderr.write(plain(markup) + "\n")
        sys.stderr.flush()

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
# --time-limit is read as text and checked by maintplan_cli.timelimit in the stage's request
# (one line, exit 2 for 0, -1, nan, inf or a word), not by click's float type (a usage box)
NoTimeLimitOpt = Annotated[bool, typer.Option("--no-time-limit", help="Search without a time limit.")]


def time_limit_option(help: str):
    """The ``--time-limit SECONDS`` option of every planner and solver (text; checked by the request)."""
    return typer.Option("--time-limit", metavar="SECONDS", help=f"{help} > 0; see --no-time-limit.")


class State:
    quiet = False


def info(msg: str) -> None:
    """A message for the user on stderr (suppressed by --quiet)."""
    if not State.quiet:
        _print_err(msg)


def warn(msg: str) -> None:
    if not State.quiet:
        _print_err(f"[yellow]warning:[/] {msg}")


@contextmanager
def user_errors(quiet: bool = False) -> Iterator[None]:
    """Turn MaintplanError into one line on stderr and its exit code; bugs keep tracebacks."""
    from maintplan_cli.errors import MaintplanError

    State.quiet = quiet
    try:
        yield
    except MaintplanError as exc:
        text = str(exc).replace("\n", " ")
        label = "no solution" if getattr(exc, "exit_code", 1) == 3 else "error"
        if _CONSOLE is not None or _styled():
            # user text may hold [x, y, z]: not markup
            _console().print(f"[red]{label}:[/] {escape(text)}", markup=True, highlight=False, emoji=False)
        else:
            sys.stderr.write(f"{label}: {text}\n")
        raise typer.Exit(getattr(exc, "exit_code", 1)) from None
    except KeyboardInterrupt:
        _print_err("[red]interrupted[/]: no output written")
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
        console=_console(),
        disable=quiet,
        transient=True,
    )


_ESCAPE = re.compile(r"(\\*)(\[[a-z#/@][^[]*?])")


def escape(text: str) -> str:
    """``text`` safe inside markup: what rich.markup.escape does, without importing rich."""
    text = _ESCAPE.sub(lambda m: f"{m[1]}{m[1]}\\{m[2]}", text)
    if text.endswith("\\") and not text.endswith("\\\\"):
        return text + "\\"
    return text


def cli_log():
    """The runner log of a command: notes and warnings on stderr (none with --quiet), plain text."""
    from maintplan_cli.runner import Log

    class CliLog(Log):
        bar = None  # the rich progress bar of step(), on a terminal only

        def info(self, msg: str) -> None:
            info(escape(msg))

        def warn(self, msg: str) -> None:
            warn(escape(msg))

        def step(self, msg: str, index: int, total: int) -> None:
            if State.quiet:
                return
            if not _styled():  # a log file or a pipe: the plain line, as before
                info(escape(msg))
                return
            if self.bar is None:
                self.bar = progress()
                self.bar.start()
                self.task = self.bar.add_task("", total=total)
            self.bar.update(self.task, description=escape(msg), completed=index - 1, total=total)

        def close(self) -> None:
            """Take the bar down (before the closing line, or an error)."""
            if self.bar is not None:
                self.bar.stop()
                self.bar = None

        def done(self, label: str, msg: str) -> None:
            self.close()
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
        req = make_request(request, opts)
        req.check_paths()
        log = cli_log()
        try:
            res = runner(req, log=log)
        finally:
            log.close()
        emit_summary(json_, res.summary, res.output)


def stage_command(app: typer.Typer, name: str, runner: str, request: str, *,
                  formats: tuple[str, ...] = ("json", "yaml"), rename: dict[str, str] | None = None):
    """Register a stage command whose body is the one runner call: options -> request -> runner.

    The decorated function declares the stage's own arguments and options (its body is
    never run); ``--seed``, ``--format``, ``--quiet`` and ``--json`` are added unless it
    declares them itself (``--seed`` and ``--format`` only where the request has the field).
    ``runner`` and ``request`` are ``module:attribute`` names under ``maintplan_cli``,
    imported when the command runs (start-up stays light). ``rename`` maps a parameter
    name to its request field (``map_`` -> ``map``).
    """
    import inspect
    import typing

    def deco(fn):
        sig = inspect.signature(fn)
        hints = typing.get_type_hints(fn, include_extras=True)
        params = [p.replace(annotation=hints.get(p.name, p.annotation)) for p in sig.parameters.values()]
        have = {p.name for p in params}
        shared = typing.get_type_hints(_Common, include_extras=True)
        fields = _load(request).model_fields
        for pname, default in (("seed", 0), ("fmt", None), ("quiet", False), ("json_", False)):
            if pname not in have and (pname in ("quiet", "json_") or pname in fields):
                params.append(inspect.Parameter(pname, inspect.Parameter.KEYWORD_ONLY, default=default,
                                                annotation=shared[pname]))

        def command(**options: Any) -> None:
            for old, new in (rename or {}).items():
                options[new] = options.pop(old)
            call_stage(_load(runner), _load(request), options, formats)

        command.__signature__ = inspect.Signature(params, return_annotation=None)
        command.__annotations__ = {p.name: p.annotation for p in params}
        command.__name__, command.__doc__ = fn.__name__, fn.__doc__
        return app.command(name)(command)

    return deco


class _Common:
    """The annotations of the options every stage command shares (resolved by get_type_hints)."""

    seed: SeedOpt
    fmt: FormatOpt
    quiet: QuietOpt
    json_: JsonOpt


def _load(ref: str) -> Any:
    import importlib

    module, _, attr = ref.partition(":")
    return getattr(importlib.import_module(f"maintplan_cli.{module}"), attr)
