"""Exact round trips: binvox, npy, the voxelmap artifact, PLY/PCD clouds."""

from __future__ import annotations

import numpy as np
import pytest

from maintplan_cli.artifacts.io import read_artifact, write_artifact
from maintplan_cli.artifacts.voxelmap import VoxelMap
from maintplan_cli.errors import InputError
from maintplan_cli.mapping.clouds import pcd_bytes, ply_bytes, read_cloud
from maintplan_cli.mapping.formats import binvox_bytes, read_binvox, read_npy_grid, write_npy_grid
from maintplan_cli.mapping.grid import VoxelGrid


@pytest.mark.parametrize("shape", [(1, 1, 1), (7, 3, 5), (64, 33, 17), (300, 2, 2)])
def test_binvox_round_trip_is_exact(tmp_path, shape):
    rng = np.random.default_rng(sum(shape))
    occ = rng.random(shape) < 0.3
    occ[: shape[0] // 2] = True  # long runs (> 255) too
    f = tmp_path / "g.binvox"
    f.write_bytes(binvox_bytes(occ, [-0.25, 0.125, 1.5], 0.01))
    back, origin, res = read_binvox(f)
    assert back.shape == occ.shape and np.array_equal(back, occ)
    assert origin.tolist() == [-0.25, 0.125, 1.5] and res == pytest.approx(0.01, rel=1e-12)


def test_npy_round_trip_is_exact(tmp_path):
    rng = np.random.default_rng(1)
    occ = rng.random((9, 8, 7)) < 0.5
    f = tmp_path / "g.npy"
    f.write_bytes(write_npy_grid(f, occ))
    assert np.array_equal(read_npy_grid(f), occ)
    np.save(tmp_path / "v.npy", np.where(occ, 7.5, 0.0))  # any non-zero value is occupied
    assert np.array_equal(read_npy_grid(tmp_path / "v.npy"), occ)


def test_voxelmap_artifact_round_trip_is_exact(tmp_path):
    rng = np.random.default_rng(2)
    g = VoxelGrid.empty([-0.1, 0, 0], [0.2, 0.3, 0.1], 0.01)
    g.log_odds[:] = rng.normal(size=g.shape).astype(np.float32)
    g.known[:] = rng.random(g.shape) < 0.7
    g.log_odds[~g.known] = 0
    f = tmp_path / "m.json"
    write_artifact(f, g.to_artifact())
    art = read_artifact(f, VoxelMap)
    back = VoxelGrid.from_artifact(art)
    assert np.array_equal(back.log_odds, g.log_odds) and np.array_equal(back.known, g.known)
    assert art.data.log_odds.to_numpy().tobytes() == g.log_odds.tobytes()  # the generic decoder agrees
    assert art.data.counts == g.counts()
    write_artifact(tmp_path / "m2.json", back.to_artifact())
    assert (tmp_path / "m2.json").read_bytes() == f.read_bytes()  # deterministic


def test_clouds_round_trip(tmp_path):
    pts = np.random.default_rng(3).random((50, 3)).astype(np.float32).astype(np.float64)
    (tmp_path / "c.ply").write_bytes(ply_bytes(pts))
    (tmp_path / "c.pcd").write_bytes(pcd_bytes(pts))
    np.save(tmp_path / "c.npy", pts)
    for name in ("c.ply", "c.pcd", "c.npy"):
        assert np.array_equal(read_cloud(tmp_path / name), pts)
    (tmp_path / "a.ply").write_text("ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
                                    "property float z\nproperty uchar red\nend_header\n1 2 3 255\n4 5 nan 0\n")
    a = read_cloud(tmp_path / "a.ply")
    assert a[0].tolist() == [1, 2, 3] and np.isnan(a[1, 2])


@pytest.mark.parametrize("content, msg", [
    (b"hello\nworld\n", "not a binvox"), (b"#binvox 1\ndim 2 2\ndata\n", "dim"),
    (b"#binvox 1\ndim 2 2 2\ntranslate 0 0 0\nscale 1\ndata\n\x01\x07", "holds 7 voxels"),
])
def test_bad_binvox(tmp_path, content, msg):
    f = tmp_path / "b.binvox"
    f.write_bytes(content)
    with pytest.raises(InputError, match=msg):
        read_binvox(f)


def test_bad_npy(tmp_path):
    np.save(tmp_path / "flat.npy", np.zeros((4, 4)))
    with pytest.raises(InputError, match="3-D"):
        read_npy_grid(tmp_path / "flat.npy")
    np.save(tmp_path / "nan.npy", np.full((2, 2, 2), np.nan))
    with pytest.raises(InputError, match="NaN"):
        read_npy_grid(tmp_path / "nan.npy")
    with pytest.raises(InputError, match="no such file"):
        read_npy_grid(tmp_path / "missing.npy")


def test_octomap_bt_round_trip(tmp_path):
    pytest.importorskip("pyoctomap")
    from maintplan_cli.mapping.octomap_io import bt_bytes, read_bt

    rng = np.random.default_rng(4)
    g = VoxelGrid.empty([-0.2, 0.1, 0.0], [0.1, 0.3, 0.2], 0.02)
    g.known[:] = rng.random(g.shape) < 0.6
    g.known[0, 0, 0] = g.known[-1, -1, -1] = True  # span the whole box
    g.log_odds[g.known] = np.where(rng.random(int(g.known.sum())) < 0.3, g.sensor.max_log, g.sensor.min_log)
    (tmp_path / "m.bt").write_bytes(bt_bytes(g))
    back = read_bt(tmp_path / "m.bt")
    assert np.allclose(back.origin, g.origin) and back.shape == g.shape
    assert np.array_equal(back.known, g.known)
    assert np.array_equal(back.occupied(unknown="free"), g.occupied(unknown="free"))


def test_octomap_ot_round_trip_keeps_log_odds(tmp_path):
    pytest.importorskip("pyoctomap")
    from maintplan_cli.mapping.fusion import integrate_points
    from maintplan_cli.mapping.octomap_io import bt_bytes, read_bt

    g = VoxelGrid.empty([-0.3, -0.3, 0.0], [0.3, 0.3, 0.4], 0.02)
    rng = np.random.default_rng(5)
    for _ in range(3):
        integrate_points(g, rng.random((300, 3)) * [0.6, 0.6, 0.2] + [-0.3, -0.3, 0.0], [0.01, 0.02, 0.39])
    g.known[0, 0, 0] = g.known[-1, -1, -1] = True
    (tmp_path / "m.ot").write_bytes(bt_bytes(g, full=True))
    back = read_bt(tmp_path / "m.ot")
    assert back.shape == g.shape and np.array_equal(back.known, g.known)
    assert np.array_equal(back.log_odds, g.log_odds)


def _pcd_binary_compressed(fields: dict[str, np.ndarray], width: int, height: int) -> bytes:
    """A PCL binary_compressed PCD built from the format's definition (independent of the reader):
    the fields column after column, LZF-compressed, after <uint32 compressed, uint32 raw> sizes."""
    import struct

    import lzf

    names, cols = list(fields), [np.ascontiguousarray(a) for a in fields.values()]
    kind = {"f": "F", "i": "I", "u": "U"}
    header = (f"# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS {' '.join(names)}\n"
              f"SIZE {' '.join(str(a.dtype.itemsize) for a in cols)}\nTYPE {' '.join(kind[a.dtype.kind] for a in cols)}\n"
              f"COUNT {' '.join('1' for _ in cols)}\nWIDTH {width}\nHEIGHT {height}\nVIEWPOINT 0 0 0 1 0 0 0\n"
              f"POINTS {width * height}\nDATA binary_compressed\n")
    raw = b"".join(a.tobytes() for a in cols)
    packed = lzf.compress(raw)
    assert packed is not None  # (compressible: NaN rows and constant fields)
    return header.encode("ascii") + struct.pack("<II", len(packed), len(raw)) + packed


def test_pcd_binary_compressed_organised_cloud(tmp_path):
    rng = np.random.default_rng(11)
    w, h = 16, 12
    xyz = rng.random((w * h, 3)).astype(np.float32)
    xyz[rng.random(w * h) < 0.4] = np.nan  # no return
    fields = {"x": xyz[:, 0], "y": xyz[:, 1], "z": xyz[:, 2], "intensity": np.zeros(w * h, np.float32),
              "rgb": np.full(w * h, 0x00FF8000, np.uint32)}
    (tmp_path / "c.pcd").write_bytes(_pcd_binary_compressed(fields, w, h))
    got = read_cloud(tmp_path / "c.pcd")
    assert got.shape == (w * h, 3) and np.array_equal(got, xyz.astype(np.float64), equal_nan=True)


def test_ply_variants_through_trimesh(tmp_path):
    pts = np.random.default_rng(12).random((20, 3))
    be = pts.astype(">f8")
    (tmp_path / "be.ply").write_bytes(b"ply\nformat binary_big_endian 1.0\nelement vertex 20\nproperty double x\n"
                                      b"property double y\nproperty double z\nend_header\n" + be.tobytes())
    assert np.array_equal(read_cloud(tmp_path / "be.ply"), pts)
    import trimesh

    box = trimesh.creation.box()
    (tmp_path / "mesh.ply").write_bytes(box.export(file_type="ply"))  # a mesh: its vertices are the cloud
    assert np.allclose(np.sort(read_cloud(tmp_path / "mesh.ply"), axis=0), np.sort(box.vertices, axis=0))
    (tmp_path / "bad.ply").write_bytes(b"ply\nformat binary_little_endian 1.0\nelement vertex 9\nproperty float x\n"
                                       b"property float y\nproperty float z\nend_header\n\x00\x00")
    with pytest.raises(InputError, match="bad.ply"):
        read_cloud(tmp_path / "bad.ply")
    (tmp_path / "bad.pcd").write_bytes(b"VERSION 0.7\nFIELDS x y z\nDATA ascii\n")
    with pytest.raises(InputError, match="bad.pcd: not a readable PCD"):
        read_cloud(tmp_path / "bad.pcd")
