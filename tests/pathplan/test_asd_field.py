"""The planners read ASD's stepsize field: an asdmap's, or asd's own division of a plain voxel map."""

from __future__ import annotations

import numpy as np

from maintplan_cli.artifacts.io import write_artifact
from maintplan_cli.asd.request import AsdRequest
from maintplan_cli.asd.run import run_asd
from maintplan_cli.mapping.grid import VoxelGrid
from maintplan_cli.pathplan.world import load_map


def test_a_voxel_map_is_divided_as_the_asd_stage_would_and_says_so(tmp_path):
    rng = np.random.default_rng(11)
    occ = np.zeros((24, 20, 16), bool)
    occ[8:12, :, :6] = True
    occ[rng.integers(0, 24, 30), rng.integers(0, 20, 30), rng.integers(0, 16, 30)] = True
    vm = tmp_path / "voxelmap.json"
    write_artifact(vm, VoxelGrid.from_occupancy(occ, [0.0, 0.0, 0.0], 0.02).to_artifact(inputs=[], params={}))
    direct = load_map(vm)
    assert "divided by asd with the stage's defaults" in direct.note
    run_asd(AsdRequest(voxelmap=vm, output=tmp_path / "asdmap.json"))
    staged = load_map(tmp_path / "asdmap.json")
    assert staged.note == ""
    assert np.array_equal(direct.step, staged.step) and direct.s_max == staged.s_max
    # the field is the leaves' steps, voxel by voxel, and the --step variants are ASD's
    leaves = staged.leaves
    for lo, hi, s in zip(leaves.index_min, leaves.index_max, leaves.step):
        assert np.all(staged.step[lo[0]:hi[0], lo[1]:hi[1], lo[2]:hi[2]] == np.float32(s))
    assert np.all(staged.with_step("max").step == np.float32(staged.s_max))
    assert staged.with_step("min").fixed_step == leaves.s_min and staged.with_step(0.05).fixed_step == 0.05
