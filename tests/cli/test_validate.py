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


def _still_valid(kind, doc) -> bool:
    """Whether a mutated document is still a valid artifact (then the test truncates instead)."""
    from pydantic import ValidationError

    from maintplan_cli.artifacts.registry import model_for

    try:
        model_for(kind).model_validate(json.loads(json.dumps(doc)))
    except (ValidationError, ValueError, TypeError):
        return False
    return "NaN" not in json.dumps(doc, allow_nan=True) and "Infinity" not in json.dumps(doc, allow_nan=True)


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


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(kind=st.sampled_from(sorted(EXAMPLES)), seed=st.integers(0, 10_000), cut=st.floats(0.05, 0.95))
def test_corrupted_artifacts_exit_1_one_line(tmp_path, kind, seed, cut):
    rnd = random.Random(seed)
    doc = EXAMPLES[kind]().model_dump(mode="json")
    node, key, action = _mutations(doc, rnd)
    if action == "delete":
        del node[key]
    elif action == "swap" and isinstance(node[key], (int, float, str, list)) and not isinstance(node[key], bool):
        v = node[key]
        node[key] = {"nested": 1} if not isinstance(v, dict) else "text"
    elif action == "nan" and isinstance(node[key], (int, float)) and not isinstance(node[key], bool):
        node[key] = float("nan")
    elif action == "extra" and isinstance(node, dict):
        node["unexpected_key"] = 1
    if action != "truncate" and _still_valid(kind, doc):
        action = "truncate"  # the mutation hit an optional or free-form field: truncate instead
    if action == "truncate":
        text = json.dumps(EXAMPLES[kind]().model_dump(mode="json"))
        text = text[: max(1, int(len(text) * cut))]  # a cut JSON object never parses
    else:
        text = json.dumps(doc, allow_nan=True)
    p = tmp_path / f"c{seed}.json"
    p.write_text(text)
    before = set(tmp_path.iterdir())
    r = runner.invoke(app, ["validate", str(p)])
    assert r.exit_code == 1, (action, key, r.stdout, r.stderr)
    _one_line_error(r)
    assert set(tmp_path.iterdir()) == before


def test_error_text_keeps_square_brackets(tmp_path):
    p = tmp_path / "bad.json"
    doc = EXAMPLES["maintplan.mpset"]().model_dump(mode="json")
    del doc["data"]["primitives"][0]["tool"]
    p.write_text(json.dumps(doc))
    r = runner.invoke(app, ["validate", str(p)])
    assert r.exit_code == 1
    assert "data.primitives[0].tool" in r.stderr
