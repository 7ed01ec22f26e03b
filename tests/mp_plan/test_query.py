"""The planner's re-query agrees with relgraph's analyze_components on rebuilt models."""

from __future__ import annotations

import numpy as np
import pytest

from maintplan_cli.mp_plan.blockers import blocker_sets
from maintplan_cli.mp_plan.query import RelationQuery, State, unscrew_features
from maintplan_cli.relgraph.sda import analyze_components, directions_of


def rebuilt(asm, state: State):
    """The modified model written out: removed parts' connections dropped, twisted screws concentric."""
    cons = []
    for c in asm.connections:
        if c.a in state.removed or c.b in state.removed:
            continue
        if c.a in state.unscrewed or c.b in state.unscrewed:
            c = c.model_copy(update={"features": unscrew_features(c.features)})
        cons.append(c)
    return asm.model_copy(update={"connections": cons})


@pytest.mark.parametrize("name", ["puzzle", "screwed_block", "valve"])
def test_requery_matches_relgraph(sample_graphs, name):
    rg = sample_graphs[name]
    q = RelationQuery(rg.assembly, rg.directions.to_numpy(), rg.n_samples)
    index = directions_of(rg)
    ids = [c.id for c in rg.assembly.components]
    rng = np.random.default_rng(1)
    states = [State()]
    for _ in range(12):
        removed = {i for i in ids if rng.random() < 0.3}
        unscrewed = {i for i in ids if i.startswith("screw") and rng.random() < 0.5}
        states.append(State(removed, unscrewed))
    for st in states:
        ref = analyze_components(rebuilt(rg.assembly, st), index)
        for cid in ids:
            if cid in st.removed:
                continue
            ans = q.query(cid, st)
            assert ans.sdof == ref[cid].sdof, (cid, st)
            if ref[cid].rotation_axis is not None:
                assert np.allclose(ans.rotation_axis, ref[cid].rotation_axis)


def test_initial_state_is_the_relation_graph(sample_graphs):
    rg = sample_graphs["valve"]
    q = RelationQuery(rg.assembly, rg.directions.to_numpy(), rg.n_samples)
    assert {c.id: q.query(c.id, State()).sdof for c in rg.assembly.components} == {c.id: c.sdof for c in rg.components}


def test_blocker_sets_of_valve(sample_graphs):
    rg = sample_graphs["valve"]
    q = RelationQuery(rg.assembly, rg.directions.to_numpy(), rg.n_samples)
    sets = blocker_sets(q, "valve", State())
    assert frozenset({"airhose_1", "airhose_3", "connector", "screw_1", "screw_2", "screw_3"}) in sets
    assert all("airhose_2" not in s for s in sets)
    # every set frees the valve, and none contains another
    for s in sets:
        assert q.query("valve", State(), extra_removed=tuple(s)).sdof != "fix"
        assert not any(o < s for o in sets)


def test_requery_matches_relgraph_on_generated_stack():
    from maintplan_cli.relgraph.generator import generate_assembly
    from maintplan_cli.relgraph.sda import build_relation_graph

    asm = generate_assembly(60, np.random.default_rng(2))
    rg = build_relation_graph(asm, n_samples=3000, rng=np.random.default_rng(0))
    q = RelationQuery(rg.assembly, rg.directions.to_numpy(), rg.n_samples)
    index = directions_of(rg)
    ids = [c.id for c in asm.components]
    rng = np.random.default_rng(5)
    for _ in range(6):
        st = State({i for i in ids if rng.random() < 0.4}, {i for i in ids if i.startswith("screw") and rng.random() < 0.5})
        ref = analyze_components(rebuilt(rg.assembly, st), index)
        got = {c: q.query(c, st).sdof for c in ids if c not in st.removed}
        assert got == {c: ref[c].sdof for c in got}


def test_allowed_exact_rays_and_axes_match_relgraph_on_random_stacks():
    """The bitset re-query keeps relgraph's exact allowed rays and rotation axes, state by state."""
    from maintplan_cli.geometry.sphere import ray_keys
    from maintplan_cli.relgraph.generator import generate_assembly
    from maintplan_cli.relgraph.sda import build_relation_graph

    for seed in (3, 8):
        asm = generate_assembly(45, np.random.default_rng(seed))
        rg = build_relation_graph(asm, n_samples=1500, rng=np.random.default_rng(seed))
        dirs = rg.directions.to_numpy()
        q = RelationQuery(rg.assembly, dirs, rg.n_samples)
        index = directions_of(rg)
        ids = [c.id for c in asm.components]
        rng = np.random.default_rng(seed + 10)
        for _ in range(4):
            st = State({i for i in ids if rng.random() < 0.3},
                       {i for i in ids if i.startswith("screw") and rng.random() < 0.6})
            ref = analyze_components(rebuilt(rg.assembly, st), index)
            for cid in ids:
                if cid in st.removed:
                    continue
                ans, want = q.query(cid, st), ref[cid]
                assert ans.sdof == want.sdof, (cid, st)
                idx = want.space.indices.to_numpy()
                theirs = {tuple(k) for k in ray_keys(dirs[idx[idx >= rg.n_samples]]).tolist()}
                ours = {tuple(k) for k in ray_keys(ans.rays).tolist()}
                assert theirs <= ours, cid  # ours may add cross products of dropped thread flanks
                if want.rotation_axis is not None:
                    assert np.allclose(ans.rotation_axis, want.rotation_axis), cid
