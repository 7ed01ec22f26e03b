"""The ``maintplan`` typer app.

Each subcommand lives in ``maintplan_cli.cli.<module>`` and exposes ``register(app)``.
Command modules import only typer and the standard library at top level; the stage
libraries load inside the command body, so start-up stays light.
"""

from __future__ import annotations

import importlib
from typing import Annotated, Optional

import typer

from maintplan_cli import __version__

# The pipeline order; ``validate`` and ``schema`` work on any artifact.
COMMAND_MODULES = [
    "validate",
    "schema",
    "relgraph",
    "mp_plan",
    "fuse",
    "sequence",
    "simulate",
    "voxelize",
    "asd",
    "pathplan",
    "compile_dsl",
    "run",
    "batch",
    "warmup",
]

app = typer.Typer(
    name="maintplan",
    help="Plan robot maintenance jobs from CAD and vision: relation graph, manipulation "
    "primitives, fusion, sequencing, voxel maps, adaptive space division, paths and a DSL program.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    rich_markup_mode="rich",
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


for _name in COMMAND_MODULES:
    importlib.import_module(f"maintplan_cli.cli.{_name}").register(app)


def main() -> None:
    app()
