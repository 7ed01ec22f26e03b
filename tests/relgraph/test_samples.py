"""Golden sdof of every sample component and the Table I removal sequences."""

from __future__ import annotations

import numpy as np
import pytest

from maintplan_cli.artifacts.assembly import Assembly, AssemblyData
from maintplan_cli.artifacts.io import read_artifact
from maintplan_cli.relgraph.sda import analyze_components, build_relation_graph, directions_of

GOLDEN = {
    "block": {"base": "lin", "block": "lin"},
    "puzzle": {"puzzle_1": "lin", "puzzle_2": "lin", "puzzle_3": "lin", "puzzle_4": "agpp", "puzzle_5": "agpp"},
    "screwed_block": {"base": "fix", "block": "fix", "screw_1": "rot", "screw_2": "rot"},
    "valve": {
        "base": "fix",
        "valve": "fix",
        "connector": "lin",
        "airhose_1": "fits",
        "airhose_2": "fits",
        "airhose_3": "fits",
        "screw_1": "rot",
        "screw_2": "rot",
        "screw_3": "rot",
    },
}
COUNTS = {"block": (2, 1), "puzzle": (5, 10), "screwed_block": (4, 5), "valve": (9, 11)}


def _load(samples, name) -> AssemblyData:
    return read_artifact(samples / name / "assembly.yaml", Assembly).data


@pytest.mark.parametrize("name", sorted(GOLDEN))
def test_golden_sdof(samples, name):
    asm = _load(samples, name)
    assert (len(asm.components), len(asm.connections)) == COUNTS[name]
    rg = build_relation_graph(asm, n_samples=2000, rng=np.random.default_rng(1))
    assert {c.id: c.sdof for c in rg.components} == GOLDEN[name]


def _without(asm: AssemblyData, removed: set[str], unscrewed: set[str] = frozenset()) -> AssemblyData:
    cons = []
    for con in asm.connections:
        if con.a in removed or con.b in removed:
            continue
        if con.a in unscrewed or con.b in unscrewed:
            feats = [
                f.model_copy(update={"ssr": "concentric"}) if f.ssr == "screwed" else f for f in con.features
            ]
            con = con.model_copy(update={"features": feats})
        cons.append(con)
    return asm.model_copy(update={"connections": cons})


def test_valve_table_one_sequence(samples):
    """Table I, valve column: the sdof before and after each of the ten primitives."""
    asm = _load(samples, "valve")
    rg = build_relation_graph(asm, n_samples=2000, rng=np.random.default_rng(2))
    index = directions_of(rg)
    removed, unscrewed = set(), set()

    def sdof(cid):
        return analyze_components(_without(asm, removed, unscrewed), index, [cid])[cid].sdof

    for hose in ("airhose_1", "airhose_3"):
        assert sdof(hose) == "fits"
        removed.add(hose)
    assert sdof("valve") == "fix"
    for screw in ("screw_1", "screw_2", "screw_3"):
        assert sdof(screw) == "rot"
        unscrewed.add(screw)
        assert sdof(screw) == "fits"
        removed.add(screw)
        if screw == "screw_1":
            assert sdof("connector") == "lin"
            removed.add("connector")
        if screw != "screw_3":
            assert sdof("valve") == "fix"
    assert sdof("valve") == "agpp"
    assert sdof("airhose_2") == "fits"


@pytest.mark.parametrize("keep", ["airhose_1", "airhose_3", "connector", "screw_1", "screw_2", "screw_3"])
def test_each_valve_blocker_is_needed(samples, keep):
    """Leaving any one of the removed parts in place keeps the valve fixed."""
    asm = _load(samples, "valve")
    others = {"airhose_1", "airhose_3", "connector", "screw_1", "screw_2", "screw_3"} - {keep}
    rg = build_relation_graph(asm, n_samples=1000, rng=np.random.default_rng(3))
    got = analyze_components(_without(asm, others, {keep}), directions_of(rg), ["valve"])
    assert got["valve"].sdof == "fix"


def test_screwed_block_sequence(samples):
    asm = _load(samples, "screwed_block")
    rg = build_relation_graph(asm, n_samples=1000, rng=np.random.default_rng(4))
    index = directions_of(rg)
    assert analyze_components(_without(asm, set(), {"screw_1"}), index, ["screw_1"])["screw_1"].sdof == "fits"
    got = analyze_components(_without(asm, {"screw_1", "screw_2"}), index, ["block"])["block"]
    assert got.sdof == "agpp" and got.space.summary.dimension == 3
    assert got.free_axes == ["+x", "-x", "+y", "-y", "+z"]
