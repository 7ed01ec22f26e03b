"""``maintplan mp-plan RELGRAPH --target ID -o mpset.json``: the primitives that free C_da (Eq. 2-5)."""

from __future__ import annotations

import time
from pathlib import Path
from typing import Annotated, Optional

import typer

from maintplan_cli.cli.common import JsonOpt, QuietOpt, check_format, emit_summary, info, user_errors


def register(app: typer.Typer) -> None:
    @app.command("mp-plan")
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
            typer.Option("--format", help="json|yaml|text (default: from the output's extension; text on stdout)."),
        ] = None,
        quiet: QuietOpt = False,
        json_: JsonOpt = False,
    ) -> None:
        """Plan the manipulation primitives that free TARGET (paper §III.A.1, Eq. 2-5, Table I)."""
        with user_errors(quiet):
            check_format(fmt, ("json", "yaml", "text"))
            from maintplan_cli.artifacts.io import (
                atomic_write_text,
                check_inputs,
                display,
                read_artifact,
                refs,
                resolve_input,
                sha256_file,
                write_artifact,
            )
            from maintplan_cli.artifacts.mpset import MPSet
            from maintplan_cli.artifacts.relgraph import RelGraph
            from maintplan_cli.errors import InputError
            from maintplan_cli.mp_plan.build import plan_primitives
            from maintplan_cli.mp_plan.kb import load_kb

            timing: dict[str, float] = {}
            t0 = time.perf_counter()
            rg = read_artifact(relgraph, RelGraph)
            check_inputs(relgraph, rg.inputs)
            if assembly is not None:
                digest = sha256_file(assembly) if assembly.exists() else None
                if digest is None:
                    raise InputError(f"{assembly}: no such file (check the path)")
                if rg.inputs and digest not in {r.sha256 for r in rg.inputs}:
                    raise InputError(
                        f"{display(relgraph)}: made from a different assembly than {assembly} "
                        "(sha256 mismatch; rerun `maintplan relgraph` on it)"
                    )
            knowledge = load_kb(kb)
            meshes = None
            if fcl and any(c.mesh for c in rg.data.assembly.components) and rg.inputs and str(relgraph) != "-":
                from maintplan_cli.relgraph.io import component_meshes

                mesh_dir = resolve_input(relgraph, rg.inputs[0]).parent
                try:
                    meshes = component_meshes(rg.data.assembly, mesh_dir)
                except InputError:
                    meshes = None  # the meshes moved: plan on bounds only (recorded in each primitive's check)
            timing["load_s"] = time.perf_counter() - t0
            t1 = time.perf_counter()
            data = plan_primitives(rg.data, target, knowledge, meshes=meshes, reassemble=reassemble, base=base)
            timing["plan_s"] = time.perf_counter() - t1
            text_out = fmt == "text" or (fmt is None and output.suffix.lower() == ".txt")
            if text_out:
                atomic_write_text(output, "".join(p.text + "\n" for p in data.primitives),
                                  forbid=[Path(relgraph)] + ([Path(kb)] if kb else []))
            else:
                if fmt is None and str(output) == "-":
                    fmt = "json"
                params = {"seed": seed, "target": target, "base": base, "reassemble": reassemble,
                          "fcl": meshes is not None, "kb": knowledge.data.name}
                ins = refs(output, relgraph, kb, roles=["relgraph", "kb"] if kb else ["relgraph"])
                write_artifact(output, MPSet(data=data, inputs=ins, params=params, timing=timing), fmt=fmt)
            info(f"[green]ok[/] {len(data.primitives)} primitives free {target}"
                 + (" (reassembly)" if reassemble else ""))
            emit_summary(json_, {"output": str(output), "target": target,
                                 "primitives": [p.id for p in data.primitives],
                                 "moved": sorted({p.component for p in data.primitives})}, output)
