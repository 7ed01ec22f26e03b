"""maintplan voxelize through CliRunner: sources, exports, warnings and bad input (exit 1, one line)."""

from __future__ import annotations

import json

import numpy as np
import pytest
import yaml
from typer.testing import CliRunner

from maintplan_cli.artifacts.io import read_artifact
from maintplan_cli.artifacts.voxelmap import VoxelMap
from maintplan_cli.cli.main import app
from maintplan_cli.mapping.clouds import ply_bytes
from maintplan_cli.mapping.formats import read_binvox
from maintplan_cli.mapping.grid import VoxelGrid

runner = CliRunner()


def one_line_error(r, code=1):
    assert r.exit_code == code, (r.exit_code, r.stdout, r.stderr)
    lines = [ln for ln in r.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1 and "Traceback" not in r.stderr and lines[0].startswith("error:"), r.stderr
    return lines[0]


def small_scene(tmp_path, static=None, cameras=None):
    doc = {"kind": "maintplan.scene", "schema_version": 1, "data": {
        "workspace": {"min": [0, 0, 0], "max": [0.4, 0.3, 0.3]}, "resolution": 0.02,
        "static": static if static is not None else [
            {"name": "block", "box": [0.1, 0.1, 0.1], "pose": {"position": [0.2, 0.15, 0.05]}}],
        "cameras": cameras or []}}
    p = tmp_path / "scene.yaml"
    p.write_text(yaml.safe_dump(doc))
    return p


def test_scene_map_with_exports_and_summary(tmp_path):
    scene = small_scene(tmp_path)
    out = tmp_path / "map.json"
    r = runner.invoke(app, ["voxelize", "--scene", str(scene), "-o", str(out), "--export-npy", str(tmp_path / "m.npy"),
                            "--export-binvox", str(tmp_path / "m.binvox"), "--json"])
    assert r.exit_code == 0, r.stderr
    summary = json.loads(r.stdout)
    assert summary["shape"] == [20, 15, 15] and summary["counts"]["occupied"] == 6 * 5 * 5  # x spans 7.5..12.5 voxels
    art = read_artifact(out, VoxelMap)
    assert art.inputs[0].role == "scene" and art.params["seed"] == 0 and "voxelize_s" in art.timing
    occ = VoxelGrid.from_artifact(art).occupied()
    assert np.array_equal(np.load(tmp_path / "m.npy") != 0, occ)
    b, origin, res = read_binvox(tmp_path / "m.binvox")
    assert np.array_equal(b, occ) and res == pytest.approx(0.02)
    # same inputs and seed: byte-identical apart from timing
    out2 = tmp_path / "map2.json"
    runner.invoke(app, ["voxelize", "--scene", str(scene), "-o", str(out2)])
    a, b2 = json.loads(out.read_text()), json.loads(out2.read_text())
    a.pop("timing"), b2.pop("timing")
    assert a == b2


def test_npy_import_and_binvox_import(tmp_path):
    occ = np.zeros((6, 5, 4), np.uint8)
    occ[1:3, 2, :] = 1
    np.save(tmp_path / "g.npy", occ)
    out = tmp_path / "m.json"
    r = runner.invoke(app, ["voxelize", "--npy", str(tmp_path / "g.npy"), "--origin", "0.1,0,-0.2",
                            "--resolution", "0.05", "-o", str(out), "--export-binvox", str(tmp_path / "g.binvox")])
    assert r.exit_code == 0, r.stderr
    g = VoxelGrid.load(out)
    assert g.counts() == {"occupied": 8, "free": 112, "unknown": 0} and g.origin.tolist() == [0.1, 0, -0.2]
    r = runner.invoke(app, ["voxelize", "--binvox", str(tmp_path / "g.binvox"), "-o", str(tmp_path / "b.json")])
    assert r.exit_code == 0, r.stderr
    assert np.array_equal(VoxelGrid.load(tmp_path / "b.json").occupied(), occ != 0)


def test_cloud_fusion_counts_nan_points(tmp_path):
    scene = small_scene(tmp_path, static=[])
    pts = np.array([[0.3, 0.1, -0.15], [np.nan, 0.0, 0.0], [0.35, 0.2, -0.2]])  # sensor frame
    (tmp_path / "c.ply").write_bytes(ply_bytes(pts))
    r = runner.invoke(app, ["voxelize", "--scene", str(scene), "--cad-unknown", "--cloud", str(tmp_path / "c.ply"),
                            "--sensor-pose", "0.01,0.01,0.25,0,0,0,1", "-o", str(tmp_path / "m.json"), "--json"])
    assert r.exit_code == 0, r.stderr
    assert "dropped 1 of 3 points" in r.stderr
    s = json.loads(r.stdout)
    assert s["counts"]["occupied"] == 2 and s["counts"]["free"] > 0 and s["scans"][0]["dropped_nan"] == 1


def test_simulated_camera_sees_the_block(tmp_path):
    cam = {"name": "c", "pose": {"position": [0.2, 0.15, 0.29], "quaternion": [1.0, 0.0, 0.0, 0.0]},
           "fov_deg": 60, "width": 64, "height": 48, "max_range": 1.0}
    scene = small_scene(tmp_path, cameras=[cam])
    r = runner.invoke(app, ["voxelize", "--scene", str(scene), "--cad-unknown", "--simulate-cameras", "--seed", "3",
                            "-o", str(tmp_path / "m.json"), "--json"])
    assert r.exit_code == 0, r.stderr
    s = json.loads(r.stdout)
    assert s["scans"][0]["occupied_updates"] > 0
    g = VoxelGrid.load(tmp_path / "m.json")
    assert g.known[:, :, 6:].any()  # the camera cleared the air above the block
    runner.invoke(app, ["voxelize", "--scene", str(scene), "--cad-unknown", "--simulate-cameras", "--seed", "3",
                        "-o", str(tmp_path / "m2.json")])
    a, b = (json.loads((tmp_path / f).read_text()) for f in ("m.json", "m2.json"))
    a.pop("timing"), b.pop("timing")
    assert a == b  # same seed, same noise, same map


def test_mesh_outside_the_box_is_a_warning(tmp_path):
    scene = small_scene(tmp_path, static=[{"name": "far", "box": [0.1, 0.1, 0.1], "pose": {"position": [5, 5, 5]}},
                                          {"name": "edge", "box": [0.2, 0.1, 0.1], "pose": {"position": [0.4, 0.1, 0.1]}}])
    r = runner.invoke(app, ["voxelize", "--scene", str(scene), "-o", str(tmp_path / "m.json")])
    assert r.exit_code == 0
    assert "far lies outside the workspace" in r.stderr and "edge extends outside" in r.stderr


# an option value or a combination of options that cannot work is a usage error (exit 2), a file exit 1
@pytest.mark.parametrize("args, text, code", [
    (["--box", "0,0,0,1,1,1", "--resolution", "0"], "resolution", 2),
    (["--box", "0,0,0,1,1,1", "--resolution", "-0.1"], "resolution", 2),
    (["--box", "0,0,0,0,1,1", "--resolution", "0.1"], "zero or negative size", 2),
    (["--box", "0,0,0,1,1", "--resolution", "0.1"], "--box", 1),
    ([], "no map to build", 2),
    (["--npy", "missing.npy", "--origin", "0,0,0", "--resolution", "0.1"], "no such file", 1),
    (["--npy", "g.npy"], "--origin", 2),
    (["--box", "0,0,0,1,1,1", "--resolution", "0.1", "--cloud", "c.ply"], "--sensor-pose", 2),
    (["--box", "0,0,0,1,1,1", "--resolution", "0.1", "--cloud", "c.ply", "--sensor-pose", "0,0,0,0,0,0,2"],
     "not a rigid", 2),
    (["--box", "0,0,0,1,1,1", "--resolution", "0.1", "--cloud", "c.ply",
      "--sensor-pose", "2,0,0,0,0,1,0,0,0,0,1,0,0,0,0,1"], "rigid", 1),
    (["--box", "0,0,0,1,1,1", "--resolution", "0.1", "--mesh", "nope.stl"], "not found", 1),
])
def test_bad_input_is_one_line_exit_1_bad_option_exit_2(tmp_path, monkeypatch, args, text, code):
    monkeypatch.chdir(tmp_path)
    np.save(tmp_path / "g.npy", np.zeros((2, 2, 2)))
    (tmp_path / "c.ply").write_bytes(ply_bytes(np.zeros((2, 3))))
    r = runner.invoke(app, ["voxelize", *args, "-o", "m.json"])
    assert text in one_line_error(r, code)
    assert not (tmp_path / "m.json").exists()


def test_empty_scene_map_is_an_error(tmp_path):
    p = tmp_path / "s.yaml"
    p.write_text(yaml.safe_dump({"kind": "maintplan.scene", "schema_version": 1, "data": {
        "workspace": {"min": [0, 0, 0], "max": [0, 1, 1]}, "resolution": 0.1}}))
    r = runner.invoke(app, ["voxelize", "--scene", str(p), "-o", str(tmp_path / "m.json")])
    assert "zero or negative size" in one_line_error(r)


def test_valve_scene_rasterises_the_placed_assembly(tmp_path, samples):
    scene = samples / "valve" / "scene.yaml"
    with_asm, without = tmp_path / "a.json", tmp_path / "b.json"
    assert runner.invoke(app, ["voxelize", "--scene", str(scene), "-o", str(with_asm)]).exit_code == 0
    assert runner.invoke(app, ["voxelize", "--scene", str(scene), "--no-assembly", "-o", str(without)]).exit_code == 0
    a, b = VoxelGrid.load(with_asm), VoxelGrid.load(without)
    extra = a.occupied() & ~b.occupied()
    assert extra.any() and not (b.occupied() & ~a.occupied()).any()
    centres = a.centers(np.argwhere(extra))
    # the valve assembly sits 0.45 m in front of the robot, on the table
    assert np.all(np.abs(centres[:, 0] - 0.45) < 0.1) and centres[:, 2].min() >= 0.0
    roles = {r.role for r in read_artifact(with_asm, VoxelMap).inputs}
    assert {"scene", "mesh"} <= roles  # the component meshes and the model are recorded


def test_import_into_a_scene_grid_is_resampled(tmp_path):
    scene = small_scene(tmp_path, static=[])
    occ = np.zeros((4, 3, 3), np.uint8)
    occ[0, 0, 0] = 1  # one 0.1 m voxel at the corner = 5 x 5 x 5 voxels of 0.02 m
    np.save(tmp_path / "g.npy", occ)
    r = runner.invoke(app, ["voxelize", "--scene", str(scene), "--npy", str(tmp_path / "g.npy"), "--origin", "0,0,0",
                            "--resolution", "0.1", "-o", str(tmp_path / "m.json"), "--json"])
    assert r.exit_code == 0, r.stderr
    c = json.loads(r.stdout)["counts"]
    assert c == {"occupied": 125, "free": 20 * 15 * 15 - 125, "unknown": 0}


def test_mostly_unknown_map_is_written_with_a_warning(tmp_path):
    out = tmp_path / "u.json"
    r = runner.invoke(app, ["voxelize", "--box", "0,0,0,0.3,0.3,0.3", "--resolution", "0.02", "-o", str(out)])
    assert r.exit_code == 0 and out.exists()
    assert "warning: the map is all unknown (3375 of 3375 voxels)" in r.stderr and "--unknown free" in r.stderr
    r = runner.invoke(app, ["voxelize", "--scene", str(small_scene(tmp_path)), "-o", str(out)])
    assert r.exit_code == 0 and "warning" not in r.stderr


def test_missing_octomap_extra_is_refused_before_any_work(tmp_path, monkeypatch):
    import sys

    import maintplan_cli.mapping.run as run_mod

    monkeypatch.setitem(sys.modules, "pyoctomap", None)  # import pyoctomap -> ImportError
    monkeypatch.setattr(run_mod, "build_voxel_map", lambda *a, **k: pytest.fail("built the map first"))
    files = [tmp_path / n for n in ("a.npy", "b.binvox", "c.bt", "map.json")]
    r = runner.invoke(app, ["voxelize", "--scene", str(small_scene(tmp_path)), "-o", str(files[3]),
                            "--export-npy", str(files[0]), "--export-binvox", str(files[1]), "--export-bt", str(files[2])])
    line = one_line_error(r)
    assert "--export-octomap" in line and "maintplan[octomap]" in line
    assert not any(f.exists() for f in files)


def test_failed_export_leaves_no_export_behind(tmp_path):
    (tmp_path / "taken.bt").mkdir()  # the OctoMap export cannot be written: a folder of that name
    pytest.importorskip("pyoctomap")
    files = [tmp_path / n for n in ("a.npy", "b.binvox", "map.json")]
    r = runner.invoke(app, ["voxelize", "--scene", str(small_scene(tmp_path)), "-o", str(files[2]),
                            "--export-npy", str(files[0]), "--export-binvox", str(files[1]),
                            "--export-bt", str(tmp_path / "taken.bt")])
    assert "is a folder" in one_line_error(r)
    assert not any(f.exists() for f in files)


def test_bad_export_suffix_and_output_folders_made(tmp_path):
    r = runner.invoke(app, ["voxelize", "--scene", str(small_scene(tmp_path)), "-o", str(tmp_path / "m.json"),
                            "--export-bt", str(tmp_path / "m.octree")])
    assert "--export-octomap" in one_line_error(r) and ".bt or .ot" in r.stderr
    out = tmp_path / "new" / "sub" / "m.json"  # -o makes missing folders
    r = runner.invoke(app, ["voxelize", "--scene", str(small_scene(tmp_path)), "-o", str(out),
                            "--export-npy", str(tmp_path / "other" / "m.npy")])
    assert r.exit_code == 0, r.stderr
    assert out.exists() and (tmp_path / "other" / "m.npy").exists()
