"""Algorithm 1 pieces: Marsaglia sphere, getSubSpace cells, dimension and sdof rules."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from maintplan_cli.artifacts.assembly import AssemblyData
from maintplan_cli.geometry.sphere import marsaglia_sphere, unique_rays
from maintplan_cli.relgraph import classify as cl
from maintplan_cli.relgraph.sda import analyze_components, build_relation_graph, make_direction_set
from maintplan_cli.relgraph.subspace import AXIS, HALFSPACE, NONE, axis_mask, get_sub_space, halfspaces_mask


@given(n=st.integers(0, 500), seed=st.integers(0, 2**32 - 1))
@settings(max_examples=25, deadline=None)
def test_marsaglia_unit_and_seeded(n, seed):
    a = marsaglia_sphere(n, np.random.default_rng(seed))
    b = marsaglia_sphere(n, np.random.default_rng(seed))
    assert a.shape == (n, 3)
    assert np.allclose(np.linalg.norm(a, axis=1), 1.0)
    assert np.array_equal(a, b)


def test_marsaglia_matches_scalar_loop():
    """The vectorised batches equal Algorithm 1's scalar rejection loop on one stream."""
    rng = np.random.default_rng(7)
    got = marsaglia_sphere(50, rng)
    rng = np.random.default_rng(7)
    out = []
    while len(out) < 50:
        w = rng.uniform(-1.0, 1.0, size=(int(50 * 1.3) + 16, 2))
        for w1, w2 in w:
            s = w1 * w1 + w2 * w2
            if s < 1 and len(out) < 50:
                r = np.sqrt(1 - s)
                out.append([2 * w1 * r, 2 * w2 * r, 1 - 2 * s])
    assert np.allclose(got, np.array(out))


def test_marsaglia_uniform():
    s = marsaglia_sphere(20000, np.random.default_rng(0))
    assert np.all(np.abs(s.mean(axis=0)) < 0.02)
    assert abs(np.mean(s[:, 2] > 0.5) - 0.25) < 0.02  # a cap of height 1/2 holds 1/4


def test_unique_rays_first_occurrence():
    r = np.array([[0, 0, 1.0], [1, 0, 0], [0, 0, 1.0], [0, 1, 0], [1, 0, 0]])
    u, inv = unique_rays(r)
    assert np.array_equal(u, r[[0, 1, 3]])
    assert np.array_equal(u[inv], r)


@pytest.mark.parametrize(
    "ssr,fg,blind,kind,both",
    [
        ("congruent", "plane", False, HALFSPACE, False),
        ("congruent", "line", False, HALFSPACE, False),
        ("congruent", "point", False, HALFSPACE, False),
        ("congruent", "circle", False, HALFSPACE, False),
        ("concentric", "line", False, AXIS, True),
        ("concentric", "circle", True, AXIS, False),
        ("concentric", "plane", False, AXIS, False),
        ("concentric", "point", False, AXIS, False),
        ("screwed", "line", False, NONE, False),
        ("screwed", "circle", False, NONE, False),
    ],
)
def test_sub_space_cells(ssr, fg, blind, kind, both):
    s = get_sub_space(ssr, fg, [0, 0, 0], np.array([0, 0, 1.0]), blind=blind, sign=-1.0)
    assert s.kind == kind and s.both_ways == both
    assert np.array_equal(s.e, [0, 0, -1.0])  # component b sees -e


def test_sub_space_unknown():
    with pytest.raises(ValueError, match="symbolic spatial relation"):
        get_sub_space("glued", "plane", [0, 0, 0], np.array([0, 0, 1.0]))
    with pytest.raises(ValueError, match="feature geometry"):
        get_sub_space("congruent", "sphere", [0, 0, 0], np.array([0, 0, 1.0]))


def test_masks_keep_boundary_rays():
    d = np.array([[1.0, 0, 0], [0, 0, 1.0], [0, 0, -1.0], [0, 0.6, -0.8]])
    assert halfspaces_mask(d, np.array([[0, 0, 1.0]])).tolist() == [True, True, False, False]
    assert axis_mask(d, np.array([0, 0, 1.0]), True).tolist() == [False, True, True, False]
    assert axis_mask(d, np.array([0, 0, 1.0]), False).tolist() == [False, True, False, False]


def test_dimension():
    assert cl.dimension(np.zeros((0, 3))) == 0
    assert cl.dimension(np.array([[0, 0, 1.0], [0, 0, -1.0]])) == 1
    assert cl.dimension(np.array([[0, 1.0, 0], [0, -1.0, 0], [0, 0, 1.0]])) == 2
    assert cl.dimension(marsaglia_sphere(100, np.random.default_rng(0))) == 3


def _pl(e, o=(0, 0, 0)):
    return {"ssr": "congruent", "fg": "plane", "origin": list(o), "axis": list(e)}


def _model(features_by_part: dict[str, list[dict]]) -> AssemblyData:
    comps = [{"id": "base"}] + [{"id": k} for k in features_by_part]
    cons = [{"a": k, "b": "base", "features": f} for k, f in features_by_part.items()]
    return AssemblyData.model_validate({"components": comps, "connections": cons})


def _sdof(features_by_part):
    asm = _model(features_by_part)
    rg = build_relation_graph(asm, n_samples=2000, rng=np.random.default_rng(0))
    return {c.id: c for c in rg.components}


def test_sdof_rules():
    got = _sdof(
        {
            "lying": [_pl([0, 0, 1])],  # hemisphere
            "slot": [_pl([1, 0, 0]), _pl([-1, 0, 0]), _pl([0, 0, 1])],  # planar fan
            "guide": [_pl([0, 1, 0]), _pl([0, -1, 0]), _pl([0, 0, 1]), _pl([0, 0, -1])],  # line
            "pin": [{"ssr": "concentric", "fg": "line", "origin": [1, 0, 0], "axis": [0, 0, 1]}],
            "keyed": [
                {"ssr": "concentric", "fg": "line", "origin": [2, 0, 0], "axis": [0, 0, 1]},
                {"ssr": "concentric", "fg": "line", "origin": [2.5, 0, 0], "axis": [0, 0, 1]},
            ],
            "screw": [
                {"ssr": "screwed", "fg": "line", "origin": [3, 0, 0], "axis": [0, 0, 1], "thread": "M4"},
                {"ssr": "concentric", "fg": "line", "origin": [3, 0, 1], "axis": [0, 0, 1]},
            ],
            "two_screws": [
                {"ssr": "screwed", "fg": "line", "origin": [4, 0, 0], "axis": [0, 0, 1]},
                {"ssr": "screwed", "fg": "line", "origin": [4.5, 0, 0], "axis": [0, 0, 1]},
            ],
            "boxed": [_pl([0, 0, 1]), _pl([0, 0, -1]), _pl([1, 0, 0]), _pl([-1, 0, 0]), _pl([0, 1, 0]), _pl([0, -1, 0])],
        }
    )
    assert got["lying"].sdof == "agpp" and got["lying"].space.summary.dimension == 3
    assert got["lying"].free_axes == ["+x", "-x", "+y", "-y", "+z"]
    assert got["slot"].sdof == "agpp" and got["slot"].space.summary.dimension == 2
    assert sorted(map(tuple, got["slot"].space.extreme_rays)) == [(0, -1, 0), (0, 1, 0)]
    assert got["guide"].sdof == "lin" and got["guide"].free_axes == ["+x", "-x"]
    assert got["pin"].sdof == "fits" and got["pin"].rotation_axis is not None
    assert got["keyed"].sdof == "lin"  # two parallel pins: no rotation left
    assert got["screw"].sdof == "rot" and got["screw"].rotation_origin == [3.0, 0.0, 0.0]
    assert got["two_screws"].sdof == "fix"
    assert got["boxed"].sdof == "fix"
    assert got["base"].neighbours == sorted(k for k in got if k != "base")


def test_free_component_and_edges():
    asm = AssemblyData.model_validate(
        {
            "components": [{"id": "a"}, {"id": "b"}, {"id": "lone"}],
            "connections": [{"a": "a", "b": "b", "features": [_pl([0, 0, 1])]}],
        }
    )
    rg = build_relation_graph(asm, n_samples=500, rng=np.random.default_rng(0))
    comps = {c.id: c for c in rg.components}
    assert comps["lone"].sdof == "free" and comps["lone"].space.summary.n_allowed == 506
    assert comps["b"].free_axes == ["+x", "-x", "+y", "-y", "-z"]  # b uses -e
    assert rg.connections[0].sdof == "agpp"


def test_same_seed_same_graph_and_requery_equal():
    asm = _model({"pin": [{"ssr": "concentric", "fg": "circle", "origin": [0, 0, 0], "axis": [0, 1, 1], "blind": True}]})
    a = build_relation_graph(asm, n_samples=300, rng=np.random.default_rng(5))
    b = build_relation_graph(asm, n_samples=300, rng=np.random.default_rng(5))
    assert a == b
    index = make_direction_set(asm, n_samples=300, rng=np.random.default_rng(5))
    again = analyze_components(asm, index)
    assert [again[c.id] for c in a.components] == a.components
    pin = again["pin"]
    assert pin.sdof == "fits"
    assert np.allclose(pin.space.extreme_rays, [[0, 2**-0.5, 2**-0.5]])
    idx = pin.space.indices.to_numpy()
    assert np.allclose(index.directions[idx], [[0, 2**-0.5, 2**-0.5]])


def test_requery_from_artifact_directions(samples):
    """mp-plan's path: the stored direction set of an artifact, a modified model, some ids."""
    from maintplan_cli.artifacts.assembly import Assembly
    from maintplan_cli.artifacts.io import read_artifact
    from maintplan_cli.relgraph.sda import directions_of

    asm = read_artifact(samples / "screwed_block" / "assembly.yaml", Assembly).data
    rg = build_relation_graph(asm, n_samples=400, rng=np.random.default_rng(0))
    index = directions_of(rg)
    assert np.array_equal(index.directions, rg.directions.to_numpy()) and index.n_samples == 400
    loose = asm.model_copy(update={"connections": [c for c in asm.connections if "screw" not in c.a]})
    got = analyze_components(loose, rg.directions.to_numpy(), ["block"], n_samples=400)
    assert list(got) == ["block"] and got["block"].sdof == "agpp"
    assert got["block"].neighbours == ["base"]
    idx = got["block"].space.indices.to_numpy()
    assert np.all(index.directions[idx] @ np.array([0, 0, 1.0]) >= -1e-6)
    with pytest.raises(KeyError):
        analyze_components(loose, index, ["nope"])
    with pytest.raises(ValueError, match="n_samples"):
        analyze_components(loose, rg.directions.to_numpy(), ["block"])
