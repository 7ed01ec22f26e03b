"""maintplan simulate-detections and maintplan fuse: round trip, determinism, bad input."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from typer.testing import CliRunner

from maintplan_cli.cli.main import app
from tests.conftest import SAMPLES

runner = CliRunner()
MODEL = SAMPLES / "screwed_block" / "assembly.yaml"


def _prim(pid, comp, tool, pre, post, approach, distance, requires=()):
    target = [approach[0], approach[1], approach[2] + distance]
    return {"id": pid, "op": pid.split(":")[0], "component": comp, "tool": tool, "pre": pre, "post": post,
            "pose": {"approach": approach, "direction": [0, 0, 1], "distance": distance, "target": target},
            "requires": list(requires)}


def screwed_block_mpset():
    prims = []
    for k, x in ((1, -0.025), (2, 0.025)):
        prims.append(_prim(f"twist:screw_{k}", f"screw_{k}", "sd.M4", "rot", "fits", [x, 0, 0.0304], 0.012))
        prims.append(_prim(f"pull:screw_{k}", f"screw_{k}", "gr.3f", "fits", "free", [x, 0, 0.0304], 0.052,
                           [f"twist:screw_{k}"]))
    prims.append(_prim("pull:block", "block", "gr.2f", "agpp", "free", [0, 0, 0.035], 0.01,
                       ["pull:screw_1", "pull:screw_2"]))
    return {"kind": "maintplan.mpset", "schema_version": 1, "data": {"target": "block", "primitives": prims}}


@pytest.fixture
def mp(tmp_path):
    p = tmp_path / "mp.json"
    p.write_text(json.dumps(screwed_block_mpset()))
    return p


def simulate(tmp_path, name="det.json", *extra):
    out = tmp_path / name
    r = runner.invoke(app, ["simulate-detections", str(MODEL), "-o", str(out), "--seed", "3", "--frames", "20", *extra])
    assert r.exit_code == 0, r.output
    return out


def fuse(tmp_path, mp, det, name="bel.json", *extra):
    out = tmp_path / name
    r = runner.invoke(app, ["fuse", str(mp), str(det), "-o", str(out), "--assembly", str(MODEL), "-q", *extra])
    return r, out


def test_simulate_then_fuse_accepts_everything_and_is_deterministic(tmp_path, mp):
    det = simulate(tmp_path)
    assert simulate(tmp_path, "det2.json").read_bytes() == det.read_bytes()
    r, out = fuse(tmp_path, mp, det)
    assert r.exit_code == 0, r.output
    doc = json.loads(out.read_text())
    data = doc["data"]
    assert {b["id"]: b["state"] for b in data["components"]} == dict.fromkeys(
        ["base", "block", "screw_1", "screw_2"], "accepted")
    assert len(data["components"][0]["probability"]) == 20
    assert data["accessible"] == [p["id"] for p in screwed_block_mpset()["data"]["primitives"]]
    assert set(data["accessible"]) <= set(data["visible"])
    assert doc["params"]["seed"] == 0 and {i["role"] for i in doc["inputs"]} >= {"mpset", "detections", "assembly"}
    r2, out2 = fuse(tmp_path, mp, det, "bel2.json")
    strip = lambda d: {k: v for k, v in json.loads(d.read_text()).items() if k not in ("timing", "inputs")}  # noqa: E731
    assert strip(out2) == strip(out)


def test_absent_component_is_rejected_and_the_plan_exits_3(tmp_path, mp):
    det = simulate(tmp_path, "det.json", "--absent", "screw_2", "--fp-rate", "0")
    r, out = fuse(tmp_path, mp, det)
    assert r.exit_code == 3 and not out.exists()
    assert "twist:screw_2" in r.output and "not accepted" in r.output
    r, out = fuse(tmp_path, mp, det, "bel.json", "--allow-excluded")
    assert r.exit_code == 0
    data = json.loads(out.read_text())["data"]
    states = {b["id"]: b["state"] for b in data["components"]}
    assert states["screw_2"] == "rejected" and states["screw_1"] == "accepted"
    assert "pull:screw_2" not in data["visible"]


def test_displaced_component_gets_a_fused_pose_and_moved_primitive_poses(tmp_path, mp):
    det = simulate(tmp_path, "det.json", "--displace", "screw_1:0.004,0,0", "--pose-noise", "0.0005")
    r, out = fuse(tmp_path, mp, det)
    assert r.exit_code == 0, r.output
    data = json.loads(out.read_text())["data"]
    b = {x["id"]: x for x in data["components"]}
    assert b["screw_1"]["pose_source"] == "fused" and b["screw_2"]["pose_source"] == "cad"
    assert b["screw_1"]["pose"]["position"][0] == pytest.approx(0.004, abs=1e-3)
    moved = data["primitive_poses"]["twist:screw_1"]
    assert moved["approach"][0] == pytest.approx(-0.021, abs=1e-3)
    assert set(data["primitive_poses"]) == {"twist:screw_1", "pull:screw_1"}


def _write_frames(tmp_path, frames, text=None):
    p = tmp_path / "bad.json"
    doc = {"kind": "maintplan.detections", "schema_version": 1, "data": {"frames": frames}}
    p.write_text(text if text is not None else json.dumps(doc))
    return p


GOOD = {"component": "block", "p": 0.9}


@pytest.mark.parametrize(
    "frames, needle",
    [
        ([{"t": 0, "detections": [GOOD, {"component": "screw_1", "p": 1.2}]}], "frame 0 (t=0 s), component screw_1: p = 1.2"),
        ([{"t": 0, "detections": [GOOD]}, {"t": 1, "detections": [{"component": "base", "p": 0.0}]}],
         "frame 1 (t=1 s), component base: p = 0 is outside (0, 1)"),
        ([{"t": 0.5, "detections": [GOOD]}, {"t": 0.2, "detections": [GOOD]}], "frame 1 (t=0.2 s) comes after t=0.5 s"),
        ([{"t": 0, "detections": [{"component": "block", "p": 0.9,
                                   "pose": {"position": [0, 0, 0], "quaternion": [0, 0, 0.5, 0.5]}}]}],
         "frame 0 (t=0 s), component block: pose is not a rigid transform"),
    ],
)
def test_bad_detections_exit_1_with_one_line_naming_frame_and_component(tmp_path, mp, frames, needle):
    bad = _write_frames(tmp_path, frames)
    r, out = fuse(tmp_path, mp, bad)
    assert r.exit_code == 1 and not out.exists()
    lines = [ln for ln in r.output.splitlines() if ln.strip()]
    assert len(lines) == 1 and needle in lines[0], r.output


def test_nan_probability_names_frame_and_component(tmp_path, mp):
    text = ('{"kind": "maintplan.detections", "schema_version": 1, "data": {"frames": ['
            '{"t": 0, "detections": [{"component": "screw_2", "p": NaN}]}]}}')
    r, out = fuse(tmp_path, mp, _write_frames(tmp_path, [], text))
    assert r.exit_code == 1 and "frame 0 (t=0 s), component screw_2: p = nan is not finite" in r.output
    assert math.isnan(float("nan"))


def test_unknown_component_is_warned_counted_and_ignored(tmp_path, mp):
    det = json.loads(simulate(tmp_path).read_text())
    for fr in det["data"]["frames"][:3]:
        fr["detections"].append({"component": "gremlin", "p": 0.7})
    p = tmp_path / "det_unknown.json"
    p.write_text(json.dumps(det))
    out = tmp_path / "bel.json"
    r = runner.invoke(app, ["fuse", str(mp), str(p), "-o", str(out), "--assembly", str(MODEL)])
    assert r.exit_code == 0, r.output
    assert "3 detection(s) of 1 component(s) not in the assembly ignored: gremlin" in r.output
    assert json.loads(out.read_text())["data"]["unknown_components"] == {"gremlin": 3}


def test_inconsistent_thresholds_exit_1(tmp_path, mp):
    det = simulate(tmp_path)
    r, out = fuse(tmp_path, mp, det, "bel.json", "--p-trust", "0.99")
    assert r.exit_code == 1 and "does not contain p_reject..p_trust = 0.15..0.99" in r.output and not out.exists()
    r, out = fuse(tmp_path, mp, det, "bel.json", "--p-trust", "0.99", "--no-clamp")
    assert r.exit_code == 0, r.output


def test_fast_json_writer_equals_the_ordinary_one(tmp_path):
    from maintplan_cli.artifacts.beliefs import Beliefs
    from maintplan_cli.artifacts.io import dump_text, read_artifact
    from maintplan_cli.fuse.output import write_beliefs
    from tests.artifacts.examples import EXAMPLES

    art = EXAMPLES["maintplan.beliefs"]()
    art = art.model_copy(update={"data": art.data.model_copy(update={"times": [0.5]})})
    out = tmp_path / "b.json"
    write_beliefs(out, art)
    assert json.loads(out.read_text()) == json.loads(dump_text(read_artifact(out, Beliefs), "json"))
    assert read_artifact(out, Beliefs).data == art.data
    write_beliefs(tmp_path / "b.yaml", art)
    assert read_artifact(tmp_path / "b.yaml", Beliefs).data == art.data


def test_assembly_found_through_the_mpset_inputs(tmp_path):
    from maintplan_cli.artifacts.io import refs

    mp = tmp_path / "mp.json"
    doc = screwed_block_mpset()
    doc["inputs"] = [r.model_dump() for r in refs(mp, MODEL, roles=["assembly"])]
    mp.write_text(json.dumps(doc))
    det = simulate(tmp_path)
    out = tmp_path / "bel.json"
    r = runner.invoke(app, ["fuse", str(mp), str(det), "-o", str(out), "-q", "--json"])
    assert r.exit_code == 0, r.output
    summary = json.loads(r.output)
    assert summary["components"]["accepted"] == 4 and summary["excluded"] == []
    doc["inputs"] = []
    mp.write_text(json.dumps(doc))
    r = runner.invoke(app, ["fuse", str(mp), str(det), "-o", str(out), "-q"])
    assert r.exit_code == 1 and "names no assembly model in its inputs (give --assembly)" in r.output


def test_camera_hidden_primitives_exit_3_naming_the_blocker(tmp_path, mp):
    # a camera under the base sees nothing of the screws: hidden by the base and block
    det = tmp_path / "det.json"
    r = runner.invoke(app, ["simulate-detections", str(MODEL), "-o", str(det), "--eye", "0,0,-0.5", "--look-at", "0,0,0",
                            "--frames", "10", "-q"])
    assert r.exit_code == 0, r.output
    d = json.loads(det.read_text())
    assert d["data"]["frames"][0]["visible"] == ["base"]
    # claim every component was seen, so the filter accepts them and visibility decides
    for fr in d["data"]["frames"]:
        fr["detections"] = [{"component": c, "p": 0.95} for c in ("base", "block", "screw_1", "screw_2")]
    det.write_text(json.dumps(d))
    r, out = fuse(tmp_path, mp, det)
    assert r.exit_code == 3 and not out.exists()
    assert "twist:screw_1: occluded by base" in r.output and "not removed by the plan: base" in r.output


def test_table_form_gives_the_same_beliefs_and_names_frame_and_component(tmp_path, mp):
    from maintplan_cli.artifacts.arrays import encode_array
    from maintplan_cli.artifacts.detection_table import make_table

    rows = simulate(tmp_path)
    tab = simulate(tmp_path, "det_t.json", "--table")
    assert tab.stat().st_size < rows.stat().st_size
    _, a = fuse(tmp_path, mp, rows, "a.json")
    r, b = fuse(tmp_path, mp, tab, "b.json")
    assert r.exit_code == 0, r.output
    assert json.loads(a.read_text())["data"] == json.loads(b.read_text())["data"]
    doc = json.loads(tab.read_text())
    frames = json.loads(rows.read_text())["data"]["frames"]
    frames[2]["detections"][1]["p"] = 1.5
    doc["data"]["table"] = make_table(frames).model_dump(mode="json")
    bad = tmp_path / "bad_t.json"
    bad.write_text(json.dumps(doc))
    r, out = fuse(tmp_path, mp, bad, "c.json")
    comp = frames[2]["detections"][1]["component"]
    assert r.exit_code == 1 and f"frame 2 (t=0.2 s), component {comp}: p = 1.5 is outside (0, 1)" in r.output
    doc["data"]["table"]["t"] = encode_array(np.array([0.0, 0.2, 0.1] + [0.3] * 17)).model_dump()
    bad.write_text(json.dumps(doc))
    r, _ = fuse(tmp_path, mp, bad, "c.json")
    assert r.exit_code == 1 and "frame 2 (t=0.1 s) comes after t=0.2 s" in r.output


def test_a_part_no_frame_saw_exits_3_unless_admitted(tmp_path, mp):
    det = simulate(tmp_path)
    doc = json.loads(det.read_text())
    frames = doc["data"]["frames"]
    for f in frames:  # screw_1 never in any frame: no detection, not listed as visible
        f["detections"] = [d for d in f["detections"] if d["component"] != "screw_1"]
        if "visible" in f and f["visible"] is not None:
            f["visible"] = [c for c in f["visible"] if c != "screw_1"]
    det.write_text(json.dumps(doc))
    r, out = fuse(tmp_path, mp, det)
    assert r.exit_code == 3 and not out.exists()
    assert "twist:screw_1: unseen" in r.output and "--admit-unseen" in r.output
    r, out = fuse(tmp_path, mp, det, "bel.json", "--allow-excluded")
    data = json.loads(out.read_text())["data"]
    assert [(u["component"], u["primitives"], u["dependents"], u["admitted"]) for u in data["unseen"]] == [
        ("screw_1", ["twist:screw_1", "pull:screw_1"], ["pull:block"], False)]
    assert "twist:screw_1" not in data["visible"] and "pull:screw_2" in data["accessible"]
    r, out = fuse(tmp_path, mp, det, "bel2.json", "--admit-unseen")
    assert r.exit_code == 0, r.output
    data = json.loads(out.read_text())["data"]
    assert "twist:screw_1" in data["accessible"] and data["unseen"][0]["admitted"]
    assert json.loads(out.read_text())["params"]["admit_unseen"] is True


@pytest.mark.parametrize("extra,words", [
    (["--look-at", "0,0,0"], "--look-at 0,0,0: needs --eye"),
    (["--eye", "0,0,1", "--scene", "SCENE"], "--eye with --scene"),
    (["--look-at", "0,0,0", "--scene", "SCENE"], "--look-at with --scene"),
])
def test_camera_options_that_would_be_ignored_are_usage_errors(tmp_path, extra, words):
    scene = SAMPLES / "scenes" / "scenario1_bin.yaml"
    det = tmp_path / "det.json"
    extra = [str(scene) if a == "SCENE" else a for a in extra]
    r = runner.invoke(app, ["simulate-detections", str(MODEL), "-o", str(det), "--frames", "2", "-q", *extra])
    assert r.exit_code == 2 and words in r.output and not det.exists(), r.output
