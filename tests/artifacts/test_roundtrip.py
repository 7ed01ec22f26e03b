"""Every kind: write -> read -> equal, in JSON and YAML, deterministic bytes."""

from __future__ import annotations

import pytest

from maintplan_cli.artifacts import registry
from maintplan_cli.artifacts.io import dump_text, read_artifact, write_artifact
from tests.artifacts.examples import EXAMPLES


def test_every_kind_has_an_example():
    assert set(EXAMPLES) == set(registry.KINDS)


@pytest.mark.parametrize("kind", sorted(EXAMPLES))
@pytest.mark.parametrize("ext", ["json", "yaml"])
def test_round_trip(tmp_path, kind, ext):
    art = EXAMPLES[kind]()
    out = tmp_path / f"a.{ext}"
    write_artifact(out, art)
    back = read_artifact(out)
    assert type(back) is type(art)
    assert back.data == art.data
    assert back.producer is not None and back.producer.name == "maintplan"
    # deterministic: writing the read artifact again gives the same bytes
    out2 = tmp_path / f"b.{ext}"
    write_artifact(out2, back)
    assert out.read_bytes() == out2.read_bytes()
    assert dump_text(back, ext) == out.read_text()


@pytest.mark.parametrize("kind", sorted(EXAMPLES))
def test_read_with_expected_model(tmp_path, kind):
    art = EXAMPLES[kind]()
    out = tmp_path / "a.json"
    write_artifact(out, art)
    assert read_artifact(out, type(art)).kind == kind
