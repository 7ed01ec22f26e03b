"""The envelope every maintplan artifact shares.

Top-level keys: ``kind``, ``schema_version``, ``producer``, ``inputs``, ``params``,
``data`` and ``timing``. Hand-written inputs (assembly model, scene, knowledge base,
run config, detections) need only ``kind``, ``schema_version`` and ``data``.
``timing`` is the only part allowed to differ between two runs with the same inputs
and seed.
"""

from __future__ import annotations

from typing import Any, Generic, TypeVar

from pydantic import BaseModel, ConfigDict, Field

D = TypeVar("D", bound=BaseModel)


class Strict(BaseModel):
    """Base for every model in an artifact: unknown keys and NaN/inf are errors."""

    # ser_json_inf_nan="constants": a NaN that slipped past validation is written as the bare token
    # NaN (not silently as null), so the writer's check in io.dump_text refuses the artifact
    model_config = ConfigDict(extra="forbid", allow_inf_nan=False, populate_by_name=True, ser_json_inf_nan="constants")


class Producer(Strict):
    name: str = Field(description="tool that wrote the artifact")
    version: str = Field(description="its version")


class InputRef(Strict):
    path: str = Field(description="path of the input, relative to the artifact's folder")
    sha256: str = Field(description="sha256 of the input's bytes when it was read")
    role: str | None = Field(default=None, description="what the input was used for")


class Envelope(Strict, Generic[D]):
    """Generic envelope; each kind subclasses it with ``kind``/``schema_version`` literals."""

    kind: str
    schema_version: int
    producer: Producer | None = None
    inputs: list[InputRef] = Field(default_factory=list)
    params: dict[str, Any] = Field(default_factory=dict)
    data: D
    timing: dict[str, float] = Field(default_factory=dict)
