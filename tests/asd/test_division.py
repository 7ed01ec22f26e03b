"""Algorithm 2 against a naive recursive reference; tiling; stepsize lookup; bad parameters."""

from __future__ import annotations

import numpy as np
import pytest

from maintplan_cli.asd.division import divide_grid, divide_octree
from maintplan_cli.asd.lookup import ASDResult, to_asdmap_data
from maintplan_cli.asd.pyramid import axis_boundaries, reachable_depth
from maintplan_cli.errors import InputError
from maintplan_cli.mapping.grid import VoxelGrid


def naive(occ: np.ndarray, rho_limit: float, max_depth: int):
    """Algorithm 2 written out recursively, counting voxels directly (the issue's rule)."""
    out = []

    def rec(lo, hi, d):
        sub = occ[lo[0]:hi[0], lo[1]:hi[1], lo[2]:hi[2]]
        rho = sub.sum() / sub.size
        if rho > rho_limit and d < max_depth and all(h - lo_ >= 2 for lo_, h in zip(lo, hi)):
            mid = [lo_ + (h - lo_) // 2 for lo_, h in zip(lo, hi)]
            for bx in (0, 1):
                for by in (0, 1):
                    for bz in (0, 1):
                        b = (bx, by, bz)
                        rec([mid[a] if b[a] else lo[a] for a in range(3)],
                            [hi[a] if b[a] else mid[a] for a in range(3)], d + 1)
        else:
            out.append((tuple(lo), tuple(hi), d, float(rho)))

    rec([0, 0, 0], list(occ.shape), 0)
    return out


def leaves_of(r: ASDResult):
    return [(tuple(a), tuple(b), int(d), float(o))
            for a, b, d, o in zip(r.index_min.tolist(), r.index_max.tolist(), r.depth, r.occupancy)]


@pytest.mark.parametrize("seed", range(60))
def test_matches_naive_reference_on_random_maps(seed):
    rng = np.random.default_rng(seed)
    shape = tuple(int(v) for v in rng.integers(1, 24, 3))
    occ = rng.random(shape) < rng.random() * 0.4
    if seed % 3 == 0:  # clustered obstacles, so some cells stay coarse
        occ[:] = False
        c = rng.integers(0, shape)
        occ[c[0]:c[0] + 4, c[1]:c[1] + 3, :] = True
    rho_limit = float(rng.choice([0.0, 0.01, rng.random() * 0.3, 1.0]))
    depth = int(rng.integers(0, 7))
    r = divide_octree(occ, [0.1, -0.2, 0.0], 0.05, s_max=0.4, rho_limit=rho_limit, max_depth=depth)
    assert leaves_of(r) == naive(occ, rho_limit, depth)  # same leaves, rho, depth, depth-first order
    assert np.allclose(r.step, 0.4 * 0.5 ** r.depth)
    assert r.rho_global == pytest.approx(occ.mean())


@pytest.mark.parametrize("seed", range(20))
def test_leaves_tile_the_map_exactly(seed):
    rng = np.random.default_rng(100 + seed)
    shape = tuple(int(v) for v in rng.integers(1, 30, 3))
    occ = rng.random(shape) < 0.2
    r = divide_octree(occ, [0, 0, 0], 0.01, s_max=0.16, rho_limit=0.1, max_depth=int(rng.integers(0, 6)))
    cover = np.zeros(shape, dtype=np.int32)
    for a, b in zip(r.index_min, r.index_max):
        cover[a[0]:b[0], a[1]:b[1], a[2]:b[2]] += 1
    assert np.all(cover == 1)
    assert np.all(r.index_max > r.index_min)
    vox = np.prod(r.index_max - r.index_min, axis=1)
    assert vox.sum() == occ.size


def test_step_at_agrees_with_a_scan_of_the_leaves():
    rng = np.random.default_rng(7)
    occ = np.zeros((40, 30, 20), bool)
    occ[5:9, 3:20, 0:6] = True
    occ[rng.integers(0, 40, 50), rng.integers(0, 30, 50), rng.integers(0, 20, 50)] = True
    origin, res = np.array([-0.2, 0.1, 0.0]), 0.02
    r = divide_octree(occ, origin, res, s_max=0.32, rho_limit=0.02, max_depth=4)
    pts = origin + rng.random((2000, 3)) * (np.array(occ.shape) * res) * 1.2 - 0.05
    got = r.step_at(pts)
    leaf = r.leaf_at(pts)
    lo, hi = r.leaf_min, r.leaf_max
    for p, s, lf in zip(pts, got, leaf):
        idx = np.floor((p - origin) / res)
        inside = np.all((idx >= 0) & (idx < occ.shape))
        if not inside:  # beyond the map: the step of the nearest voxel of the map (the planners' rule)
            assert lf == -1
            idx = np.clip(idx, 0, np.array(occ.shape) - 1)
            box = np.flatnonzero(np.all((r.index_min <= idx) & (idx < r.index_max), axis=1))
            assert len(box) == 1 and s == r.step[box[0]]
            continue
        box = np.flatnonzero(np.all((r.index_min <= idx) & (idx < r.index_max), axis=1))
        assert len(box) == 1 and box[0] == lf and s == r.step[lf]
        assert np.all(lo[lf] <= p + 1e-12) and np.all(p < hi[lf] + 1e-12)
    grid = r.step_grid()  # the field planners read: every voxel's leaf step
    idx = np.clip(np.floor((pts - origin) / res).astype(int), 0, np.array(occ.shape) - 1)
    assert np.array_equal(grid[idx[:, 0], idx[:, 1], idx[:, 2]], got.astype(np.float32))
    assert np.all(r.step_variant("min") == np.float32(r.s_min)) and r.fixed_step("0.05") == 0.05


def test_artifact_round_trip_keeps_the_lookup():
    from maintplan_cli.artifacts.asdmap import ASDMap

    rng = np.random.default_rng(3)
    occ = rng.random((33, 17, 25)) < 0.1
    r = divide_octree(occ, [0, 0, 0], 0.01, s_max=0.08, rho_limit=0.05, max_depth=3)
    art = ASDMap.model_validate(ASDMap(data=to_asdmap_data(r, "map.json")).model_dump(mode="json"))
    r2 = ASDResult.from_artifact(art)
    pts = rng.random((500, 3)) * [0.33, 0.17, 0.25]
    assert np.array_equal(r.step_at(pts), r2.step_at(pts))
    assert leaves_of(r) == leaves_of(r2)
    assert art.data.leaves_per_depth == np.bincount(r.depth).tolist()


def test_from_leaves_rejects_gaps_and_overlaps():
    kw = dict(origin=[0, 0, 0], resolution=1.0, shape=(2, 2, 2), depth=[0, 0], occupancy=[0, 0], s_max=1,
              rho_limit=0.5, max_depth=1, rho_global=0.0)
    with pytest.raises(InputError, match="tile"):
        ASDResult.from_leaves(index_min=[[0, 0, 0], [0, 0, 0]], index_max=[[2, 2, 2], [1, 1, 1]], **kw)
    with pytest.raises(InputError, match="tile"):
        ASDResult.from_leaves(index_min=[[0, 0, 0], [1, 0, 0]], index_max=[[1, 2, 2], [2, 2, 1]], **kw)


def test_partitions_and_reachable_depth():
    b = axis_boundaries(5, 3)
    assert b[1].tolist() == [0, 2, 5] and b[2].tolist() == [0, 1, 2, 3, 5]
    assert b[3].tolist() == [0, 0, 1, 1, 2, 2, 3, 4, 5]
    assert reachable_depth((1, 50, 50), 3) == 0
    assert reachable_depth((4, 64, 64), 9) == 2
    assert reachable_depth((120, 120, 120), 9) == 7


def test_unknown_counts_as_configured_and_defaults_suit_the_map():
    g = VoxelGrid.empty([0, 0, 0], [0.32, 0.32, 0.32], 0.01)
    g.set_free(np.ones(g.shape, bool))
    g.known[:8, :8, :8] = False
    g.log_odds[:8, :8, :8] = 0
    occ_r = divide_grid(g, unknown="occupied")
    free_r = divide_grid(g, unknown="free")
    assert occ_r.rho_global == pytest.approx(8**3 / 32**3)
    assert free_r.rho_global == 0.0 and free_r.n_leaves == 1
    assert occ_r.n_leaves > 1 and occ_r.depth.max() == 3
    assert occ_r.s_max == pytest.approx(0.16) and occ_r.s_min == pytest.approx(0.02)


@pytest.mark.parametrize("kw, msg", [
    (dict(s_max=0.0), "s-max"), (dict(s_max=-1.0), "s-max"), (dict(s_max=float("nan")), "s-max"),
    (dict(rho_limit=-0.1), "rho-limit"), (dict(rho_limit=1.5), "rho-limit"), (dict(max_depth=-1), "max-depth"),
])
def test_bad_parameters(kw, msg):
    args = dict(s_max=0.1, rho_limit=0.1, max_depth=3) | kw
    with pytest.raises(InputError, match=msg):
        divide_octree(np.zeros((4, 4, 4), bool), [0, 0, 0], 0.01, **args)


def test_empty_map_is_an_input_error():
    with pytest.raises(InputError, match="empty"):
        divide_octree(np.zeros((0, 4, 4), bool), [0, 0, 0], 0.01, s_max=0.1, rho_limit=0.1)


@pytest.mark.parametrize("unknown", ["occupied", "free"])
def test_divide_grid_counts_log_odds_like_the_boolean_map(unknown):
    rng = np.random.default_rng(11)
    g = VoxelGrid.empty([0, 0, 0], [0.37, 0.21, 0.3], 0.01)
    g.log_odds[:] = rng.normal(-0.5, 1.0, g.shape).astype(np.float32)
    g.known[:] = rng.random(g.shape) < 0.8
    g.log_odds[~g.known] = 0
    a = divide_grid(g, s_max=0.16, rho_limit=0.3, max_depth=4, unknown=unknown)
    b = divide_octree(g.occupied(unknown), g.origin, g.resolution, s_max=0.16, rho_limit=0.3, max_depth=4)
    assert leaves_of(a) == leaves_of(b) and a.rho_global == b.rho_global
