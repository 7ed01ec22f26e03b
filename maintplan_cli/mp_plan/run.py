"""The mp-plan stage between files: read a relation graph, plan the primitives that free the target, write.

``run_mp_plan(request)`` is what ``maintplan mp-plan``, ``maintplan run`` and
``maintplan batch`` call.
"""

from __future__ import annotations

import time
from pathlib import Path

from maintplan_cli.artifacts.io import (
    atomic_write_text,
    check_inputs,
    display,
    read_artifact,
    refs,
    resolve_input,
    sha256_file,
)
from maintplan_cli.artifacts.mpset import MPSet
from maintplan_cli.artifacts.relgraph import RelGraph
from maintplan_cli.errors import InputError
from maintplan_cli.mp_plan.build import plan_primitives
from maintplan_cli.mp_plan.kb import load_kb
from maintplan_cli.mp_plan.request import MpPlanRequest
from maintplan_cli.relgraph.io import component_meshes
from maintplan_cli.runner import SILENT, Log, StageResult, finish


def run_mp_plan(req: MpPlanRequest, log: Log = SILENT) -> StageResult:
    """Plan the manipulation primitives that free ``req.target``; write the MP set (or its text)."""
    relgraph, assembly, kb, output, fmt = req.relgraph, req.assembly, req.kb, req.output, req.fmt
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
    if req.fcl and any(c.mesh for c in rg.data.assembly.components) and rg.inputs and str(relgraph) != "-":
        mesh_dir = resolve_input(relgraph, rg.inputs[0]).parent
        try:
            meshes = component_meshes(rg.data.assembly, mesh_dir)
        except InputError:
            meshes = None  # the meshes moved: plan on bounds only (recorded in each primitive's check)
    timing["load_s"] = time.perf_counter() - t0
    t1 = time.perf_counter()
    data = plan_primitives(rg.data, req.target, knowledge, meshes=meshes, reassemble=req.reassemble, base=req.base)
    timing["plan_s"] = time.perf_counter() - t1
    summary = {"output": str(output), "target": req.target, "primitives": [p.id for p in data.primitives],
               "moved": sorted({p.component for p in data.primitives})}
    message = f"{len(data.primitives)} primitives free {req.target}" + (" (reassembly)" if req.reassemble else "")
    if fmt == "text" or (fmt is None and output.suffix.lower() == ".txt"):
        atomic_write_text(output, "".join(p.text + "\n" for p in data.primitives),
                          forbid=[Path(relgraph)] + ([Path(kb)] if kb else []))
        log.done("ok", message)
        return StageResult(Path(output), None, summary)
    if fmt is None and str(output) == "-":
        fmt = "json"
    params = {"seed": req.seed, "target": req.target, "base": req.base, "reassemble": req.reassemble,
              "fcl": meshes is not None, "kb": knowledge.data.name}
    ins = refs(output, relgraph, kb, roles=["relgraph", "kb"] if kb else ["relgraph"])
    art = MPSet(data=data, inputs=ins, params=params, timing=timing)
    return finish(output, art, summary, fmt=fmt, log=log, message=message)
