"""Ray-cast fusion: agrees with a brute-force segment/box reference, OctoMap's rules, bad input."""

from __future__ import annotations

import numpy as np
import pytest

from maintplan_cli.errors import InputError
from maintplan_cli.mapping.fusion import depth_to_points, integrate_depth, integrate_points
from maintplan_cli.mapping.grid import Sensor, VoxelGrid


def crossed(grid: VoxelGrid, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """(nx, ny, nz) bool: voxels whose open interior the segment a-b passes through (slab test)."""
    idx = np.indices(grid.shape).reshape(3, -1).T
    lo = grid.origin + idx * grid.resolution
    hi = lo + grid.resolution
    d = b - a
    with np.errstate(divide="ignore", invalid="ignore"):
        t1 = (lo - a) / d
        t2 = (hi - a) / d
    tmin = np.where(d != 0, np.minimum(t1, t2), np.where((a > lo) & (a < hi), -np.inf, np.inf))
    tmax = np.where(d != 0, np.maximum(t1, t2), np.where((a > lo) & (a < hi), np.inf, -np.inf))
    enter = np.maximum(tmin.max(axis=1), 0.0)
    leave = np.minimum(tmax.min(axis=1), 1.0)
    return (enter < leave).reshape(grid.shape)


def reference_scan(grid: VoxelGrid, points, sensor, max_range=None):
    """Expected log-odds after one scan on a fresh grid, from the set definitions alone."""
    s = grid.sensor
    occ = np.zeros(grid.shape, bool)
    free = np.zeros(grid.shape, bool)
    for p in points:
        dist = np.linalg.norm(p - sensor)
        end = p if max_range is None or dist <= max_range else sensor + (p - sensor) / dist * max_range
        ray = crossed(grid, sensor, end)
        e = grid.index_of(end[None])[0]
        if grid.inside(e[None])[0]:
            ray[tuple(e)] = False  # the end voxel is not cleared by its own ray
            if end is p:
                occ[tuple(e)] = True
        free |= ray
    free &= ~occ
    lo = np.zeros(grid.shape, np.float32)
    lo[free] = s.miss_log
    lo[occ] = s.hit_log
    return lo, occ | free


@pytest.mark.parametrize("seed", range(6))
def test_dda_matches_brute_force_reference(seed):
    rng = np.random.default_rng(seed)
    origin = np.array([-0.31, 0.07, -0.13]) if seed % 2 else np.array([-0.3, 0.1, -0.1])  # off and on lattice
    g = VoxelGrid.empty(origin, origin + [0.4, 0.3, 0.25], 0.025)
    sensor = origin + rng.random(3) * [0.4, 0.3, 0.25]
    if seed == 5:
        sensor = origin - [0.1, 0.05, 0.02]  # outside: rays enter the grid
    pts = origin + rng.random((60, 3)) * [0.5, 0.4, 0.35] - 0.05  # some end outside the grid
    mr = 0.25 if seed in (2, 3) else None
    st = integrate_points(g, pts, sensor, max_range=mr)
    lo, known = reference_scan(g, pts, sensor, mr)
    assert np.array_equal(g.known, known)
    assert np.array_equal(g.log_odds, lo)
    assert st.occupied_updates == int((lo == g.sensor.hit_log).sum())


def test_each_voxel_updated_once_per_scan_and_hits_win():
    g = VoxelGrid.empty([0, 0, 0], [1, 0.1, 0.1], 0.1)
    s = np.array([0.05, 0.05, 0.05])
    pts = np.array([[0.95, 0.05, 0.05], [0.951, 0.052, 0.049], [0.45, 0.05, 0.05]])
    integrate_points(g, pts, s)
    sens = g.sensor
    assert g.log_odds[9, 0, 0] == sens.hit_log  # two hits in one voxel: one update
    assert g.log_odds[4, 0, 0] == sens.hit_log  # hit of ray 3 beats misses of rays 1-2
    assert g.log_odds[2, 0, 0] == sens.miss_log  # three rays pass: one miss
    for _ in range(40):
        integrate_points(g, pts[:1], s)
    assert g.log_odds[9, 0, 0] == sens.max_log and g.log_odds[2, 0, 0] == sens.min_log  # clamped


def test_max_range_rays_clear_only():
    g = VoxelGrid.empty([0, 0, 0], [1, 0.1, 0.1], 0.1)
    integrate_points(g, [[0.95, 0.05, 0.05]], [0.05, 0.05, 0.05], max_range=0.5)
    assert not g.occupied(unknown="free").any()
    assert g.known[:5, 0, 0].all() and not g.known[5:, 0, 0].any()


def test_nan_points_are_dropped_and_counted():
    g = VoxelGrid.empty([0, 0, 0], [1, 1, 1], 0.1)
    pts = np.array([[0.5, 0.5, 0.5], [np.nan, 0, 0], [0.2, np.inf, 0.3], [0.7, 0.2, 0.1]])
    st = integrate_points(g, pts, [0.05, 0.05, 0.05])
    assert st.points == 4 and st.dropped_nan == 2 and st.occupied_updates == 2


def test_bad_sensor_input():
    g = VoxelGrid.empty([0, 0, 0], [1, 1, 1], 0.1)
    with pytest.raises(InputError, match="rigid"):
        integrate_depth(g, np.ones((4, 4)), 60.0, np.diag([2.0, 1, 1, 1]))
    with pytest.raises(InputError, match="sensor origin"):
        integrate_points(g, np.zeros((2, 3)), [0, np.nan, 0])
    with pytest.raises(InputError, match="n, 3"):
        integrate_points(g, np.zeros((2, 2)), [0, 0, 0])


def test_depth_frame_points_lie_on_their_pixels_rays():
    T = np.eye(4)
    T[:3, 3] = [0.1, 0.2, 0.3]
    depth = np.full((6, 8), 2.0)
    depth[0, 0] = np.nan
    depth[1, 1] = 0.0
    pts, missing = depth_to_points(depth, 90.0, T)
    assert missing == 2 and len(pts) == 46
    assert np.allclose(pts[:, 2], 2.3)  # camera looks along world +z with the identity pose
    assert np.abs(pts[:, 0] - 0.1).max() <= 2.0 + 1e-9  # 90 deg: half-width = depth


def test_identical_states_to_octomap():
    pyoctomap = pytest.importorskip("pyoctomap")
    rng = np.random.default_rng(0)
    g = VoxelGrid.empty([-0.5, -0.5, -0.2], [0.5, 0.5, 0.6], 0.02, Sensor())
    sensor = np.array([0.013, -0.021, 0.45])
    d = rng.normal(size=(3000, 3))
    d[:, 2] = -np.abs(d[:, 2]) - 0.3
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    pts = (sensor + d * rng.uniform(0.2, 0.8, (3000, 1))).astype(np.float32).astype(np.float64)
    sensor = sensor.astype(np.float32).astype(np.float64)
    for _ in range(2):
        integrate_points(g, pts, sensor, max_range=0.6)
    tree = pyoctomap.OcTree(0.02)
    for _ in range(2):
        tree.insertPointCloud(pts, sensor, 0.6, True, False)
    k0 = np.round(g.origin / g.resolution).astype(int)
    seen = np.zeros(g.shape, bool)
    for leaf in tree.begin_leafs():
        idx = np.floor(np.asarray(leaf.getCoordinate()) / 0.02).astype(int) - k0
        if np.all(idx >= 0) and np.all(idx < g.shape):
            seen[tuple(idx)] = True
            assert g.log_odds[tuple(idx)] == np.float32(leaf.current_node.getLogOdds())
    assert np.array_equal(seen, g.known)
