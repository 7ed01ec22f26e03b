"""VoxelGrid: shape from a box, states and counts by OctoMap's threshold, imports, bad input."""

from __future__ import annotations

import numpy as np
import pytest

from maintplan_cli.errors import InputError
from maintplan_cli.mapping.grid import Sensor, VoxelGrid, logit


def test_empty_grid_covers_the_box_without_an_extra_voxel():
    g = VoxelGrid.empty([-0.6, -0.6, -0.1], [0.6, 0.6, 1.1], 0.01)
    assert g.shape == (120, 120, 120) and g.counts()["unknown"] == 120**3
    g = VoxelGrid.empty([0, 0, 0], [0.305, 0.3, 0.1], 0.1)
    assert g.shape == (4, 3, 1)  # a partial voxel is kept
    assert g.nbytes() == 5 * 12


def test_states_follow_octomap_threshold():
    g = VoxelGrid.empty([0, 0, 0], [0.4, 0.1, 0.1], 0.1)
    g.known[:3] = True
    g.log_odds[0] = np.float32(logit(0.5))  # exactly at the threshold: occupied (OctoMap uses >=)
    g.log_odds[1] = -0.1
    g.log_odds[2] = 0.1
    assert g.states()[:, 0, 0].tolist() == [2, 1, 2, 0]
    assert g.counts() == {"occupied": 2, "free": 1, "unknown": 1}
    assert g.occupied("occupied")[:, 0, 0].tolist() == [True, False, True, True]
    assert g.occupied("free")[:, 0, 0].tolist() == [True, False, True, False]
    with pytest.raises(InputError, match="unknown"):
        g.occupied("maybe")


def test_from_npy_is_fully_known(tmp_path):
    a = np.zeros((3, 4, 5), np.int16)
    a[1, 2, 3] = -4
    np.save(tmp_path / "a.npy", a)
    g = VoxelGrid.from_npy(tmp_path / "a.npy", [1.0, 2.0, 3.0], 0.5)
    assert g.known.all() and g.counts() == {"occupied": 1, "free": 59, "unknown": 0}
    assert g.index_of([[1.0 + 1.2, 2.0 + 1.0, 3.0 + 1.6]]).tolist() == [[2, 2, 3]]
    assert g.bounds[1].tolist() == [2.5, 4.0, 5.5]


@pytest.mark.parametrize("kw, msg", [
    (dict(p_hit=0.4), "p_hit"), (dict(p_miss=0.6), "p_miss"), (dict(clamp_min=0.9, clamp_max=0.8), "clamp_min"),
    (dict(occupied=1.0), "occupied"),
])
def test_bad_sensor_model(kw, msg):
    with pytest.raises(InputError, match=msg):
        Sensor(**kw)


@pytest.mark.parametrize("lo, hi, res, msg", [
    ([0, 0, 0], [1, 1, 1], 0.0, "resolution"), ([0, 0, 0], [1, 1, 1], -1, "resolution"),
    ([0, 0, 0], [1, 0, 1], 0.1, "zero or negative"), ([0, 0, 0], [1e4, 1e4, 1e4], 0.001, "coarsen"),
])
def test_bad_grids(lo, hi, res, msg):
    with pytest.raises(InputError, match=msg):
        VoxelGrid.empty(lo, hi, res)
