"""Writing a beliefs artifact fast: the per-frame arrays on one line each.

``json.dumps(..., indent=2)`` runs CPython's pure-Python encoder and puts every float
on its own line; the belief history of 100 components x 1,000 frames (200,000 floats)
then takes seconds. Here the long arrays are encoded by the C encoder on one line and
spliced into the indented document: the same JSON value, deterministic, ~20x faster.
YAML output goes through the ordinary writer.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

_MARK = re.compile(r'"\\u0000(\d+)\\u0000"')


def beliefs_json(artifact) -> str:
    """The artifact as indented JSON with the ``probability``, ``log_odds`` and ``times`` arrays inline."""
    doc = artifact.model_dump(mode="json", exclude_none=False, by_alias=True)
    arrays: list[str] = []

    def inline(values) -> str:
        arrays.append(json.dumps(values, allow_nan=False))
        return f"\x00{len(arrays) - 1}\x00"

    data = doc["data"]
    for comp in data["components"]:
        comp["probability"] = inline(comp["probability"])
        comp["log_odds"] = inline(comp["log_odds"])
    data["times"] = inline(data["times"])
    text = json.dumps(doc, indent=2, ensure_ascii=False, allow_nan=False)
    return _MARK.sub(lambda m: arrays[int(m.group(1))], text) + "\n"


def write_beliefs(path: str | Path, artifact, fmt: str | None = None) -> None:
    """Write a Beliefs artifact atomically (JSON fast path, else ``write_artifact``)."""
    from maintplan_cli.artifacts.io import atomic_write_text, format_of, producer, resolve_input, write_artifact

    if format_of(path, fmt) != "json":
        write_artifact(path, artifact, fmt=fmt)
        return
    if artifact.producer is None:
        artifact = artifact.model_copy(update={"producer": producer()})
    forbid = [resolve_input(path, ref) for ref in artifact.inputs if ref.path != "-"]
    atomic_write_text(path, beliefs_json(artifact), forbid=forbid)
