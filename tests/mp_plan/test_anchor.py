"""The base stays put: KB anchors, --base, and the inferred base of mesh-derived models."""

from __future__ import annotations

import copy
import json

import numpy as np
import pytest

from maintplan_cli.cli.main import app
from maintplan_cli.errors import InputError
from maintplan_cli.mp_plan.build import plan_primitives
from tests.mp_plan.data import POCKET, SANDWICH, relgraph_of


def _as_parts(model: dict, meshes: bool) -> dict:
    m = copy.deepcopy(model)
    for c in m["components"]:
        c["type"] = "part"
        if meshes:
            c["mesh"] = f"{c['id']}.obj"
    return m


def test_base_option_keeps_the_cover():
    rg = relgraph_of(SANDWICH)
    assert [p.id for p in plan_primitives(rg, "plate").primitives] == ["pull:cover", "pull:plate"]
    data = plan_primitives(rg, "plate", base="cover")
    assert [p.id for p in data.primitives] == ["pull:pin", "pull:plate"]
    assert data.anchors == ["base", "cover"]


def test_unknown_base():
    with pytest.raises(InputError, match="--base: unknown component 'nope'"):
        plan_primitives(relgraph_of(SANDWICH), "plate", base="nope")


def test_mesh_derived_model_infers_the_largest_part_as_base():
    rg = relgraph_of(_as_parts(SANDWICH, meshes=True))
    for comp in ("plate", "cover", "pin", "bracket"):
        data = plan_primitives(rg, comp)
        assert data.anchors == ["base"]
        assert all(p.component != "base" for p in data.primitives)
    # a hand-written model without anchors and without meshes infers nothing
    assert plan_primitives(relgraph_of(_as_parts(SANDWICH, meshes=False)), "plate").anchors == []


def test_either_side_of_the_pocket_can_be_the_base():
    rg = relgraph_of(_as_parts(POCKET, meshes=False))
    assert [p.id for p in plan_primitives(rg, "part", base="housing").primitives] == ["pull:lid", "pull:part"]
    data = plan_primitives(rg, "part", base="lid")
    assert data.anchors == ["lid"] and all(p.component != "lid" for p in data.primitives)


def test_gear_base_is_inferred(shared_data):
    from maintplan_cli.relgraph.io import load_model
    from maintplan_cli.relgraph.sda import build_relation_graph

    folder = shared_data / "assemblies" / "industreal_gears"
    if not folder.is_dir():
        pytest.skip("no industreal_gears mesh folder")
    loaded = load_model(folder, rng=np.random.default_rng(0), warn=lambda _msg: None)
    rg = build_relation_graph(loaded.assembly, n_samples=1000, rng=np.random.default_rng(0))
    data = plan_primitives(rg, "gear_small", meshes=loaded.meshes)
    assert data.anchors == ["gear_base"]
    assert all(p.component != "gear_base" for p in data.primitives)


def test_cli_base_option(tmp_path):
    from tests.mp_plan.test_cli import one_line_error, relgraph, runner

    _, rg = relgraph(tmp_path, "screwed_block")
    res = runner.invoke(app, ["mp-plan", str(rg), "--target", "block", "--base", "screw_1", "-q", "-o", "-"])
    assert "block is fixed" in one_line_error(res, 3)  # screw_1 held: the block stays
    res = runner.invoke(app, ["mp-plan", str(rg), "--target", "block", "--base", "nope", "-q", "-o", "-"])
    assert "--base: unknown component 'nope'" in one_line_error(res, 1)
    res = runner.invoke(app, ["mp-plan", str(rg), "--target", "screw_1", "--base", "base", "-q", "-o", "-"])
    assert res.exit_code == 0 and json.loads(res.stdout)["params"]["base"] == "base"
