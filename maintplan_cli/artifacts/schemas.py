"""JSON Schemas of the artifact kinds, written into ``schemas/<kind>.v<N>.json``."""

from __future__ import annotations

import json
from pathlib import Path

from maintplan_cli.artifacts import registry
from maintplan_cli.artifacts.io import atomic_write_text


def schema_text(kind: str) -> str:
    model = registry.model_for(kind)
    return json.dumps(model.model_json_schema(), indent=2, sort_keys=True) + "\n"


def file_name(kind: str) -> str:
    model = registry.model_for(kind)
    return f"{kind}.v{model.model_fields['schema_version'].default}.json"


def write_all(folder: Path) -> list[Path]:
    folder.mkdir(parents=True, exist_ok=True)
    written = []
    for kind in registry.known_kinds():
        p = folder / file_name(kind)
        atomic_write_text(p, schema_text(kind))
        written.append(p)
    return written
