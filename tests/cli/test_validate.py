"""validate / schema through CliRunner and as a real subprocess; corrupted artifacts fuzzed."""

from __future__ import annotations

import json
import random
import subprocess
import sys

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

from maintplan_cli.artifacts.io import write_artifact
from maintplan_cli.cli.main import app
from tests.artifacts.examples import EXAMPLES

runner = CliRunner()


def _one_line_error(result):
    lines = [ln for ln in result.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1, result.stderr
    assert "Traceback" not in result.stderr
    assert lines[0].startswith("error:")


def test_version():
    r = runner.invoke(app, ["--version"])
    assert r.exit_code == 0 and r.stdout.startswith("maintplan ")


@pytest.mark.parametrize("kind", sorted(EXAMPLES))
def test_validate_accepts_every_kind(tmp_path, kind):
    p = tmp_path / "a.json"
    write_artifact(p, EXAMPLES[kind]())
    r = runner.invoke(app, ["validate", str(p), "--json"])
    assert r.exit_code == 0, r.stderr
    assert json.loads(r.stdout)["valid"][0]["kind"] == kind


def test_schema_command():
    r = runner.invoke(app, ["schema", "mpset"])
    assert r.exit_code == 0
    assert json.loads(r.stdout)["title"] == "MPSet"
    r = runner.invoke(app, ["schema", "nope"])
    assert r.exit_code == 1
    _one_line_error(r)


def test_usage_error_exits_2():
    r = runner.invoke(app, ["validate", "--no-such-option"])
    assert r.exit_code == 2


def test_subprocess_bad_file(tmp_path):
    p = tmp_path / "bad.yaml"
    p.write_text("kind: maintplan.mpset\nschema_version: 1\ndata: {target: 3}\n")
    r = subprocess.run([sys.executable, "-m", "maintplan_cli", "validate", str(p)], capture_output=True, text=True)
    assert r.returncode == 1
    assert r.stderr.count("\n") == 1 and "bad.yaml" in r.stderr and "Traceback" not in r.stderr


def _mutations(doc, rnd: random.Random):
    """Yield a corrupted copy of doc: delete a key, swap a type, insert NaN, or add a key."""
    paths = []

    def walk(o, trail):
        if isinstance(o, dict):
            for k, v in o.items():
                paths.append((trail, k))
                walk(v, trail + [k])
        elif isinstance(o, list):
            for i, v in enumerate(o):
                walk(v, trail + [i])

    walk(doc, [])
    trail, key = rnd.choice(paths)
    node = doc
    for t in trail:
        node = node[t]
    action = rnd.choice(["delete", "swap", "nan", "extra"])
    if "params" in trail or key == "params":
        action = "truncate"  # params is free-form: any value there is valid
    return node, key, action


# keys whose removal or retyping leaves a still-valid document (defaults, free-form dicts)
_OPTIONAL = {"producer", "inputs", "params", "timing", "name", "version", "role", "type", "attributes", "sha256",
             "path", "blind", "thread", "radius", "extent", "mesh", "pose", "frame", "requires", "members", "force",
             "torque", "rotation", "verify", "rotation_axis", "mode", "excluded", "precedences", "steps", "stats",
             "source", "start", "unit", "counts", "sensor", "unit_to_m", "static", "cameras", "queries", "base",
             "home", "assembly", "robot", "encoding", "position", "quaternion", "raw_joints", "smoothed_joints",
             "trajectory", "kind_", "primitive", "space", "camera", "priors", "p_trust", "visible", "t", "unknown",
             "detail", "blockers", "expanded", "generated", "proved_by", "lower_bound", "half_angle",
             "mean_direction", "tool_change", "detections"}


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(kind=st.sampled_from(sorted(EXAMPLES)), seed=st.integers(0, 10_000), cut=st.floats(0.05, 0.95))
def test_corrupted_artifacts_exit_1_one_line(tmp_path, kind, seed, cut):
    rnd = random.Random(seed)
    doc = EXAMPLES[kind]().model_dump(mode="json")
    node, key, action = _mutations(doc, rnd)
    text = None
    if action == "delete" and key not in _OPTIONAL:
        del node[key]
    elif action == "swap" and isinstance(node[key], (int, float, str, list)) and not isinstance(node[key], bool):
        v = node[key]
        node[key] = {"nested": 1} if not isinstance(v, dict) else "text"
    elif action == "nan" and isinstance(node[key], (int, float)) and not isinstance(node[key], bool):
        node[key] = float("nan")
    elif action == "extra" and isinstance(node, dict) and key not in ("params", "attributes", "timing", "priors",
                                                                      "p_trust", "counts"):
        node["unexpected_key"] = 1
    else:
        # fall back to truncating the file: always invalid
        text = json.dumps(doc)
        text = text[: max(1, int(len(text) * cut))]
    if text is None:
        text = json.dumps(doc, allow_nan=True)
    p = tmp_path / f"c{seed}.json"
    p.write_text(text)
    before = set(tmp_path.iterdir())
    r = runner.invoke(app, ["validate", str(p)])
    assert r.exit_code == 1, (action, key, r.stdout, r.stderr)
    _one_line_error(r)
    assert set(tmp_path.iterdir()) == before
