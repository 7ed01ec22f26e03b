"""Conservative mesh voxelisation: exact on aligned boxes, a superset of sampled overlap, sheets."""

from __future__ import annotations

import numpy as np
import trimesh

from maintplan_cli.mapping.voxelize_mesh import voxelize_mesh


def test_aligned_box_occupies_exactly_its_voxels():
    m = trimesh.creation.box(extents=[0.05, 0.03, 0.02])
    m.apply_translation([0.125, 0.115, 0.11])  # [0.10, 0.15] x [0.10, 0.13] x [0.10, 0.12]
    occ = voxelize_mesh(m, [0, 0, 0], 0.01, (30, 30, 30))
    ref = np.zeros((30, 30, 30), bool)
    ref[10:15, 10:13, 10:12] = True
    assert np.array_equal(occ, ref)


def test_sphere_is_covered_conservatively():
    s = trimesh.creation.icosphere(subdivisions=3, radius=0.08)
    s.apply_translation([0.151, 0.149, 0.1523])
    shape = (30, 30, 30)
    occ = voxelize_mesh(s, [0, 0, 0], 0.01, shape)
    idx = np.indices(shape).reshape(3, -1).T
    rng = np.random.default_rng(0)
    samples = (idx[:, None, :] + rng.random((len(idx), 16, 3))) * 0.01
    touched = s.contains(samples.reshape(-1, 3)).reshape(len(idx), -1).any(axis=1).reshape(shape)
    assert np.all(occ[touched])  # every voxel the solid reaches is occupied
    centres = (idx + 0.5) * 0.01
    dist = np.abs(trimesh.proximity.signed_distance(s, centres[occ.reshape(-1)]))
    inside = s.contains(centres[occ.reshape(-1)])
    assert np.all(inside | (dist <= 0.5 * np.sqrt(3) * 0.01 + 1e-9))  # and no voxel beyond the surface


def test_open_sheet_on_a_voxel_boundary_blocks_both_sides():
    p = trimesh.Trimesh([[0.0, 0.0, 0.1], [0.2, 0.0, 0.1], [0.2, 0.2, 0.1], [0.0, 0.2, 0.1]], [[0, 1, 2], [0, 2, 3]])
    occ = voxelize_mesh(p, [0, 0, 0], 0.01, (30, 30, 30))
    assert set(np.unique(np.argwhere(occ)[:, 2]).tolist()) == {9, 10}


def test_large_slanted_plate_is_split_and_stays_thin():
    m = trimesh.creation.box(extents=[0.4, 0.4, 0.02])
    m.apply_transform(trimesh.transformations.rotation_matrix(0.5, [1, 1, 0]))
    m.apply_translation([0.3, 0.3, 0.3])
    occ = voxelize_mesh(m, [0, 0, 0], 0.01, (60, 60, 60))
    centres = (np.argwhere(occ) + 0.5) * 0.01
    dist = np.abs(trimesh.proximity.signed_distance(m, centres[::40]))
    inside = m.contains(centres[::40])
    assert occ.sum() > 0.4 * 0.4 * 0.02 / 1e-6  # at least the plate's volume in voxels
    assert np.all(inside | (dist <= 0.5 * np.sqrt(3) * 0.01 + 1e-9))
