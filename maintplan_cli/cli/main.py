"""The ``maintplan`` typer app, with its subcommands loaded on demand.

Each subcommand lives in ``maintplan_cli.cli.<module>`` and exposes ``register(app)``.
Only the module of the command being run is imported (:class:`LazyGroup`): importing all
fourteen, with their option types, cost a quarter of a second at every start. ``--help``
lists every command, so it imports them all. Command modules import only typer and the
standard library at top level; the stage libraries load inside the command body.
"""

from __future__ import annotations

import importlib
import sys
from typing import Annotated, Any, Optional

import click
import typer
import typer.core
from typer.core import TyperGroup

from maintplan_cli import __version__

# typer 0.2x parses with its own copy of click; older typers with click itself
_cx = getattr(typer.core, "_click", click).exceptions

# command name -> module of maintplan_cli.cli, in the pipeline order (the order of --help);
# ``validate`` and ``schema`` work on any artifact
COMMANDS = {
    "validate": "validate",
    "schema": "schema",
    "relgraph": "relgraph",
    "mp-plan": "mp_plan",
    "fuse": "fuse",
    "sequence": "sequence",
    "simulate-detections": "simulate",
    "voxelize": "voxelize",
    "asd": "asd",
    "pathplan": "pathplan",
    "pathplan-set": "pathplan_set",
    "compile-dsl": "compile_dsl",
    "run": "run",
    "batch": "batch",
    "warmup": "warmup",
}
COMMAND_MODULES = list(dict.fromkeys(COMMANDS.values()))
RICH_MARKUP = "rich"


def load_command(name: str):
    """The click command ``name``, built from its module's ``register(app)``; None if unknown."""
    module = COMMANDS.get(name)
    if module is None:
        return None
    sub = typer.Typer(rich_markup_mode=RICH_MARKUP)
    importlib.import_module(f"maintplan_cli.cli.{module}").register(sub)
    for info in sub.registered_commands:
        if info.name == name:
            return typer.main.get_command_from_info(info, pretty_exceptions_short=True,
                                                    rich_markup_mode=RICH_MARKUP)
    raise RuntimeError(f"maintplan_cli.cli.{module} registers no command {name!r}")


class LazyGroup(TyperGroup):
    """A click group that imports a subcommand's module when the command is looked up."""

    def list_commands(self, ctx) -> list[str]:
        return list(COMMANDS)

    def get_command(self, ctx, cmd_name: str):
        cmd = self.commands.get(cmd_name)
        if cmd is None:
            cmd = load_command(cmd_name)
            if cmd is not None:
                self.add_command(cmd, cmd_name)
        return cmd

    def main(self, args: Any = None, prog_name: Any = None, complete_var: Any = None,
             standalone_mode: bool = True, **extra: Any) -> Any:
        """Usage errors (a bad value, a missing argument, an unknown option) as one line, exit 2.

        typer draws them as a usage line, a hint and a boxed panel; the README promises one
        line naming the option and the fix, like every other error.
        """
        if not standalone_mode:
            return super().main(args, prog_name, complete_var, standalone_mode=False, **extra)
        try:
            rv = super().main(args, prog_name, complete_var, standalone_mode=False, **extra)
        except _cx.NoArgsIsHelpError as exc:
            exc.show()
            sys.exit(exc.exit_code)
        except _cx.ClickException as exc:
            ctx = getattr(exc, "ctx", None)
            hint = f" (see '{ctx.command_path} --help')" if ctx is not None else ""
            sys.stderr.write(f"error: {exc.format_message().replace(chr(10), ' ')}{hint}\n")
            sys.exit(exc.exit_code)
        except typer.Abort:
            sys.stderr.write("aborted\n")
            sys.exit(1)
        sys.exit(rv if isinstance(rv, int) else 0)


def _flags_without_metavar() -> None:
    """Typer's rich help prints a flag's type as its value (``--quiet -q <bool>``), and a user who
    follows it gets "unexpected extra argument (true)": a flag takes no value, so show none."""
    from typer.core import TyperOption

    shown = TyperOption.display_type_rich
    if getattr(shown, "_maintplan", False):
        return

    def display_type_rich(self, ctx):
        return None if self.is_flag else shown(self, ctx)

    display_type_rich._maintplan = True
    TyperOption.display_type_rich = display_type_rich


_flags_without_metavar()

app = typer.Typer(
    name="maintplan",
    cls=LazyGroup,
    help="Plan robot maintenance jobs from CAD and vision: relation graph, manipulation "
    "primitives, fusion, sequencing, voxel maps, adaptive space division, paths and a DSL program.",
    no_args_is_help=True,
    add_completion=True,  # --install-completion / --show-completion (bash, zsh, fish, PowerShell)
    pretty_exceptions_enable=False,
    rich_markup_mode=RICH_MARKUP,
    context_settings={"help_option_names": ["-h", "--help"]},
)


def _version(value: bool) -> None:
    if value:
        typer.echo(f"maintplan {__version__}")
        raise typer.Exit()


@app.callback()
def _root(
    version: Annotated[
        Optional[bool], typer.Option("--version", callback=_version, is_eager=True, help="Print the version.")
    ] = None,
) -> None:
    """maintplan: task and path planning for maintenance automation."""


def main() -> None:
    app()
