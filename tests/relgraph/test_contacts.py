"""Contacts from meshes, the verify sweep and the synthetic generator."""

from __future__ import annotations

import numpy as np
import pytest

from maintplan_cli.relgraph.contacts import broad_phase, extract_assembly
from maintplan_cli.relgraph.generator import connection_ratio, generate_assembly, generate_assembly_meshes
from maintplan_cli.relgraph.io import load_mesh_folder, load_model
from maintplan_cli.relgraph.sda import build_relation_graph
from maintplan_cli.relgraph.verify import verify_relation_graph

from .test_samples import GOLDEN


def _sdof(asm, n=1000):
    rg = build_relation_graph(asm, n_samples=n, rng=np.random.default_rng(0))
    return {c.id: c.sdof for c in rg.components}, rg


def test_broad_phase_pairs():
    b = np.array([[[0, 0, 0], [1, 1, 1]], [[1, 0, 0], [2, 1, 1]], [[3, 3, 3], [4, 4, 4]], [[0.5, 0.5, 1], [1, 1, 2]]])
    assert broad_phase(b, 1e-6) == [(0, 1), (0, 3), (1, 3)]


@pytest.mark.parametrize("name", ["valve", "screwed_block", "block"])
def test_mesh_folder_reproduces_sample_models(samples, name):
    loaded = load_mesh_folder(rng=np.random.default_rng(0), folder=samples / name)
    got, _ = _sdof(loaded.assembly)
    assert got == GOLDEN[name]
    model = load_model(samples / name / "assembly.yaml").assembly
    pairs = {frozenset((c.a, c.b)) for c in loaded.assembly.connections}
    assert pairs == {frozenset((c.a, c.b)) for c in model.connections}


@pytest.mark.parametrize("name", sorted(GOLDEN))
def test_verify_agrees_on_samples(samples, name):
    loaded = load_model(samples / name / "assembly.yaml")
    _, rg = _sdof(loaded.assembly, 500)
    res = verify_relation_graph(rg, loaded.meshes)
    assert [v.id for v in res] == [c.id for c in loaded.assembly.components]
    assert all(v.passed for v in res), [v for v in res if not v.passed]


def test_verify_catches_a_missing_contact(samples):
    """Drop the block's ceiling: the model then allows +z, which the sweep finds blocked."""
    loaded = load_model(samples / "block" / "assembly.yaml")
    con = loaded.assembly.connections[0]
    feats = [f for f in con.features if f.axis != [0.0, 0.0, -1.0]]
    asm = loaded.assembly.model_copy(update={"connections": [con.model_copy(update={"features": feats})]})
    _, rg = _sdof(asm, 500)
    res = {v.id: v for v in verify_relation_graph(rg, loaded.meshes)}
    assert not res["block"].passed and res["block"].allowed_colliding > 0
    assert "+z" not in res["block"].free_axes


def test_peg_in_hole(shared_data):
    loaded = load_mesh_folder(rng=np.random.default_rng(0), folder=shared_data / "assemblies" / "factory_round_peg_hole_8mm", unit="m")
    got, rg = _sdof(loaded.assembly)
    assert got == {"hole": "fits", "peg": "fits"}
    f = loaded.assembly.connections[0].features
    assert [x.ssr for x in f] == ["concentric"] and f[0].axis == [0.0, 0.0, 1.0]
    assert abs(f[0].radius - 0.003994) < 5e-5  # Ø7.988 mm peg
    assert all(v.passed for v in verify_relation_graph(rg, loaded.meshes))


def test_nut_on_bolt_is_screwed(shared_data):
    loaded = load_mesh_folder(rng=np.random.default_rng(0), folder=shared_data / "assemblies" / "factory_nut_bolt_m16", unit="m")
    got, _ = _sdof(loaded.assembly)
    assert got == {"bolt": "rot", "nut": "rot"}
    assert "screwed" in [f.ssr for f in loaded.assembly.connections[0].features]


def test_generator_counts_and_seed():
    a = generate_assembly(1000, np.random.default_rng(0))
    assert len(a.components) == 1000 and 2.9 <= connection_ratio(a) <= 3.4
    assert a == generate_assembly(1000, np.random.default_rng(0))
    assert a != generate_assembly(1000, np.random.default_rng(1))
    for n in (1, 2, 7, 64):
        assert len(generate_assembly(n, np.random.default_rng(n)).components) == n


def test_generator_meshes_agree_with_model():
    model, meshes = generate_assembly_meshes(15, np.random.default_rng(3))
    assert sorted(meshes) == sorted(c.id for c in model.components)
    derived = extract_assembly(meshes, rng=np.random.default_rng(0))
    assert _sdof(derived)[0] == _sdof(model)[0]
