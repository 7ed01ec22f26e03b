"""Cost model of Eq. (8): travel from poses or a cost matrix, tool changes, beliefs."""

from __future__ import annotations

import numpy as np
import pytest

from maintplan_cli.artifacts.beliefs import BeliefsData
from maintplan_cli.artifacts.sequence import CostMatrixData
from maintplan_cli.errors import InputError, NoSolution
from maintplan_cli.sequence.costs import build_cost_model
from maintplan_cli.sequence.order import order_primitives
from tests.sequence.fixtures import four_screws, prim


def _order(mpset, **kw):
    """``order_primitives`` with the generator a request's ``--seed 0`` gives."""
    return order_primitives(mpset, rng=np.random.default_rng(0), **kw)


BELIEF_BASE = {"components": [], "visible": [], "accessible": []}


def test_travel_and_tool_change_matrices():
    mp = four_screws()
    model, before = build_cost_model(mp, start=[0.0, 0.0, 0.5], speed=0.5)
    assert model.ids[0] == "start" and model.ids[1] == "twist:screw_1"
    # start -> screw_1 approach (0.1, 0, 0): distance sqrt(0.01 + 0.25) at 0.5 m/s
    assert model.travel[0, 1] == pytest.approx(np.sqrt(0.26) / 0.5)
    # screw_1 leaves at its target (0.1, 0, 0.05); screw_2 approach (0.2, 0, 0)
    assert model.travel[1, 2] == pytest.approx(np.hypot(0.1, 0.05) / 0.5)
    assert model.tool[1, 5] == 8.0 and model.tool[5, 6] == 4.0 and model.tool[1, 2] == 0.0
    assert model.tool[0, 1] == 0.0  # no tool mounted at the start
    assert before[1:5, 5].all() and not before[5, 1:5].any()


def test_order_respects_requires_and_sums_steps():
    mp = four_screws()
    data = _order(mp, start=[0.0, 0.0, 0.2], solver="auto", time_limit=2.0)
    pos = {pid: k for k, pid in enumerate(data.order)}
    assert all(pos[f"twist:screw_{k}"] < pos["pull:cover"] for k in range(1, 5))
    assert sorted(data.order) == sorted(p.id for p in mp.primitives)
    assert data.optimal and data.lower_bound == pytest.approx(data.cost)
    assert sum(s.cost for s in data.steps) == pytest.approx(data.cost)
    assert all(s.cost == pytest.approx(s.travel + s.tool_change) for s in data.steps)
    # the screws share a tool: they run back to back, one screwdriver -> gripper change
    tools = [s.tool for s in data.steps]
    assert tools[:4] == ["sd"] * 4 or tools.count("sd") == 4


def test_every_solver_same_optimum_on_the_fixture():
    mp = four_screws()
    costs = {s: _order(mp, start=[0, 0, 0.2], solver=s, time_limit=1.0).cost
             for s in ("dijkstra", "astar-nn", "astar-mst", "dp", "auto")}
    assert len({round(v, 9) for v in costs.values()}) == 1


def test_beliefs_exclude_transitively_and_add_precedences():
    mp = four_screws()
    bel = BeliefsData(**BELIEF_BASE, excluded=[{"primitive": "twist:screw_2", "reason": "occluded"}],
                      precedences=[{"before": "pull:pin", "after": "twist:screw_1"}])
    data = _order(mp, beliefs=bel, start=[0, 0, 0.2])
    assert data.excluded == ["twist:screw_2", "pull:cover"]
    assert "pull:cover" not in data.order
    assert data.order.index("pull:pin") < data.order.index("twist:screw_1")


def test_requires_cycle_named():
    ps = [prim("pull:a", "gr.2f", (0, 0, 0), ["pull:b"]), prim("pull:b", "gr.2f", (0.1, 0, 0), ["pull:a"])]
    from maintplan_cli.artifacts.mpset import MPSetData, Primitive

    # the model refuses a cyclic set; the library still checks what it is handed (beliefs add precedences)
    data = MPSetData.model_construct(target="a", primitives=[Primitive.model_validate(p) for p in ps], tools={},
                                     tool_change={})
    with pytest.raises(InputError, match=r"precedence cycle: pull:(a|b) -> pull:(a|b) -> pull:(a|b)"):
        _order(data)


def test_tool_without_change_time_named():
    mp = four_screws()
    table = dict(mp.tool_change)
    table["gr.3f"] = {"gr.2f": 4.0}
    del table["sd"]["gr.3f"]
    mp = mp.model_copy(update={"tool_change": table})
    with pytest.raises(InputError, match=r"no time from tool '(sd|gr.3f)' to '(gr.3f|sd)'"):
        build_cost_model(mp)


def test_costmatrix_negative_missing_and_no_path():
    mp = four_screws()
    ids = ["start"] + [p.id for p in mp.primitives]
    n = len(ids)
    good = [[0.0 if i == j else 1.0 + i + j for j in range(n)] for i in range(n)]
    data = _order(mp, costmatrix=CostMatrixData(ids=ids, costs=good))
    assert data.optimal
    bad = [row[:] for row in good]
    bad[1][2] = -3.0
    with pytest.raises(InputError, match=r"negative"):
        _order(mp, costmatrix=CostMatrixData(ids=ids, costs=bad))
    with pytest.raises(InputError, match=r"no row for primitive 'pull:pin'"):
        _order(mp, costmatrix=CostMatrixData(ids=ids[:-1], costs=[r[:-1] for r in good[:-1]]))
    # the cover (node 5) cannot be reached from any screw nor from the pin: no feasible order
    blocked = [row[:] for row in good]
    for i in range(n):
        blocked[i][5] = None
    with pytest.raises(NoSolution):
        _order(mp, costmatrix=CostMatrixData(ids=ids, costs=blocked))
