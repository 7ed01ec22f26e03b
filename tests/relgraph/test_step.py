"""STEP as first-class input: product structure, B-rep features, golden sdof and plans
on the generated corpus (sample_assemblies/cad_corpus), bad input.

The corpus is generated (build123d + bd_warehouse) into ``.cache/corpus`` by
``make corpus``; the ``corpus`` fixture builds it there when it is missing.
"""

from __future__ import annotations

import numpy as np
import pytest
from typer.testing import CliRunner

pytest.importorskip("OCP", reason="the step extra (OpenCASCADE) is not installed")

from maintplan_cli.cli.main import app  # noqa: E402

runner = CliRunner()

#: the sdof the paper's rules give (sample_assemblies/cad_corpus/README.md says why)
GOLDEN_SDOF = {
    "flange_joint": {"gasket": "agpp", "pipe_flange_a": "fix", "pipe_flange_b": "fix",
                     **{f"screw_{k}_M12x50_ISO4014": "rot" for k in range(1, 7)},
                     **{f"nut_{k}_M12_ISO4032": "rot" for k in range(1, 7)},
                     **{f"washer_top_{k}_M12_ISO7089": "fix" for k in range(1, 7)},
                     **{f"washer_bottom_{k}_M12_ISO7089": "fix" for k in range(1, 7)}},
    "gearbox_cover": {"housing": "fix", "cover": "fix", "gasket": "fix", "bearing_608": "fix", "shaft": "fits",
                      **{f"screw_{k}_M6x20_ISO4762": "rot" for k in range(1, 9)},
                      **{f"washer_{k}_M6_ISO7089": "fix" for k in range(1, 9)}},
    "motor_bracket": {"base_plate": "fix", "bracket": "fix", "motor": "fix", "coupling": "fits",
                      "driven_shaft": "fits", "pillow_block": "fix",
                      **{f"screw_{s}_M5x{n}_ISO4762": "rot"
                         for s, n in [("m1", 20), ("m2", 20), ("m3", 20), ("m4", 20), ("f5", 16), ("f6", 16),
                                      ("b7", 65), ("b8", 65)]},
                      **{f"washer_{s}_M5_ISO7089": "fix" for s in ("m1", "m2", "m3", "m4", "f5", "f6", "b7", "b8")}},
    "valve_block": {"base_plate": "fix", "valve_block": "fix",
                    **{f"fitting_{k}_M8": "rot" for k in range(1, 5)},
                    **{f"hose_{k}": "fits" for k in range(1, 5)},
                    **{f"plug_{k}_M8": "rot" for k in range(1, 3)},
                    **{f"screw_{k}_M5x45_ISO4762": "rot" for k in range(1, 5)},
                    **{f"washer_{k}_M5_ISO7089": "fix" for k in range(1, 5)}},
}

#: target -> the primitives that free it, in order (README.md: the rules that give them)
GOLDEN_PLAN = {
    "flange_joint": ("screw_1_M12x50_ISO4014", ["twist:screw_1_M12x50_ISO4014", "pull:screw_1_M12x50_ISO4014"]),
    "gearbox_cover": ("bearing_608", ["pull:shaft", "pull:bearing_608"]),
    "motor_bracket": ("motor", [x for k in range(1, 5) for x in (f"twist:screw_m{k}_M5x20_ISO4762",
                                                                  f"pull:screw_m{k}_M5x20_ISO4762")]
                      + ["pull:motor"]),
    "valve_block": ("fitting_2_M8", ["twist:fitting_2_M8", "pull:hose_2", "pull:fitting_2_M8"]),
}


def _load(corpus, name):
    from maintplan_cli.cad.model import load_step

    return load_step(rng=np.random.default_rng(0), path=corpus / f"{name}.step")


def _graph(asm):
    from maintplan_cli.relgraph.sda import build_relation_graph

    return build_relation_graph(asm, n_samples=2000, rng=np.random.default_rng(0))


def test_product_structure(corpus):
    from maintplan_cli.cad.step import read_step

    asm = read_step(corpus / "flange_joint.step")
    assert asm.name == "flange_joint" and asm.unit == "mm" and "LENGTH_UNIT" in asm.unit_reason
    # 27 instances of 6 parts: a screw, a nut and a washer are each read once
    assert (len(asm.parts), len(asm.instances)) == (6, 27)
    by_part: dict[str, list] = {}
    for i in asm.instances:
        by_part.setdefault(asm.parts[i.part].name, []).append(i)
    screws = next(v for k, v in by_part.items() if k.startswith("screw"))
    assert len(screws) == 6
    # placements: the six screws on the 120 mm bolt circle, heads on the washers at z = 20.7 mm
    xy = np.array([s.matrix[:2, 3] for s in screws])
    assert np.allclose(np.linalg.norm(xy, axis=1), 0.060, atol=1e-9)
    assert np.allclose([s.matrix[2, 3] for s in screws], 0.0207, atol=1e-9)


@pytest.mark.parametrize("name", sorted(GOLDEN_SDOF))
def test_corpus_golden_from_step(corpus, name):
    from maintplan_cli.mp_plan.build import plan_primitives
    from maintplan_cli.relgraph.verify import verify_relation_graph

    loaded = _load(corpus, name)
    assert 20 <= len(loaded.assembly.components) <= 200
    rg = _graph(loaded.assembly)
    assert {c.id: c.sdof for c in rg.components} == GOLDEN_SDOF[name]
    target, plan = GOLDEN_PLAN[name]
    mp = plan_primitives(rg, target, meshes=loaded.meshes)
    assert [p.id for p in mp.primitives] == plan
    # the fcl sweep agrees with every component's space
    res = verify_relation_graph(rg, loaded.meshes, clearance=loaded.clearance)
    assert all(v.passed for v in res), [v.id for v in res if not v.passed]


def test_fasteners_by_geometry_not_name(corpus):
    """Types come from the B-rep: the bearing (balls, no thread) is no nut, the push-in
    fitting (a threaded stud, no 'screw' in its name) is a fastener, washers are parts."""
    loaded = _load(corpus, "valve_block")
    types = {c.id: c.type for c in loaded.assembly.components}
    assert types["fitting_1_M8"] == "screw" and types["hose_1"] == "part" and types["washer_1_M5_ISO7089"] == "part"
    screwed = [f for c in loaded.assembly.connections for f in c.features if f.ssr == "screwed"]
    assert {f.thread for f in screwed} == {"M5", "M8"}
    gear = {c.id: c.type for c in _load(corpus, "gearbox_cover").assembly.components}
    assert gear["bearing_608"] == "part" and gear["screw_1_M6x20_ISO4762"] == "screw"


def test_exact_cylinder_features(corpus):
    """Concentric and screwed features sit on the B-rep's exact axes and radii."""
    loaded = _load(corpus, "gearbox_cover")
    feats = {(c.a, c.b): c.features for c in loaded.assembly.connections}
    seat = next(f for f in feats[("bearing_608", "cover")] if f.ssr == "concentric")
    assert seat.axis == [0.0, 0.0, 1.0] and abs(seat.radius - 0.011) < 2e-5
    thread = next(f for f in feats[("screw_1_M6x20_ISO4762", "housing")] if f.ssr == "screwed")
    assert abs(abs(thread.axis[2]) - 1) < 1e-9 and thread.thread == "M6"
    assert np.allclose(thread.origin[:2], [-0.075, -0.055], atol=1e-6)


def test_step_feeds_the_pipeline(corpus, tmp_path):
    """relgraph on the STEP file, then mp-plan and voxelize from the same file (its
    instances are the components' meshes)."""
    out = tmp_path / "rg.json"
    res = runner.invoke(app, ["relgraph", str(corpus / "valve_block.step"), "-o", str(out), "-n", "1000", "-q"])
    assert res.exit_code == 0, res.output
    res = runner.invoke(app, ["mp-plan", str(out), "-t", "hose_1", "-o", str(tmp_path / "mp.json"), "--json", "-q"])
    assert res.exit_code == 0, res.output
    import json

    doc = json.loads((tmp_path / "mp.json").read_text())
    assert [p["check"] for p in doc["data"]["primitives"]] == ["fcl"]  # swept against the STEP's meshes


def test_identical_instances_sampled_once(corpus, monkeypatch):
    import maintplan_cli.relgraph.surface as surface

    calls = []
    real = surface.sample_part

    def counting(*a, **k):
        calls.append(1)
        return real(*a, **k)

    monkeypatch.setattr(surface, "sample_part", counting)
    loaded = _load(corpus, "flange_joint")
    assert len(loaded.assembly.components) == 27 and len(calls) == 6


def _cli_bad(path, tmp_path, *extra):
    out = tmp_path / "rg.json"
    res = runner.invoke(app, ["relgraph", str(path), "-o", str(out), *extra])
    lines = res.stderr.strip().splitlines()
    assert res.exit_code == 1, res.output
    assert len(lines) == 1 and path.name in lines[0], lines
    assert not out.exists()
    return lines[0]


def test_bad_step_inputs(corpus, tmp_path):
    good = (corpus / "valve_block.step").read_bytes()
    cut = tmp_path / "truncated.step"
    cut.write_bytes(good[: len(good) // 2])
    assert "truncated" in _cli_bad(cut, tmp_path)
    fake = tmp_path / "notstep.step"
    fake.write_text("solid x\nendsolid x\n")
    assert "not a STEP file" in _cli_bad(fake, tmp_path)
    assert "no solid" in _cli_bad(corpus / "no_solid.step", tmp_path)
    line = _cli_bad(corpus / "overlap.step", tmp_path)
    assert "block and plate interpenetrate by" in line and " mm" in line
    depth = float(line.split("interpenetrate by ")[1].split(" mm")[0])
    assert 1.5 < depth < 2.5  # the block reaches 2 mm into the plate
    line = _cli_bad(corpus / "kilometres.step", tmp_path)
    assert "part beam is 2000 m long" in line
    assert "contradicts" in _cli_bad(corpus / "valve_block.step", tmp_path, "--unit", "m")


@pytest.mark.parametrize("name", sorted(GOLDEN_SDOF))
def test_corpus_golden_from_tessellated_meshes(corpus, name, tmp_path):
    """The mesh route on the STEP's tessellation (one STL per instance, named as the
    instances) gives the same connections, sdof and plan as the STEP route."""
    from maintplan_cli.mp_plan.build import plan_primitives
    from maintplan_cli.relgraph.io import load_mesh_folder

    step = _load(corpus, name)
    folder = tmp_path / name
    folder.mkdir()
    for cid, mesh in step.meshes.items():
        mesh.export(folder / f"{cid}.stl")
    meshes = load_mesh_folder(rng=np.random.default_rng(0), folder=folder, unit="m")
    pairs = {frozenset((c.a, c.b)) for c in meshes.assembly.connections}
    assert pairs == {frozenset((c.a, c.b)) for c in step.assembly.connections}
    rg = _graph(meshes.assembly)
    assert {c.id: c.sdof for c in rg.components} == GOLDEN_SDOF[name]
    target, plan = GOLDEN_PLAN[name]
    assert [p.id for p in plan_primitives(rg, target, meshes=meshes.meshes).primitives] == plan
