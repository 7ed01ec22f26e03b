"""An invalid option value, or options that do not fit together, is a usage error.

Exit 2 and one line on stderr that names the option and the fix, on every stage; a bad
input *file* stays exit 1 (tests/<stage>/test_cli.py). The cases are checked before any
planning, so each takes a fraction of a second.
"""

from __future__ import annotations

import pytest
from typer.testing import CliRunner

from maintplan_cli.cli.main import app

runner = CliRunner()

START, GOAL = "0.05,0.05,0.05", "0.15,0.15,0.15"

# (argv with {map} for a real voxel map and {nope} for a missing file, what stderr names)
CASES = {
    "voxelize-negative-resolution": (["voxelize", "--box", "0,0,0,1,1,1", "--resolution", "-0.01"], "--resolution"),
    "voxelize-box-without-resolution": (["voxelize", "--box", "0,0,0,1,1,1"], "--box needs --resolution"),
    "voxelize-nothing-to-build": (["voxelize"], "no map to build: give --scene"),
    "voxelize-cloud-without-pose": (["voxelize", "--cloud", "{nope}"], "--cloud needs --sensor-pose"),
    "pathplan-no-query": (["pathplan", "{map}"], "no query: give --start/--goal"),
    "pathplan-png-not-png": (["pathplan", "{map}", "--start", START, "--goal", GOAL, "--png", "{tmp}/p.jpg"],
                             "--png"),
    "pathplan-goal-bias": (["pathplan", "{map}", "--start", START, "--goal", GOAL, "--goal-bias", "2"],
                           "--goal-bias"),
    "asd-negative-s-max": (["asd", "{map}", "--s-max", "-1"], "--s-max"),
    "sequence-negative-speed": (["sequence", "{nope}", "--speed", "-1"], "--speed"),
    "sequence-speed-not-a-number": (["sequence", "{nope}", "--speed", "fast"], "--speed"),
    "fuse-reject-above-trust": (["fuse", "{nope}", "{nope}", "--p-reject", "0.9", "--p-trust", "0.5"],
                                "--p-reject 0.9 must be below --p-trust 0.5"),
}


@pytest.fixture(scope="module")
def voxel_map(tmp_path_factory):
    out = tmp_path_factory.mktemp("map") / "map.npz"
    r = runner.invoke(app, ["voxelize", "--box", "0,0,0,0.2,0.2,0.2", "--resolution", "0.05", "-o", str(out), "-q"])
    assert r.exit_code == 0, r.stderr
    return out


@pytest.mark.parametrize("case", sorted(CASES))
def test_a_bad_option_value_exits_2_with_one_line(case, voxel_map, tmp_path):
    argv, names = CASES[case]
    fill = {"map": str(voxel_map), "nope": str(tmp_path / "no_such_file.json"), "tmp": str(tmp_path)}
    argv = [a.format(**fill) for a in argv] + ["-o", str(tmp_path / "out.json"), "-q"]
    r = runner.invoke(app, argv)
    lines = r.stderr.strip().splitlines()
    assert r.exit_code == 2, (case, r.exit_code, r.stderr)
    assert len(lines) == 1 and lines[0].startswith("error: ") and names in lines[0], (case, r.stderr)
    assert "Traceback" not in r.output and not (tmp_path / "out.json").exists()


def test_a_missing_input_file_stays_exit_1(tmp_path):
    r = runner.invoke(app, ["sequence", str(tmp_path / "no_such_file.json"), "-o", str(tmp_path / "s.json"), "-q"])
    assert r.exit_code == 1 and "no_such_file.json" in r.stderr and len(r.stderr.strip().splitlines()) == 1
