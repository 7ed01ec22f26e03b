"""The sample scenes: scenario 1 equals the reference bin grid; scenario 2 needs the fine lattice."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from scipy import ndimage

from maintplan_cli.artifacts.io import read_artifact
from maintplan_cli.artifacts.scene import Scene
from maintplan_cli.mapping.scene_map import build_scene_map

RADIUS = 0.03  # the scenes' sphere robot


@pytest.fixture(scope="module")
def maps(samples_dir=None):
    from tests.conftest import SAMPLES

    out = {}
    for name in ("scenario1_bin", "scenario2_occupied"):
        path = SAMPLES / "scenes" / f"{name}.yaml"
        grid, rep = build_scene_map(read_artifact(path, Scene), path)
        assert not rep.warnings
        out[name] = (grid, read_artifact(path, Scene).data)
    return out


def test_scenario1_is_the_reference_bin(maps, shared_data):
    grid, _ = maps["scenario1_bin"]
    ref = np.load(shared_data / "scenes" / "bin_1cm.npy") != 0
    assert np.array_equal(grid.occupied(), ref)


_EDT = {}


def _valid(grid, pts):
    """The reference validity rule: inside and edt - 0.5 res > radius."""
    if id(grid) not in _EDT:
        _EDT[id(grid)] = ndimage.distance_transform_edt(~grid.occupied()) * grid.resolution
    edt = _EDT[id(grid)]
    idx = grid.index_of(pts)
    ok = grid.inside(idx)
    out = np.zeros(len(pts), bool)
    i = idx[ok]
    out[ok] = edt[i[:, 0], i[:, 1], i[:, 2]] - 0.5 * grid.resolution > RADIUS
    return out


def _crosses(grid, anchor, step, neighbours, x_from=0.0, x_to=0.3):
    """Whether the lattice ``anchor + step * Z^3`` (valid nodes, edges sampled every res / 2)
    connects a node with x < x_from to one with x > x_to (either side of the slab, x in [0.05, 0.25])."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    lo, hi = grid.bounds
    n_lo = np.ceil((lo - anchor) / step - 1e-9).astype(int)
    n_hi = np.floor((hi - anchor) / step - 1e-9).astype(int)
    axes = [np.arange(a, b + 1) for a, b in zip(n_lo, n_hi)]
    ijk = np.stack(np.meshgrid(*axes, indexing="ij"), -1).reshape(-1, 3)
    pts = anchor + ijk * step
    node_ok = _valid(grid, pts)
    dims = np.array([len(a) for a in axes])
    flat = np.ravel_multi_index((ijk - n_lo).T, dims)
    m = max(2, int(np.ceil(step * np.sqrt(3) / (0.5 * grid.resolution))))
    t = np.linspace(0, 1, m + 1)[1:-1]
    edges = []
    for d in neighbours:
        q = ijk - n_lo + d
        inside = np.all((q >= 0) & (q < dims), axis=1)
        a = np.flatnonzero(inside & node_ok)
        b = np.ravel_multi_index(q[a].T, dims)
        b_node = np.searchsorted(flat, b)
        keep = node_ok[b_node]
        a, b_node = a[keep], b_node[keep]
        mid = pts[a][:, None, :] + t[None, :, None] * (pts[b_node] - pts[a])[:, None, :]
        ok = _valid(grid, mid.reshape(-1, 3)).reshape(len(a), -1).all(axis=1)
        edges.append(np.stack([a[ok], b_node[ok]], 1))
    e = np.concatenate(edges)
    g = coo_matrix((np.ones(len(e)), (e[:, 0], e[:, 1])), shape=(len(pts), len(pts)))
    _, lab = connected_components(g, directed=False)
    left = set(lab[node_ok & (pts[:, 0] < x_from)].tolist())
    right = set(lab[node_ok & (pts[:, 0] > x_to)].tolist())
    return bool(left & right)


N26 = [np.array(d) for d in itertools.product((-1, 0, 1), repeat=3) if any(d)]
N6 = [np.array(d) for d in ((1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1))]


def test_scenario2_blocks_the_coarse_lattice_but_not_the_fine(maps):
    grid, scene = maps["scenario2_occupied"]
    start = np.array(scene.queries[0].start)
    # s_max = 0.16 (the division's root step): no lattice gets across the slab, even
    # 26-connected, anchored at the start, the workspace corner or the world origin
    for anchor in (start, np.array([-0.6, -0.6, -0.1]), np.zeros(3)):
        assert not _crosses(grid, anchor, 0.16, N26)
    # a lattice of the finest ASD step (0.02) from the start passes through a tunnel:
    # 4 steps in y, 4 down in z, 45 along x through the slab, back up and over
    moves = [(0, 1, 0)] * 4 + [(0, 0, -1)] * 4 + [(1, 0, 0)] * 45 + [(0, 0, 1)] * 4 + [(0, -1, 0)] * 4
    nodes = start + np.cumsum([(0, 0, 0)] + moves, axis=0) * 0.02
    assert np.allclose(nodes[-1], scene.queries[0].goal)
    t = np.linspace(0, 1, 9)
    path = (nodes[:-1, None, :] + t[None, :, None] * np.diff(nodes, axis=0)[:, None, :]).reshape(-1, 3)
    assert _valid(grid, path).all()
    assert _crosses(grid, start, 0.08, N6)  # depth 1 of the division already fits


def test_scenario2_division_keeps_free_space_coarse(maps):
    """The slab sits in one second-level cell of the division, so the ASD leaves the free space
    before it at the first level's step (0.08 m) and refines only around the slab; centred on
    x = 0 it had cut every octant and no region kept a step above 0.04 m."""
    from maintplan_cli.asd.division import default_rho_limit, default_s_max, divide_octree

    grid, scene = maps["scenario2_occupied"]
    occ = grid.occupied()
    s_max = default_s_max(occ.shape, grid.resolution)
    leaves = divide_octree(occ, grid.origin, grid.resolution, s_max=s_max,
                           rho_limit=default_rho_limit(float(occ.mean())), max_depth=3)
    start, goal = (np.array(q) for q in (scene.queries[0].start, scene.queries[0].goal))
    assert np.isclose(leaves.step_at(start[None])[0], 0.08)
    assert leaves.step_at(np.array([[0.15, 0.0, 0.5]]))[0] == pytest.approx(0.02)  # in the slab
    assert leaves.step_at(goal[None])[0] == pytest.approx(0.04)
