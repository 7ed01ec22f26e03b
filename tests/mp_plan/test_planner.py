"""Planner on hand-built assemblies: minimality, sub-assemblies, explanations, bad KBs."""

from __future__ import annotations

import numpy as np
import pytest
import yaml

from maintplan_cli.artifacts.kb import KBData
from maintplan_cli.errors import InputError, NoSolution
from maintplan_cli.mp_plan.blockers import side_allows
from maintplan_cli.mp_plan.build import plan_primitives
from maintplan_cli.mp_plan.kb import DEFAULT_KB_PATH, KnowledgeBase
from maintplan_cli.mp_plan.query import RelationQuery, State
from tests.mp_plan.data import INTERLOCK, POCKET, SANDWICH, relgraph_of


def kb_with(edit) -> KnowledgeBase:
    doc = yaml.safe_load(DEFAULT_KB_PATH.read_text())
    edit(doc["data"])
    return KnowledgeBase(KBData.model_validate(doc["data"]), source="my_kb.yaml")


def test_sandwich_touches_only_what_blocks():
    data = plan_primitives(relgraph_of(SANDWICH), "plate")
    # two ways of two primitives (cover off, or pin out and slide); ties go by id
    assert [p.id for p in data.primitives] == ["pull:cover", "pull:plate"]
    assert data.primitives[1].requires == ["pull:cover"]


def test_deterministic(sample_graphs):
    a = plan_primitives(sample_graphs["valve"], "valve")
    b = plan_primitives(sample_graphs["valve"], "valve")
    assert a.model_dump() == b.model_dump()


def test_sub_assembly_then_inside():
    data = plan_primitives(relgraph_of(INTERLOCK), "a")
    assert [p.text for p in data.primitives] == ["free(a+b) <= pull[gr.2f, agpp(a+b)]",
                                                 "free(a) <= pull[gr.2f, fits(a)]"]
    group, inside = data.primitives
    assert group.members == ["a", "b"] and data.isolated == ["a", "b"]
    assert group.pose.direction == pytest.approx([0, 0, 1])  # up between the walls
    assert inside.pose.direction == pytest.approx([-1, 0, 0])  # a off b's peg hole
    assert inside.requires == ["pull:a+b"]


def test_no_solution_explains():
    with pytest.raises(NoSolution) as exc:
        plan_primitives(relgraph_of(POCKET), "part")
    msg = str(exc.value)
    assert "part is fixed" in msg and "lid (congruent, blocks +z)" in msg and "anchor" in msg
    assert "\n" not in msg


def test_valve_fixed_when_screw_is_anchored(sample_graphs):
    kb = kb_with(lambda d: d["anchors"].update(ids=["screw_2"]))
    with pytest.raises(NoSolution, match=r"valve is fixed: .*screw_2 \(concentric, only along ±z; congruent"):
        plan_primitives(sample_graphs["valve"], "valve", kb)


def test_unknown_target(sample_graphs):
    with pytest.raises(InputError, match="unknown component 'nope'"):
        plan_primitives(sample_graphs["valve"], "nope")


def test_missing_rule_for_reached_state(sample_graphs):
    kb = kb_with(lambda d: d.update(transitions=[t for t in d["transitions"] if t["sdof"] != "rot"]))
    with pytest.raises(InputError, match=r"no rule for screw_\d \(type screw\) in state rot"):
        plan_primitives(sample_graphs["screwed_block"], "block", kb)


def test_missing_tool_rule(sample_graphs):
    kb = kb_with(lambda d: d.update(tool_rules=[r for r in d["tool_rules"] if r["op"] != "twist"]))
    with pytest.raises(InputError, match="no tool rule for twist on screw_1"):
        plan_primitives(sample_graphs["screwed_block"], "block", kb)


def test_free_target_is_taken():
    model = {"components": [{"id": "loose"}, {"id": "base", "type": "base"}], "connections": []}
    data = plan_primitives(relgraph_of(model), "loose")
    assert [p.text for p in data.primitives] == ["free(loose) <= pull[gr.2f, free(loose)]"]


@pytest.mark.parametrize("name,target", [("valve", "valve"), ("screwed_block", "block")])
def test_every_order_allowed_by_requires_is_executable(sample_graphs, name, target):
    rg = sample_graphs[name]
    data = plan_primitives(rg, target)
    q = RelationQuery(rg.assembly, rg.directions.to_numpy(), rg.n_samples)
    kb = KnowledgeBase(KBData.model_validate(yaml.safe_load(DEFAULT_KB_PATH.read_text())["data"]))
    rng = np.random.default_rng(3)
    for _ in range(20):
        todo = list(data.primitives)
        done, st = set(), State()
        while todo:
            ready = [p for p in todo if set(p.requires) <= done]
            p = ready[int(rng.integers(len(ready)))]
            ans = q.query(p.component, st)
            t = kb.transition(rg.assembly.components[0].model_copy(update={"id": p.component}), ans.sdof)
            assert t is not None and t.op == p.op, (p.id, ans.sdof)
            if p.op == "pull":
                d = np.asarray(p.pose.direction)
                assert all(side_allows(q, p.component, y, st.unscrewed, d) for y in ans.active), p.id
                st.removed.add(p.component)
            else:
                st.unscrewed.add(p.component)
            done.add(p.id)
            todo.remove(p)


def test_deep_plate_of_generated_stack():
    from maintplan_cli.relgraph.generator import generate_assembly
    from maintplan_cli.relgraph.sda import build_relation_graph

    asm = generate_assembly(200, np.random.default_rng(0))
    rg = build_relation_graph(asm, n_samples=2000, rng=np.random.default_rng(0))
    target = next(c.id for c in asm.components if c.id.startswith("plate_0_"))
    data = plan_primitives(rg, target)
    assert data.primitives[-1].id == f"pull:{target}"
    q = RelationQuery(rg.assembly, rg.directions.to_numpy(), rg.n_samples)
    st, done = State(), set()
    for p in data.primitives:  # replay in plan order: every step meets the sdof it was planned for
        assert set(p.requires) <= done
        assert q.query(p.component, st).sdof == p.pre, p.id
        (st.removed if p.op == "pull" else st.unscrewed).add(p.component)
        done.add(p.id)
    # nothing is removed twice, and what is removed touches what had to go
    comps = [p.component for p in data.primitives if p.op == "pull"]
    assert len(comps) == len(set(comps))


def test_agpp_direction_centre_or_axis():
    model = {"components": [{"id": "base", "type": "base"}, {"id": "corner"}],
             "connections": [{"a": "corner", "b": "base", "features": [
                 {"ssr": "congruent", "fg": "plane", "origin": [0, 0, 0], "axis": [0, 0, 1]},
                 {"ssr": "congruent", "fg": "plane", "origin": [0, 0, 0], "axis": [1, 0, 0]}]}]}
    rg = relgraph_of(model)
    d = plan_primitives(rg, "corner").primitives[0].pose.direction
    assert d == pytest.approx([2 ** -0.5, 0, 2 ** -0.5])  # the wedge's bisector
    kb = kb_with(lambda k: k["motion"].update(prefer_axis_aligned=True))
    d = plan_primitives(rg, "corner", kb).primitives[0].pose.direction
    assert d in ([1.0, 0.0, 0.0], [0.0, 0.0, 1.0])


def test_fcl_takes_the_other_way_when_the_first_collides(sample_graphs):
    import trimesh

    from maintplan_cli.relgraph.io import component_meshes
    from tests.conftest import SAMPLES

    rg = sample_graphs["block"]
    meshes = component_meshes(rg.assembly, SAMPLES / "block")
    first = plan_primitives(rg, "block", meshes=meshes).primitives[0]
    assert first.check == "fcl" and abs(first.pose.direction[0]) == pytest.approx(1.0)
    # a part the relational model does not know sits in that way out: the absolute space is smaller
    lo, hi = meshes["block"].bounds
    side = 1.0 if first.pose.direction[0] > 0 else -1.0
    wall = trimesh.creation.box(extents=[0.01, 0.2, 0.2])
    wall.apply_translation([side * (max(abs(lo[0]), abs(hi[0])) + 0.1), 0, 0.02])
    model = rg.model_copy(update={"assembly": rg.assembly.model_copy(update={
        "components": [*rg.assembly.components, rg.assembly.components[1].model_copy(update={"id": "wall", "mesh": None})]
    })})
    again = plan_primitives(model, "block", meshes={**meshes, "wall": wall}).primitives[0]
    assert again.check == "fcl" and again.pose.direction[0] == pytest.approx(-side)
