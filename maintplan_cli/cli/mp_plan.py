"""``maintplan mp-plan RELGRAPH --target ID -o mpset.json``: the primitives that free C_da (Eq. 2-5)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Optional

import typer

from maintplan_cli.cli.common import stage_command


def register(app: typer.Typer) -> None:
    @stage_command(app, "mp-plan", "mp_plan.run:run_mp_plan", "mp_plan.request:MpPlanRequest", formats=("json", "yaml", "text"))
    def mp_plan_cmd(
        relgraph: Annotated[Path, typer.Argument(help="Relation graph (maintplan.relgraph, from `maintplan relgraph`).")],
        target: Annotated[str, typer.Option("--target", "-t", help="C_da: id of the component to free.")],
        output: Annotated[
            Path, typer.Option("-o", "--output", help="Output file (.json/.yaml/.txt; '-' for stdout).")
        ] = Path("-"),
        kb: Annotated[
            Optional[Path], typer.Option("--kb", help="Knowledge base (maintplan.kb YAML); default: the packaged one.")
        ] = None,
        assembly: Annotated[
            Optional[Path],
            typer.Option("--assembly", help="The assembly model the relation graph must have been made from."),
        ] = None,
        base: Annotated[
            Optional[str],
            typer.Option("--base", help="Component held fixed (default: the KB's anchor types; for meshes with "
                         "none, the largest part)."),
        ] = None,
        reassemble: Annotated[
            bool, typer.Option("--reassemble", help="Write the reverse plan: put the new part and its fasteners back.")
        ] = False,
        fcl: Annotated[
            bool, typer.Option("--fcl/--no-fcl", help="Sweep chosen directions against the meshes with python-fcl.")
        ] = True,
        seed: Annotated[int, typer.Option("--seed", help="Random seed (recorded; the planner is deterministic).")] = 0,
        fmt: Annotated[
            Optional[str],
            typer.Option("--format", help="json|yaml|text (default: from the output's extension; on stdout "
                         "json, the MP set as every stage writes it; text: one primitive a line)."),
        ] = None,
    ) -> None:
        """Plan the manipulation primitives that free TARGET (paper §III.A.1, Eq. 2-5, Table I)."""
