"""The compiled cells: plain-float and numpy paths agree; bitsets match the cell tests."""

from __future__ import annotations

import numpy as np
import pytest

from maintplan_cli.mp_plan.cells import AXIS, HALF, compile_component
from maintplan_cli.mp_plan.query import RelationQuery
from maintplan_cli.relgraph.subspace import axis_mask, halfspaces_mask


def _graphs(sample_graphs):
    from maintplan_cli.relgraph.generator import generate_assembly
    from maintplan_cli.relgraph.sda import build_relation_graph

    out = dict(sample_graphs)
    out["stack"] = build_relation_graph(generate_assembly(40, np.random.default_rng(4)), n_samples=500,
                                        rng=np.random.default_rng(0))
    return out


@pytest.mark.parametrize("name", ["puzzle", "screwed_block", "valve", "stack"])
def test_scalar_and_vector_paths_agree(sample_graphs, name):
    rg = _graphs(sample_graphs)[name]
    q = RelationQuery(rg.assembly, rg.directions.to_numpy(), rg.n_samples)
    for cid in q.comps:
        a = compile_component(q.sides[cid], q.tol, vectorise=False)
        b = compile_component(q.sides[cid], q.tol, vectorise=True)
        assert np.array_equal(a.rays, b.rays), cid
        assert (a.side_cells, a.side_bits, a.side_rays) == (b.side_cells, b.side_bits, b.side_rays), cid
        assert [(c.kind, c.both, c.rays, c.et) for c in a.cells] == [(c.kind, c.both, c.rays, c.et) for c in b.cells]
        assert all(np.array_equal(x.e, y.e) and np.array_equal(x.o, y.o) for x, y in zip(a.cells, b.cells))


def test_ray_bitsets_are_the_cell_tests(sample_graphs):
    rg = sample_graphs["valve"]
    q = RelationQuery(rg.assembly, rg.directions.to_numpy(), rg.n_samples)
    for cid in q.comps:
        c = q.compiled(cid)
        for cell in c.cells:
            if cell.kind == HALF:
                want = halfspaces_mask(c.rays, cell.e[None, :], q.tol)
            elif cell.kind == AXIS:
                want = axis_mask(c.rays, cell.e, cell.both, q.tol)
            else:
                want = np.zeros(len(c.rays), dtype=bool)
            assert np.array_equal(c.ray_bool(cell.rays), want), (cid, cell.kind)
