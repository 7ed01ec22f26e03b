"""``maintplan relgraph MODEL|DIR -o relgraph.json``: Algorithm 1 (SDA) -> G_sdof."""

from __future__ import annotations

import time
from dataclasses import replace
from pathlib import Path
from typing import Annotated, Optional

import typer

from maintplan_cli.cli.common import (
    FormatOpt,
    JsonOpt,
    OutputOpt,
    QuietOpt,
    check_format,
    emit_summary,
    info,
    user_errors,
    warn,
)


def register(app: typer.Typer) -> None:
    @app.command("relgraph")
    def relgraph_cmd(
        model: Annotated[
            Path, typer.Argument(help="Relational model (assembly.yaml/.json) or a folder of part meshes.")
        ],
        output: OutputOpt,
        samples: Annotated[int, typer.Option("--samples", "-n", min=1, help="Marsaglia sphere samples n.")] = 10_000,
        seed: Annotated[int, typer.Option("--seed", help="Random seed (recorded in params).")] = 0,
        unit: Annotated[
            Optional[str], typer.Option("--unit", help="Mesh-folder unit: mm|cm|m (default: guessed, with a warning).")
        ] = None,
        clearance: Annotated[
            Optional[float],
            typer.Option("--clearance", help="Mesh folder: radial clearance accepted in contacts, mm (default 0.2)."),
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
        fmt: FormatOpt = None,
        quiet: QuietOpt = False,
        json_: JsonOpt = False,
    ) -> None:
        """Compute every component's disassembly space and sdof (paper §III.A.1, Algorithm 1)."""
        with user_errors(quiet):
            check_format(fmt)
            if unit is not None and unit not in ("mm", "cm", "m"):
                raise typer.BadParameter(f"{unit!r} is not one of mm, cm, m", param_hint="--unit")
            import numpy as np

            from maintplan_cli.artifacts.io import refs, write_artifact
            from maintplan_cli.artifacts.relgraph import RelGraph
            from maintplan_cli.relgraph.io import load_model
            from maintplan_cli.relgraph.sda import build_relation_graph

            timing = {}
            t0 = time.perf_counter()
            from maintplan_cli.geometry.tol import DEFAULT

            if clearance is not None and not clearance > 0:
                raise typer.BadParameter("must be > 0 (mm)", param_hint="--clearance")
            tol = DEFAULT if clearance is None else replace(DEFAULT, radial_clearance=clearance * 1e-3)
            # one generator from --seed: the contact samples of a mesh folder, then the sphere
            rng = np.random.default_rng(seed)
            loaded = load_model(model, unit=unit, warn=warn, tol=tol, rng=rng)
            timing["load_s"] = time.perf_counter() - t0
            if emit_model is not None:
                if not loaded.from_meshes:
                    from maintplan_cli.errors import UsageError

                    raise UsageError("--emit-model needs a mesh folder as input (the model is already given)")
                from maintplan_cli.relgraph.io import write_model

                write_model(emit_model, loaded, fmt=fmt)
                info(f"wrote derived model {emit_model}")
            t1 = time.perf_counter()
            data = build_relation_graph(loaded.assembly, n_samples=samples, rng=rng, tol=tol)
            timing["sda_s"] = time.perf_counter() - t1
            if verify:
                from maintplan_cli.relgraph.verify import verify_relation_graph

                if not loaded.meshes:
                    from maintplan_cli.errors import InputError

                    raise InputError(f"{model}: --verify needs meshes, and no component names one (add mesh: files)")
                t2 = time.perf_counter()
                data = data.model_copy(update={"verify": verify_relation_graph(data, loaded.meshes)})
                timing["verify_s"] = time.perf_counter() - t2
            params = {"seed": seed, "n_samples": samples, "verify": verify}
            if loaded.from_meshes:
                params["unit"] = loaded.unit
                params["unit_to_m"] = loaded.assembly.unit_to_m
                params["radial_clearance_m"] = tol.radial_clearance
            out = RelGraph(data=data, inputs=refs(output, *loaded.input_files), params=params, timing=timing)
            write_artifact(output, out, fmt=fmt)
            if plot is not None:
                from maintplan_cli.relgraph.plots import plot_spaces

                written = plot_spaces(data, plot)
                info(f"wrote {len(written)} plots to {plot}")
            counts: dict[str, int] = {}
            for c in data.components:
                counts[c.sdof] = counts.get(c.sdof, 0) + 1
            info(
                f"[green]ok[/] {len(data.components)} components, {len(data.connections)} connections: "
                + ", ".join(f"{k} {v}" for k, v in sorted(counts.items()))
            )
            summary = {
                "output": str(output),
                "components": {c.id: c.sdof for c in data.components},
                "connections": len(data.connections),
            }
            if data.verify is not None:
                failed = [v.id for v in data.verify if not v.passed]
                summary["verify_passed"] = not failed
                if failed:
                    warn(f"verify: {len(failed)} component(s) disagree with the collision sweep: {', '.join(failed)}")
                else:
                    info(f"verify: all {len(data.verify)} meshed components agree with the collision sweep")
            emit_summary(json_, summary, output)
