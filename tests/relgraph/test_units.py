"""Units stated and checked: from the file, assembly.json, --unit or a guess with its
reason; implausible sizes warn or stop; lengths in metres; nothing skipped silently."""

from __future__ import annotations

import json
import shutil
import struct

import pytest
import trimesh
from typer.testing import CliRunner

from maintplan_cli.cli.main import app
from maintplan_cli.geometry.units import check_sizes, folder_unit, gltf_unit, resolve_unit, step_unit

runner = CliRunner()


def _relgraph(*args):
    return runner.invoke(app, ["relgraph", *map(str, args)])


def _mm_folder(tmp_path, size=25.0):
    folder = tmp_path / "mm_parts"
    folder.mkdir()
    trimesh.creation.box(bounds=[[0, 0, 0], [size, size, 10]]).export(folder / "plate.stl")
    trimesh.creation.box(bounds=[[0, 0, 10], [10, 10, 20]]).export(folder / "cube.stl")
    return folder


def test_shared_folder_unit_from_assembly_json(shared_data, tmp_path):
    folder = shared_data / "assemblies" / "asap_beam"
    assert folder_unit(folder)[0] == "cm"
    out = tmp_path / "rg.json"
    res = _relgraph(folder, "-o", out, "-n", "500", "--json")
    assert res.exit_code == 0, res.output
    assert "read as" not in res.stderr  # not a guess
    doc = json.loads(out.read_text())
    assert doc["params"]["unit"] == "cm" and doc["params"]["unit_to_m"] == 0.01
    assert "assembly.json unit_to_mm 10" in doc["params"]["unit_source"]
    # a stated --unit that contradicts the folder's assembly.json is an error, not a choice
    res = _relgraph(folder, "-o", tmp_path / "rg2.json", "--unit", "mm")
    assert res.exit_code == 1 and "--unit mm contradicts" in res.stderr and "assembly.json" in res.stderr
    assert not (tmp_path / "rg2.json").exists()


def test_guess_is_printed_with_its_reason(tmp_path):
    folder = _mm_folder(tmp_path)
    res = _relgraph(folder, "-o", tmp_path / "rg.json", "-n", "300", "--json")
    assert res.exit_code == 0, res.output
    assert "largest part spans 25 units, read as mm" in res.stderr and "--unit" in res.stderr


def test_wrong_unit_makes_kilometre_parts_exit_1(tmp_path):
    folder = _mm_folder(tmp_path, size=160.0)
    out = tmp_path / "rg.json"
    res = _relgraph(folder, "-o", out, "--unit", "m")
    assert res.exit_code == 1
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and "plate" in lines[0] and "160 m" in lines[0] and "--unit" in lines[0]
    assert not out.exists()
    # 6 m parts are possible but unlikely: a warning, the run goes on
    (tmp_path / "b").mkdir()
    res = _relgraph(_mm_folder(tmp_path / "b", size=6000.0), "-o", out, "--unit", "mm", "-n", "300")
    assert res.exit_code == 0 and "plate is 6 m long" in res.stderr


def test_clearance_is_in_metres(shared_data, tmp_path):
    gears = shared_data / "assemblies" / "industreal_gears"
    out = tmp_path / "rg.json"
    res = _relgraph(gears, "-o", out, "-n", "500", "--clearance", "0.0006", "--json", "-q")
    assert res.exit_code == 0, res.output
    assert json.loads(res.stdout)["components"]["gear_small"] == "fits"
    assert json.loads(out.read_text())["params"]["radial_clearance_m"] == 0.0006
    res = _relgraph(gears, "-o", out, "--clearance", "0.6")
    assert res.exit_code == 2 and "metres" in res.stderr


def test_unit_option_names(tmp_path):
    res = _relgraph(_mm_folder(tmp_path), "-o", tmp_path / "rg.json", "--unit", "0.001")
    assert res.exit_code == 2 and "not a factor" in res.stderr
    res = runner.invoke(app, ["voxelize", "-o", str(tmp_path / "v.json"), "--box", "0,0,0,1,1,1",
                              "--resolution", "0.1", "--mesh", str(tmp_path / "mm_parts" / "plate.stl"),
                              "--unit", "0.001"])
    assert res.exit_code == 2 and "--unit" in res.stderr


def test_voxelize_mesh_unit(tmp_path):
    folder = _mm_folder(tmp_path, size=250.0)
    out = tmp_path / "v.json"
    base = ["voxelize", "-o", str(out), "--box", "-0.1,-0.1,-0.1,0.4,0.4,0.2", "--resolution", "0.05",
            "--mesh", str(folder / "plate.stl"), "--json", "-q"]
    res = runner.invoke(app, [*base, "--unit", "mm"])
    assert res.exit_code == 0, res.output
    occupied_mm = json.loads(res.stdout)["counts"]["occupied"]
    assert occupied_mm > 0
    res = runner.invoke(app, base)  # no unit: the guess (mm) and its warning
    assert res.exit_code == 0 and json.loads(res.stdout)["counts"]["occupied"] == occupied_mm
    assert "read as mm" in " ".join(json.loads(res.stdout)["warnings"])


def test_step_without_the_extra_stops_naming_it(samples, tmp_path, monkeypatch):
    folder = tmp_path / "parts"
    folder.mkdir()
    shutil.copy(samples / "block" / "base.stl", folder / "base.stl")
    (folder / "lid.step").write_text("ISO-10303-21;\nEND-ISO-10303-21;\n")
    import maintplan_cli.geometry.meshes as gm

    monkeypatch.setattr(gm, "step_supported", lambda: False)
    out = tmp_path / "rg.json"
    res = _relgraph(folder, "-o", out)
    assert res.exit_code == 1
    line = res.stderr.strip().splitlines()
    assert len(line) == 1 and "lid.step" in line[0] and "maintplan[step]" in line[0]
    assert not out.exists()


def test_units_stated_by_files(tmp_path):
    inch = tmp_path / "a.step"
    inch.write_text(
        "ISO-10303-21;\nDATA;\n#1 = ( CONVERSION_BASED_UNIT ( 'INCH', #2 ) LENGTH_UNIT ( ) NAMED_UNIT ( #3 ) );\n"
        "ENDSEC;\nEND-ISO-10303-21;\n"
    )
    assert step_unit(inch)[0] == "in"
    mm = tmp_path / "b.stp"
    mm.write_text("ISO-10303-21;\nDATA;\n#9=(LENGTH_UNIT()NAMED_UNIT(*)SI_UNIT(.MILLI.,.METRE.));\nEND-ISO-10303-21;\n")
    assert step_unit(mm)[0] == "mm"
    # glTF: metres by the specification unless extras say otherwise (GLB and .gltf)
    box = trimesh.creation.box(extents=[10, 10, 10])
    box.export(tmp_path / "p.glb")
    assert gltf_unit(tmp_path / "p.glb")[0] == "m"
    raw = (tmp_path / "p.glb").read_bytes()
    n = struct.unpack("<I", raw[12:16])[0]
    doc = json.loads(raw[20 : 20 + n])
    doc["asset"]["extras"] = {"unit": "mm"}
    js = json.dumps(doc).encode()
    js += b" " * (-len(js) % 4)
    rest = raw[20 + n :]
    glb = raw[:8] + struct.pack("<I", 12 + 8 + len(js) + len(rest)) + struct.pack("<I", len(js)) + b"JSON" + js + rest
    (tmp_path / "q.glb").write_bytes(glb)
    assert gltf_unit(tmp_path / "q.glb") == ("mm", "its asset.extras.unit")
    choice = resolve_unit([tmp_path / "q.glb"], None, None, lambda: 10.0)
    assert (choice.unit, choice.source) == ("mm", "file")
    with pytest.raises(Exception, match="contradicts"):
        resolve_unit([tmp_path / "q.glb"], None, "m", lambda: 10.0)
    with pytest.raises(Exception, match="one unit"):
        resolve_unit([tmp_path / "q.glb", tmp_path / "p.glb"], None, None, lambda: 10.0)


def test_check_sizes():
    assert check_sizes({"a": 0.1, "b": 0.02}, "x") == []
    assert "only 0.1 mm" in check_sizes({"a": 0.1, "b": 1e-4}, "x")[0]
    with pytest.raises(Exception, match="part a is 2000 m long"):
        check_sizes({"a": 2000.0}, "x")
