"""What a program refers to outside itself: the artifacts named in its header.

Header paths are relative to the program file's folder. Each artifact is read once
per (path, size, mtime) and cached, so re-checking an edited program costs only the
parse. The checker turns any failure into an issue at the string token that names
the file.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from maintplan_cli.errors import MaintplanError

#: header key -> artifact kind read from it
KIND_OF = {
    "assembly": "maintplan.assembly",
    "relgraph": "maintplan.relgraph",
    "mpset": "maintplan.mpset",
    "beliefs": "maintplan.beliefs",
    "paths": "maintplan.paths",
    "scene": "maintplan.scene",
}
MESH_SUFFIXES = (".stl", ".obj", ".ply", ".off", ".glb", ".gltf", ".step", ".stp", ".3mf", ".dae")

_CACHE: dict[tuple[str, str, int, int], object] = {}


def preload() -> None:
    """Import the artifact models a header can name (part of start-up, not of a check)."""
    from maintplan_cli.artifacts import io, registry  # noqa: F401 - io pulls in yaml

    for kind in KIND_OF.values():
        registry.model_for(kind)


def load_reference(path: Path, key: str):
    """The artifact named by header item ``key`` (or the mesh stems of an assembly folder).

    Raises
    ------
    MaintplanError
        Missing file, wrong kind, invalid content (one line).
    """
    from maintplan_cli.errors import InputError

    if not path.exists():
        raise InputError("no such file")
    if path.is_dir():
        if key != "assembly":
            raise InputError("is a folder, expected a file")
        stems = sorted(p.stem for p in path.iterdir() if p.suffix.lower() in MESH_SUFFIXES)
        if not stems:
            raise InputError("folder holds no mesh files")
        return stems
    st = path.stat()
    ck = (key, str(path.resolve()), st.st_size, st.st_mtime_ns)
    if ck in _CACHE:
        return _CACHE[ck]
    from maintplan_cli.artifacts import registry
    from maintplan_cli.artifacts.io import read_artifact

    art = read_artifact(path, registry.model_for(KIND_OF[key]))
    if len(_CACHE) > 64:
        _CACHE.clear()
    _CACHE[ck] = art
    return art


@dataclass
class Context:
    """Facts from the referenced artifacts that the checks and the interpreter need."""

    base_dir: Path
    files: dict[str, Path] = field(default_factory=dict)
    artifacts: dict[str, object] = field(default_factory=dict)
    components: set[str] | None = None  # assembly components (None: unknown, unchecked)
    sdof: dict[str, str] = field(default_factory=dict)  # relation graph: component -> sdof
    neighbours: dict[str, set[str]] = field(default_factory=dict)  # relation graph edges
    #: relation graph: component -> (mean disassembly direction, cone half-angle rad, rotation axis)
    spaces: dict[str, tuple] = field(default_factory=dict)
    beliefs: dict[str, float] | None = None  # component -> latest bel(C)
    paths: dict[str, object] | None = None  # path name -> PlannedPath
    placement: object | None = None  # assembly pose in the world (scene), geometry.poses.Pose

    def absorb(self, key: str, value) -> None:
        """Record what artifact ``key`` says."""
        self.artifacts[key] = value
        if key == "assembly":
            if isinstance(value, list):
                self.components = set(value)
            else:
                self.components = {c.id for c in value.data.components}
        elif key == "relgraph":
            self.sdof = {c.id: c.sdof for c in value.data.components}
            self.spaces = {c.id: (c.space.summary.mean_direction, c.space.summary.half_angle, c.rotation_axis)
                           for c in value.data.components}
            for e in value.data.connections:
                self.neighbours.setdefault(e.a, set()).add(e.b)
                self.neighbours.setdefault(e.b, set()).add(e.a)
            if self.components is None:
                self.components = {c.id for c in value.data.assembly.components}
        elif key == "beliefs":
            self.beliefs = {c.id: (c.probability[-1] if c.probability else 0.0) for c in value.data.components}
        elif key == "paths":
            self.paths = {p.name: p for p in value.data.paths}
        elif key == "scene":
            if value.data.assembly is not None:
                self.placement = value.data.assembly.pose


def describe_load_error(exc: MaintplanError, shown: str) -> str:
    """``shown: reason`` with the file's own name not repeated."""
    text = str(exc)
    for prefix in (f"{shown}: ",):
        if text.startswith(prefix):
            text = text[len(prefix):]
    return text
