"""Golden: Table I of the paper, line for line (order of independent lines aside)."""

from __future__ import annotations

import pytest

from maintplan_cli.mp_plan.build import plan_primitives
from tests.mp_plan.conftest import TABLE_I_TARGETS

TABLE_I = {
    "block": ["free(block) <= pull[gr.2f, lin(block)]"],
    "puzzle": ["free(puzzle_1) <= pull[gr.2f, lin(puzzle_1)]"],
    "screwed_block": [
        "fits(screw_1) <= twist[sd, rot(screw_1)]",
        "free(screw_1) <= pull[gr.3f, fits(screw_1)]",
        "fits(screw_2) <= twist[sd, rot(screw_2)]",
        "free(screw_2) <= pull[gr.3f, fits(screw_2)]",
        "free(block) <= pull[gr.2f, agpp(block)]",
    ],
    "valve": [
        "free(airhose_1) <= pull[gr.ah, fits(airhose_1)]",
        "free(airhose_3) <= pull[gr.ah, fits(airhose_3)]",
        "fits(screw_1) <= twist[sd.M4, rot(screw_1)]",
        "free(screw_1) <= pull[gr.3f, fits(screw_1)]",
        "free(connector) <= pull[gr.2f, lin(connector)]",
        "fits(screw_2) <= twist[sd.M4, rot(screw_2)]",
        "free(screw_2) <= pull[gr.3f, fits(screw_2)]",
        "fits(screw_3) <= twist[sd.M4, rot(screw_3)]",
        "free(screw_3) <= pull[gr.3f, fits(screw_3)]",
        "free(valve) <= pull[gr.2f, agpp(valve)]",
    ],
}


@pytest.mark.parametrize("name", sorted(TABLE_I))
def test_table_i_lines(sample_graphs, name):
    data = plan_primitives(sample_graphs[name], TABLE_I_TARGETS[name])
    lines = [p.text for p in data.primitives]
    assert len(lines) == len(set(lines))
    assert sorted(lines) == sorted(TABLE_I[name])
    # Table I's own order is one of the orders the precedences allow
    ids = {p.text: p.id for p in data.primitives}
    pos = {ids[t]: i for i, t in enumerate(TABLE_I[name])}
    for p in data.primitives:
        assert all(pos[r] < pos[p.id] for r in p.requires), (p.id, p.requires)


@pytest.mark.parametrize("name", sorted(TABLE_I))
def test_plan_order_respects_requires_and_ends_with_target(sample_graphs, name):
    data = plan_primitives(sample_graphs[name], TABLE_I_TARGETS[name])
    seen = set()
    for p in data.primitives:
        assert set(p.requires) <= seen
        seen.add(p.id)
    assert data.primitives[-1].component == TABLE_I_TARGETS[name]
    assert data.primitives[-1].post == "free"


def test_valve_precedences_are_the_blockers(sample_graphs):
    data = plan_primitives(sample_graphs["valve"], "valve")
    req = {p.id: p.requires for p in data.primitives}
    assert req["pull:valve"] == ["pull:airhose_1", "pull:airhose_3", "pull:connector",
                                 "pull:screw_1", "pull:screw_2", "pull:screw_3"]
    assert req["pull:screw_2"] == ["twist:screw_2"]
    assert req["twist:screw_2"] == [] and req["pull:airhose_1"] == []
    assert "airhose_2" not in {p.component for p in data.primitives}


def test_valve_poses_efforts_and_tables(sample_graphs):
    data = plan_primitives(sample_graphs["valve"], "valve")
    by = {p.id: p for p in data.primitives}
    tw = by["twist:screw_1"]
    assert tw.torque == pytest.approx(2.9) and tw.thread == "M4"
    assert tw.pose.direction == pytest.approx([0, 0, 1])
    # 8 mm of M4 thread (0.7 mm pitch) is 8 / 0.7 turns
    assert tw.pose.rotation == pytest.approx(2 * 3.141592653589793 * 0.008 / 0.0007)
    for p in data.primitives:
        d = p.pose
        assert sum(x * x for x in d.direction) == pytest.approx(1.0)
        assert d.target == pytest.approx([a + d.distance * u for a, u in zip(d.approach, d.direction)], abs=1e-9)
        assert d.distance > 0
    # leaving the body: the hoses and the connector go up (+z), the valve off the plate upwards
    for c in ("pull:airhose_1", "pull:connector", "pull:valve"):
        assert by[c].pose.direction == pytest.approx([0, 0, 1], abs=1e-9)
    assert by["pull:airhose_1"].force == 60.0 and by["pull:valve"].tool == "gr.2f"
    assert set(data.tools) == {"gr.ah", "gr.2f", "gr.3f", "sd.M4"}
    assert data.tool_change["gr.2f"]["gr.3f"] == 4.0 and data.tool_change["sd.M4"]["gr.ah"] == 8.0


def test_reassembly_reverses_plan(sample_graphs):
    dis = plan_primitives(sample_graphs["screwed_block"], "block")
    re = plan_primitives(sample_graphs["screwed_block"], "block", reassemble=True)
    assert re.mode == "reassemble"
    assert [p.component for p in re.primitives] == [p.component for p in reversed(dis.primitives)]
    first = re.primitives[0]
    assert first.text == "agpp(block) <= put[gr.2f, free(block)]" and first.requires == []
    assert [p.text for p in re.primitives][-2:] == ["fits(screw_1) <= put[gr.3f, free(screw_1)]",
                                                    "rot(screw_1) <= twist[sd, fits(screw_1)]"]
    by = {p.id: p for p in re.primitives}
    assert by["put:screw_1"].requires == ["put:block"]
    assert by["twist:screw_1"].requires == ["put:screw_1"]
    assert by["twist:screw_1"].pose.rotation < 0
    assert by["put:block"].pose.direction == pytest.approx([-x for x in dis.primitives[-1].pose.direction])
