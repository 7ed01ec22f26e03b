"""OctoMap ``.bt`` / ``.ot`` exports round-trip exactly, and OctoMap itself reads them as we wrote them."""

from __future__ import annotations

import numpy as np
import pytest
from typer.testing import CliRunner

from maintplan_cli.cli.main import app
from maintplan_cli.mapping.grid import VoxelGrid

oc = pytest.importorskip("pyoctomap", reason="the octomap extra is not installed (pip install 'maintplan[octomap]')")
runner = CliRunner()


def blocky_occupancy(shape, rng):
    """Occupancy with solid blocks (pruned into big octree nodes) and scattered single voxels."""
    occ = rng.random(shape) < 0.05
    for _ in range(6):
        lo = rng.integers(0, np.asarray(shape) - 8)
        hi = lo + rng.integers(4, 24, 3)
        occ[lo[0]:hi[0], lo[1]:hi[1], lo[2]:hi[2]] = True
    return occ


@pytest.mark.parametrize("suffix", [".bt", ".ot"])
def test_npy_to_octomap_to_voxelmap_is_identical(tmp_path, suffix):
    # the valve scene's box: corners at 0.8 / 0.85 m, where float32 leaf coordinates are off
    # the 1 cm lattice by more than 1e-6 voxel (a floor/ceil reader grew a voxel per axis)
    rng = np.random.default_rng(7)
    occ = blocky_occupancy((110, 100, 90), rng)
    np.save(tmp_path / "occ.npy", occ.astype(np.uint8))
    a, b = tmp_path / "a.json", tmp_path / "b.json"
    tree = tmp_path / f"m{suffix}"
    r = runner.invoke(app, ["voxelize", "--npy", str(tmp_path / "occ.npy"), "--origin", "-0.3,-0.5,-0.05",
                            "--resolution", "0.01", "-o", str(a), "--export-bt", str(tree)])
    assert r.exit_code == 0, r.stderr
    r = runner.invoke(app, ["voxelize", "--bt", str(tree), "-o", str(b)])
    assert r.exit_code == 0, r.stderr
    ga, gb = VoxelGrid.load(a), VoxelGrid.load(b)
    assert gb.shape == ga.shape == occ.shape
    assert np.allclose(gb.origin, ga.origin, atol=1e-12) and gb.resolution == pytest.approx(ga.resolution)
    assert np.array_equal(gb.known, ga.known) and np.array_equal(gb.occupied(), occ)
    assert np.array_equal(gb.log_odds, ga.log_odds)  # bit for bit (clamp bounds, float32)
    assert gb.counts() == ga.counts() == {"occupied": int(occ.sum()), "free": int((~occ).sum()), "unknown": 0}


def test_bt_export_as_octomap_reads_it(tmp_path):
    """Independent of our reader: OctoMap's own search() at every voxel centre."""
    from maintplan_cli.mapping.octomap_io import bt_bytes

    rng = np.random.default_rng(8)
    g = VoxelGrid.empty([-0.32, 0.16, -0.08], [0.16, 0.48, 0.24], 0.02)
    g.known[:] = rng.random(g.shape) < 0.7
    g.known[8:20, 4:12, 2:14] = True  # a solid known block: pruned nodes
    g.log_odds[g.known] = np.where(rng.random(int(g.known.sum())) < 0.3, g.sensor.max_log, g.sensor.min_log)
    (tmp_path / "m.bt").write_bytes(bt_bytes(g))
    tree = oc.OcTree(0.1)
    assert tree.readBinary(str(tmp_path / "m.bt"))
    assert tree.getResolution() == pytest.approx(0.02)
    idx = np.argwhere(np.ones(g.shape, bool))
    states = np.zeros(len(idx), np.uint8)
    for n, c in enumerate(g.centers(idx)):
        node = tree.search(c)
        if node is not None:
            states[n] = 2 if tree.isNodeOccupied(node) else 1
    assert np.array_equal(states.reshape(g.shape), g.states())


def test_ot_keeps_fused_log_odds_and_the_maps_sensor(tmp_path):
    from maintplan_cli.mapping.fusion import integrate_points
    from maintplan_cli.mapping.grid import Sensor
    from maintplan_cli.mapping.octomap_io import bt_bytes, read_bt

    s = Sensor(p_hit=0.8, p_miss=0.3, clamp_min=0.05, clamp_max=0.99)  # not OctoMap's defaults
    g = VoxelGrid.empty([-0.3, -0.3, 0.0], [0.3, 0.3, 0.4], 0.02, s)
    rng = np.random.default_rng(5)
    for _ in range(6):
        integrate_points(g, rng.random((400, 3)) * [0.6, 0.6, 0.2] + [-0.3, -0.3, 0.0], [0.01, 0.02, 0.39])
    assert g.log_odds.max() > Sensor().max_log  # beyond the default clamp: an exporter clamping by it loses it
    g.known[0, 0, 0] = g.known[-1, -1, -1] = True
    (tmp_path / "m.ot").write_bytes(bt_bytes(g, full=True))
    back = read_bt(tmp_path / "m.ot", s)
    assert back.shape == g.shape and np.array_equal(back.known, g.known)
    assert np.array_equal(back.log_odds, g.log_odds)
