"""Which model reads which ``kind``.

Each stage adds one line here: ``kind -> "module:Class"``. Imports are lazy so that
``maintplan --help`` never pays for a stage it does not run.
"""

from __future__ import annotations

import importlib

from pydantic import BaseModel

KINDS: dict[str, str] = {
    # kind                       module:class (schema v1)
    "maintplan.assembly": "maintplan_cli.artifacts.assembly:Assembly",
    "maintplan.relgraph": "maintplan_cli.artifacts.relgraph:RelGraph",
    "maintplan.mpset": "maintplan_cli.artifacts.mpset:MPSet",
    "maintplan.kb": "maintplan_cli.artifacts.kb:KB",
    "maintplan.detections": "maintplan_cli.artifacts.detections:Detections",
    "maintplan.beliefs": "maintplan_cli.artifacts.beliefs:Beliefs",
    "maintplan.sequence": "maintplan_cli.artifacts.sequence:Sequence",
    "maintplan.costmatrix": "maintplan_cli.artifacts.sequence:CostMatrix",
    "maintplan.scene": "maintplan_cli.artifacts.scene:Scene",
    "maintplan.voxelmap": "maintplan_cli.artifacts.voxelmap:VoxelMap",
    "maintplan.asdmap": "maintplan_cli.artifacts.asdmap:ASDMap",
    "maintplan.paths": "maintplan_cli.artifacts.paths:Paths",
    "maintplan.trace": "maintplan_cli.artifacts.trace:Trace",
    "maintplan.runconfig": "maintplan_cli.artifacts.runconfig:RunConfig",
}


def known_kinds() -> list[str]:
    return sorted(KINDS)


def model_for(kind: str) -> type[BaseModel]:
    """The pydantic model of ``kind``; KeyError when the kind is unknown."""
    module, _, cls = KINDS[kind].partition(":")
    return getattr(importlib.import_module(module), cls)
