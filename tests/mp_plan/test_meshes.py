"""Straight from CAD: relgraph on the shared mesh folders, then mp-plan for every part."""

from __future__ import annotations

import numpy as np
import pytest

from maintplan_cli.errors import NoSolution
from maintplan_cli.mp_plan.build import plan_primitives


def test_every_part_of_every_mesh_folder(shared_data):
    from maintplan_cli.relgraph.io import load_model
    from maintplan_cli.relgraph.sda import build_relation_graph

    folders = sorted(p for p in (shared_data / "assemblies").iterdir() if p.is_dir())
    if not folders:
        pytest.skip("no mesh folders in the shared data")
    outcomes = {}
    for folder in folders:
        loaded = load_model(folder, rng=np.random.default_rng(0), warn=lambda _msg: None)
        rg = build_relation_graph(loaded.assembly, n_samples=2000, rng=np.random.default_rng(0))
        for comp in rg.assembly.components:
            try:
                data = plan_primitives(rg, comp.id, meshes=loaded.meshes)
            except NoSolution as exc:
                msg = str(exc)
                assert msg.startswith(f"{comp.id} is ") and "\n" not in msg
                outcomes[(folder.name, comp.id)] = "explained"
                continue
            last = data.primitives[-1]
            assert last.component == comp.id and last.post == "free"
            assert all(p.check in ("fcl", "fcl-colliding", "axis") for p in data.primitives)
            outcomes[(folder.name, comp.id)] = [p.text for p in data.primitives]
    nut = outcomes.get(("factory_nut_bolt_m16", "nut"))
    if nut not in (None, "explained"):  # the thread's flanks go with the screwed relation once twisted
        assert nut == ["fits(nut) <= twist[wr, rot(nut)]", "free(nut) <= pull[gr.3f, fits(nut)]"]
    peg = outcomes.get(("factory_round_peg_hole_8mm", "peg"))
    if peg not in (None, "explained"):
        assert peg == ["free(peg) <= pull[gr.2f, fits(peg)]"]
