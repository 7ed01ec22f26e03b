"""``maintplan sequence``: exit codes 0/1/2/3, one-line errors, deterministic artifacts."""

from __future__ import annotations

import json

from typer.testing import CliRunner

from maintplan_cli.artifacts.io import write_artifact
from maintplan_cli.artifacts.mpset import MPSet
from maintplan_cli.cli.main import app
from tests.sequence.fixtures import four_screws, prim

runner = CliRunner()


def _mpset(tmp_path, data=None):
    f = tmp_path / "mp.json"
    write_artifact(f, MPSet(data=data or four_screws()))
    return f


def test_mpset_to_sequence_deterministic(tmp_path):
    f = _mpset(tmp_path)
    outs = []
    for k in range(2):
        out = tmp_path / f"seq{k}.json"
        r = runner.invoke(app, ["sequence", str(f), "--start", "0,0,0.2", "-o", str(out), "--seed", "3", "--json", "-q"])
        assert r.exit_code == 0, r.output
        doc = json.loads(out.read_text())
        doc.pop("timing")
        outs.append(doc)
    assert outs[0] == outs[1]
    assert outs[0]["data"]["optimal"] is True and outs[0]["params"]["seed"] == 3
    assert outs[0]["inputs"][0]["role"] == "mpset"


def test_local_search_follows_the_seed(shared_data, tmp_path):
    """The randomised local search on its kick budget (no clock): the same --seed gives the
    same artifact apart from timing, and the seed reaches the search (params record it)."""
    docs = []
    for k, seed in enumerate((7, 7)):
        out = tmp_path / f"br17_{k}.json"
        r = runner.invoke(app, ["sequence", "--tsplib", str(shared_data / "tsplib/atsp/br17.atsp"), "--solver", "ls",
                                "--no-time-limit", "--seed", str(seed), "-o", str(out), "-q"])
        assert r.exit_code == 0, r.output
        doc = json.loads(out.read_text())
        doc.pop("timing")
        docs.append(doc)
    assert docs[0] == docs[1] and docs[0]["params"]["seed"] == 7
    assert docs[0]["data"]["stats"]["kicks"] > 0

def test_tsplib_sop(shared_data, tmp_path):
    out = tmp_path / "esc07.json"
    r = runner.invoke(app, ["sequence", "--tsplib", str(shared_data / "tsplib/sop/ESC07.sop"), "-o", str(out), "-q"])
    assert r.exit_code == 0, r.output
    d = json.loads(out.read_text())["data"]
    assert d["cost"] == 2125 and d["optimal"] and d["order"][0] == "1" and d["order"][-1] == "9"
    assert d["instance"] == "ESC07" and d["source"] == "sop"


def test_tsplib_atsp_closed_tour(shared_data, tmp_path):
    out = tmp_path / "br17.json"
    r = runner.invoke(app, ["sequence", "--tsplib", str(shared_data / "tsplib/atsp/br17.atsp"), "-o", str(out),
                            "--time-limit", "1", "-q"])
    assert r.exit_code == 0, r.output
    d = json.loads(out.read_text())["data"]
    assert sorted(int(x) for x in d["order"]) == list(range(1, 18)) and d["order"][0] == "1"
    assert d["cost"] == sum(s["cost"] for s in d["steps"])  # the return arc is the last step
    assert d["steps"][-1]["id"] == "1"


def test_bad_inputs_exit_codes(tmp_path):
    bad = tmp_path / "bad.sop"
    bad.write_text("NAME: x\nTYPE: SOP\nDIMENSION: 3\nEDGE_WEIGHT_TYPE: EXPLICIT\nEDGE_WEIGHT_FORMAT: FULL_MATRIX\n"
                   "EDGE_WEIGHT_SECTION\n3\n0 1\n-1 0\nEOF\n")
    r = runner.invoke(app, ["sequence", "--tsplib", str(bad), "-o", str(tmp_path / "o.json")])
    assert r.exit_code == 1 and "bad.sop:" in r.output and len(r.output.strip().splitlines()) == 1
    assert not (tmp_path / "o.json").exists()
    r = runner.invoke(app, ["sequence", "-o", str(tmp_path / "o.json")])
    assert r.exit_code == 2
    r = runner.invoke(app, ["sequence", str(_mpset(tmp_path)), "--solver", "magic", "-o", str(tmp_path / "o.json")])
    assert r.exit_code == 2
    r = runner.invoke(app, ["sequence", str(_mpset(tmp_path)), "--start", "1,2", "-o", str(tmp_path / "o.json")])
    assert r.exit_code == 2


def test_cycle_exit_1_and_infeasible_exit_3(tmp_path):
    from maintplan_cli.artifacts.mpset import MPSetData
    from maintplan_cli.artifacts.sequence import CostMatrix

    ps = [prim("pull:a", "gr.2f", (0, 0, 0), ["pull:b"]), prim("pull:b", "gr.2f", (0.1, 0, 0), ["pull:a"])]
    f = tmp_path / "cyclic.json"  # the model refuses to build it: written by hand
    f.write_text(json.dumps({"kind": "maintplan.mpset", "schema_version": 1, "data": {"target": "a", "primitives": ps}}))
    r = runner.invoke(app, ["sequence", str(f), "-o", str(tmp_path / "o.json")])
    assert r.exit_code == 1 and "precedence cycle" in r.output and str(f) in r.output
    f = _mpset(tmp_path, MPSetData(target="a", primitives=ps[:1] + [prim("pull:b", "gr.2f", (0.1, 0, 0))]))
    cm = tmp_path / "costs.json"
    write_artifact(cm, CostMatrix(data={"ids": ["start", "pull:a", "pull:b"],
                                        "costs": [[0, None, 1.0], [None, 0, 2.0], [None, None, 0]]}))
    r = runner.invoke(app, ["sequence", str(f), "--costs", str(cm), "-o", str(tmp_path / "o.json")])
    assert r.exit_code == 3 and "no solution" in r.output


def test_scene_placement_and_home(tmp_path):
    from maintplan_cli.artifacts.scene import Scene

    sc = tmp_path / "scene.json"
    (tmp_path / "m").mkdir()  # the placed model (a mesh folder): a scene's files must exist
    write_artifact(sc, Scene(data={"workspace": {"min": [-1, -1, 0], "max": [2, 1, 1]}, "resolution": 0.05,
                                   "home": [1.1, 0.0, 0.0],
                                   "assembly": {"model": "m", "pose": {"position": [1.0, 0.0, 0.0]}}}))
    out = tmp_path / "seq.json"
    r = runner.invoke(app, ["sequence", str(_mpset(tmp_path)), "--scene", str(sc), "--speed", "0.5", "-o", str(out), "-q"])
    assert r.exit_code == 0, r.output
    d = json.loads(out.read_text())["data"]
    assert d["start"] == [1.1, 0.0, 0.0]
    # home sits exactly on screw_1's approach (0.1, 0, 0) once the assembly is placed at x = 1
    assert d["order"][0] == "twist:screw_1" and d["steps"][0]["travel"] == 0.0
