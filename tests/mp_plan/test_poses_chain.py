"""Each primitive starts where the previous one left its part (valve: the pull after a twist).

Checked against the CAD meshes independently of mp-plan's own geometry: the twisted-out
screw is its CAD mesh moved by the engaged thread length (the model's ``screwed``
feature), the pull's target pose puts it clear of every part still present (trimesh's
bounds, not mp-plan's boxes), and the legs, costs and program carry the same poses.
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from maintplan_cli.mp_plan.build import plan_primitives
from tests.conftest import SAMPLES


@pytest.fixture(scope="module")
def valve_plan(sample_graphs):
    from maintplan_cli.relgraph.io import component_meshes

    rg = sample_graphs["valve"]
    meshes = component_meshes(rg.assembly, SAMPLES / "valve")
    return rg, meshes, plan_primitives(rg, "valve", meshes=meshes)


def _engaged(assembly, screw: str) -> tuple[np.ndarray, float]:
    for conn in assembly.connections:
        if screw in (conn.a, conn.b):
            for f in conn.features:
                if f.ssr == "screwed":
                    return np.asarray(f.axis, float) / np.linalg.norm(f.axis), float(f.extent)
    raise AssertionError(f"{screw}: no screwed feature")


def test_pull_after_twist_starts_at_the_twisted_out_pose(valve_plan):
    rg, meshes, data = valve_plan
    prims = {p.id: p for p in data.primitives}
    order = [p.id for p in data.primitives]
    screws = [c.id for c in rg.assembly.components if c.id.startswith("screw_")]
    assert screws
    for s in screws:
        twist, pull = prims[f"twist:{s}"], prims[f"pull:{s}"]
        assert order.index(twist.id) < order.index(pull.id)
        axis, length = _engaged(rg.assembly, s)
        centre = meshes[s].bounds.mean(axis=0)
        # the twist starts at the CAD pose, lifts by the engaged thread length along the axis
        assert twist.pose.approach == pytest.approx(centre, abs=1e-9)
        assert np.asarray(twist.pose.target) == pytest.approx(centre + length * axis, abs=1e-9)
        # the pull starts there, not at the CAD pose
        assert pull.pose.approach == pytest.approx(twist.pose.target, abs=1e-12)
        assert abs(pull.pose.approach[2] - centre[2]) > 0.5 * length
        # and ends with the screw clear of every part still present (bounds of the moved mesh)
        moved = np.asarray(pull.pose.target) - centre
        lo = meshes[s].bounds[0] + moved
        present = [c for c in meshes if c != s and f"pull:{c}" not in order[: order.index(pull.id)]]
        for other in present:
            olo, ohi = meshes[other].bounds
            gap = np.maximum(olo - (meshes[s].bounds[1] + moved), lo - ohi)
            assert gap.max() > 0, f"{s} at its pull target still overlaps {other}'s bounds"


def test_every_primitive_chains_on_its_component(valve_plan, sample_graphs):
    _, _, data = valve_plan
    for prims in (data.primitives, plan_primitives(sample_graphs["valve"], "valve", reassemble=True).primitives):
        last: dict[str, list[float]] = {}
        for p in prims:
            if p.component in last:
                assert p.pose.approach == pytest.approx(last[p.component], abs=1e-12), p.id
            assert np.asarray(p.pose.target) == pytest.approx(
                np.asarray(p.pose.approach) + p.pose.distance * np.asarray(p.pose.direction), abs=1e-9)
            last[p.component] = p.pose.target


def test_legs_costs_and_program_use_the_chained_pose(valve_plan):
    from maintplan_cli.artifacts.mpset import MPSet
    from maintplan_cli.artifacts.sequence import SequenceData
    from maintplan_cli.pathplan.queries import from_sequence
    from maintplan_cli.sequence.costs import build_cost_model

    _, _, data = valve_plan
    order = [p.id for p in data.primitives]
    k = order.index("pull:screw_1")
    assert order[k - 1] == "twist:screw_1"
    env = MPSet(data=data, producer={"name": "test", "version": "0"})
    seq = SequenceData.model_construct(order=order, start=None)
    legs = from_sequence(SimpleNamespace(data=seq), env)
    names = [q.name for q in legs]
    # no leg between the twist and its pull: the pull starts where the twist ended
    assert "leg:twist:screw_1->pull:screw_1" not in names
    pull = legs[names.index("pull:screw_1")]
    assert pull.start == pytest.approx(data.primitives[k - 1].pose.target)
    model, _ = build_cost_model(data)
    i, j = model.ids.index("twist:screw_1"), model.ids.index("pull:screw_1")
    assert model.travel[i, j] == pytest.approx(0.0, abs=1e-12)
    assert model.travel[j, i] > 0

    from maintplan_cli.dsl import ast
    from maintplan_cli.dsl.compiler import compile_program

    prog = compile_program(SequenceData.model_construct(order=order, steps=[], solver="nn", cost=0.0), data)
    decl = {d.name.text: d for d in prog.declarations
            if isinstance(d, ast.PoseDecl)}
    got = [d for n, d in decl.items() if "screw_1.pull.approach" in n]
    assert len(got) == 1
    assert list(got[0].position.values) == pytest.approx(data.primitives[k - 1].pose.target, abs=1e-6)
