"""The relgraph stage between files: read a model or mesh folder, run Algorithm 1, write G_sdof.

``run_relgraph(request)`` is what ``maintplan relgraph``, ``maintplan run`` and
``maintplan batch`` call.
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from maintplan_cli.artifacts.io import refs, write_artifact
from maintplan_cli.artifacts.relgraph import RelGraph
from maintplan_cli.errors import InputError, UsageError
from maintplan_cli.geometry.tol import DEFAULT
from maintplan_cli.geometry.units import check_unit_option
from maintplan_cli.relgraph.io import load_model, write_model
from maintplan_cli.relgraph.request import RelgraphRequest
from maintplan_cli.relgraph.sda import build_relation_graph
from maintplan_cli.runner import SILENT, Log, StageResult


def run_relgraph(req: RelgraphRequest, log: Log = SILENT) -> StageResult:
    """Compute every component's disassembly space and sdof; write the relation graph."""
    check_unit_option(req.unit)
    if req.clearance is not None and not 0 < req.clearance < 0.1:
        raise UsageError("--clearance: must be > 0 and < 0.1 (metres)")
    timing = {}
    t0 = time.perf_counter()
    tol = DEFAULT
    # one generator from --seed: the contact samples of a mesh folder, then the sphere
    rng = np.random.default_rng(req.seed)
    loaded = load_model(req.model, unit=req.unit, warn=log.warn, tol=tol, rng=rng, clearance=req.clearance)
    timing["load_s"] = time.perf_counter() - t0
    if req.emit_model is not None:
        if not loaded.from_meshes:
            raise UsageError("--emit-model needs a mesh folder as input (the model is already given)")
        write_model(req.emit_model, loaded, fmt=req.fmt)
        log.info(f"wrote derived model {req.emit_model}")
    t1 = time.perf_counter()
    data = build_relation_graph(loaded.assembly, n_samples=req.samples, rng=rng, tol=tol)
    timing["sda_s"] = time.perf_counter() - t1
    if req.verify:
        from maintplan_cli.relgraph.verify import verify_relation_graph  # python-fcl: only when asked

        if not loaded.meshes:
            raise InputError(f"{req.model}: --verify needs meshes, and no component names one (add mesh: files)")
        t2 = time.perf_counter()
        got = verify_relation_graph(data, loaded.meshes, clearance=loaded.clearance)
        data = data.model_copy(update={"verify": got})
        timing["verify_s"] = time.perf_counter() - t2
    params = {"seed": req.seed, "n_samples": req.samples, "verify": req.verify}
    if loaded.from_meshes:
        params["unit"] = loaded.unit
        params["unit_source"] = loaded.unit_reason
        params["unit_to_m"] = loaded.assembly.unit_to_m
        params["radial_clearance_m"] = loaded.clearance
    art = RelGraph(data=data, inputs=refs(req.output, *loaded.input_files), params=params, timing=timing)
    write_artifact(req.output, art, fmt=req.fmt)
    if req.plot is not None:
        from maintplan_cli.relgraph.plots import plot_spaces  # matplotlib: only when asked

        written = plot_spaces(data, req.plot, meshes=loaded.meshes)
        log.info(f"wrote {len(written)} plots to {req.plot}")
    counts: dict[str, int] = {}
    for c in data.components:
        counts[c.sdof] = counts.get(c.sdof, 0) + 1
    summary = {
        "output": str(req.output),
        "components": {c.id: c.sdof for c in data.components},
        "connections": len(data.connections),
    }
    log.done("ok", f"{len(data.components)} components, {len(data.connections)} connections: "
             + ", ".join(f"{k} {v}" for k, v in sorted(counts.items())))
    if data.verify is not None:
        failed = [v.id for v in data.verify if not v.passed]
        summary["verify_passed"] = not failed
        if failed:
            log.warn(f"verify: {len(failed)} component(s) disagree with the collision sweep: {', '.join(failed)}")
        else:
            log.info(f"verify: all {len(data.verify)} meshed components agree with the collision sweep")
    return StageResult(Path(req.output), art, summary)
