"""Plain-float rank, probes and sdof rule agree with the numpy / relgraph versions."""

from __future__ import annotations

import numpy as np
import pytest

from maintplan_cli.geometry.tol import DEFAULT
from maintplan_cli.mp_plan.cells import AXIS, SCREW, Cell
from maintplan_cli.mp_plan.rank import classify_cells, probe_margin, probe_margin_vector, rank
from maintplan_cli.relgraph import classify as cl


def _unit_rows(a: np.ndarray) -> np.ndarray:
    return a / np.linalg.norm(a, axis=1)[:, None]


def _ray_sets(rng, n: int):
    for _ in range(n):
        k = int(rng.integers(1, 30))
        kind = int(rng.integers(0, 5))
        if kind == 0:
            r = rng.normal(size=(k, 3))
        elif kind == 1:  # a plane
            r = np.zeros((k, 3))
            r[:, :2] = rng.normal(size=(k, 2))
        elif kind == 2:  # one axis, both ways
            r = np.outer(rng.choice([-1.0, 1.0], size=k), rng.normal(size=3))
        elif kind == 3:  # exact lattice rays
            r = rng.integers(-1, 2, size=(k, 3)).astype(float)
            r = r[np.abs(r).sum(axis=1) > 0]
            if len(r) == 0:
                continue
        else:  # spreads around the flatness threshold
            r = np.tile([0.0, 0.0, 1.0], (k, 1))
            r[:, :2] += rng.normal(size=(k, 2)) * 10 ** rng.uniform(-7, -2)
        yield _unit_rows(r)


def test_rank_matches_relgraph_dimension_or_defers():
    rng = np.random.default_rng(0)
    decided = 0
    for r in _ray_sets(rng, 3000):
        got = rank(r.tolist(), cl.FLATNESS)
        if got is not None:
            decided += 1
            assert got == cl.dimension(r)
    assert decided > 2000  # only genuine spreads near 1e-4 rad go to eigvalsh


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_probe_margin_scalar_equals_vector(seed):
    rng = np.random.default_rng(seed)
    axes = np.array([[1.0, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]])
    for _ in range(300):
        h = int(rng.integers(1, 7))
        normals = axes[rng.choice(6, size=h, replace=False)] if rng.random() < 0.5 else _unit_rows(rng.normal(size=(h, 3)))
        rays = _unit_rows(rng.normal(size=(int(rng.integers(0, 8)), 3))).reshape(-1, 3)
        a = probe_margin(normals.tolist(), rays.tolist(), 1e-6)
        b = probe_margin_vector(normals, rays, 1e-6)
        assert a == pytest.approx(b, abs=1e-12)


def _cell(kind, e, o):
    e = np.asarray(e, dtype=float) / np.linalg.norm(e)
    o = np.asarray(o, dtype=float)
    return Cell(kind, e, o, True, 0, tuple(e.tolist()), tuple(o.tolist()))


def test_classify_cells_equals_relgraph_classify():
    rng = np.random.default_rng(4)
    z = [0.0, 0.0, 1.0]
    for _ in range(500):
        conc = [_cell(AXIS, rng.choice([-1.0, 1.0]) * np.array(z if rng.random() < 0.7 else rng.normal(size=3)),
                      [0, 0, 0] if rng.random() < 0.6 else rng.normal(size=3) * 1e-3) for _ in range(rng.integers(0, 3))]
        scr = [_cell(SCREW, rng.choice([-1.0, 1.0]) * np.array(z), [0, 0, 0] if rng.random() < 0.7 else [1e-3, 0, 0])
               for _ in range(rng.integers(0, 3))]
        dim = int(rng.integers(0, 4))
        first = np.array(z) * rng.choice([-1.0, 1.0]) if rng.random() < 0.7 else _unit_rows(rng.normal(size=(1, 3)))[0]
        want = cl.classify(dim, first[None, :], [(c.e, c.o) for c in conc], [(c.e, c.o) for c in scr], True, DEFAULT)
        sdof, held, sign = classify_cells(dim, tuple(first.tolist()), conc, scr, DEFAULT)
        assert sdof == want[0]
        if sdof == "fits":
            assert np.array_equal(first * sign, want[1]) and np.array_equal(held.o, want[2])
        elif sdof == "rot":
            assert np.array_equal(held.e, want[1]) and np.array_equal(held.o, want[2])
