"""``maintplan relgraph MODEL|DIR -o relgraph.json``: Algorithm 1 (SDA) -> G_sdof."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Optional

import typer

from maintplan_cli.cli.common import OutputOpt, stage_command


def register(app: typer.Typer) -> None:
    @stage_command(app, "relgraph", "relgraph.run:run_relgraph", "relgraph.request:RelgraphRequest")
    def relgraph_cmd(
        model: Annotated[
            Path, typer.Argument(help="Relational model (assembly.yaml/.json) or a folder of part meshes.")
        ],
        output: OutputOpt,
        samples: Annotated[int, typer.Option("--samples", "-n", min=1, help="Marsaglia sphere samples n.")] = 10_000,
        seed: Annotated[int, typer.Option("--seed", help="Random seed (recorded in params).")] = 0,
        unit: Annotated[
            Optional[str],
            typer.Option("--unit", help="Mesh-folder unit mm|cm|m where the files and assembly.json state none "
                         "(default: guessed, with a warning)."),
        ] = None,
        clearance: Annotated[
            Optional[float],
            typer.Option("--clearance", help="Mesh folder: radial clearance accepted between coaxial surfaces, m "
                         "(default 0.5 % of the median part size)."),
        ] = None,
        emit_model: Annotated[
            Optional[Path], typer.Option("--emit-model", help="Mesh folder: also write the derived assembly model.")
        ] = None,
        verify: Annotated[
            bool, typer.Option("--verify", help="Check every component's space with a python-fcl translation sweep.")
        ] = False,
        plot: Annotated[
            Optional[Path], typer.Option("--plot", help="Write one PNG per component (sphere + allowed region).")
        ] = None,
    ) -> None:
        """Compute every component's disassembly space and sdof (paper §III.A.1, Algorithm 1)."""
