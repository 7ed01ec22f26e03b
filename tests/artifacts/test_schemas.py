"""schemas/ is current: `make schemas` writes what the models say."""

from __future__ import annotations

from maintplan_cli.artifacts import registry, schemas
from tests.conftest import REPO


def test_schemas_are_current():
    folder = REPO / "schemas"
    expected = {schemas.file_name(k): schemas.schema_text(k) for k in registry.known_kinds()}
    present = {p.name: p.read_text() for p in folder.glob("*.json")}
    stale = sorted(n for n in expected if present.get(n) != expected[n])
    extra = sorted(set(present) - set(expected))
    assert not stale and not extra, f"run `make schemas` (stale: {stale}, extra: {extra})"
