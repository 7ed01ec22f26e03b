"""Inputs of the relgraph stage: a relational model file (or, later, a mesh folder).

``load_model`` returns the model plus, on demand, each component's mesh in the
assembly frame (metres), resolved relative to the model file.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

from maintplan_cli.artifacts.assembly import AssemblyData
from maintplan_cli.errors import InputError


@dataclass
class LoadedModel:
    """A model ready for Algorithm 1 and where its meshes live.

    Attributes
    ----------
    assembly : the relational model (derived from contacts for a mesh folder)
    base_dir : folder that mesh paths are relative to
    from_meshes : the model was derived from a mesh folder
    unit : unit of the mesh files (``mm``, ``cm``, ``m``)
    input_files : files recorded as the artifact's inputs
    """

    assembly: AssemblyData
    base_dir: Path
    from_meshes: bool = False
    unit: str = "m"
    input_files: list[Path] = field(default_factory=list)
    _meshes: dict | None = None

    @property
    def meshes(self) -> dict:
        """id -> ``trimesh.Trimesh`` in the assembly frame, metres (components without a mesh are left out)."""
        if self._meshes is None:
            self._meshes = component_meshes(self.assembly, self.base_dir)
        return self._meshes


def component_meshes(assembly: AssemblyData, base_dir: Path) -> dict:
    """Load every component's mesh, scaled by ``unit_to_m`` and moved by its pose."""
    from maintplan_cli.geometry.meshes import load_mesh, posed

    out = {}
    for i, c in enumerate(assembly.components):
        if c.mesh is None:
            continue
        mesh = load_mesh(base_dir / c.mesh, scale=assembly.unit_to_m, where=f"components[{i}].mesh {c.mesh}")
        out[c.id] = posed(mesh, None if c.pose is None else c.pose.matrix())
    return out


def load_model(path: Path, *, unit: str | None = None, warn: Callable[[str], None] | None = None) -> LoadedModel:
    """Read a ``maintplan.assembly`` model (YAML or JSON)."""
    from maintplan_cli.artifacts.assembly import Assembly
    from maintplan_cli.artifacts.io import read_artifact

    p = Path(path)
    if p.is_dir():
        raise InputError(f"{p}: is a folder; give its assembly.yaml (mesh-folder input is not available yet)")
    art = read_artifact(p, Assembly)
    files = [p]
    for c in art.data.components:
        if c.mesh is not None and (p.parent / c.mesh).is_file():
            files.append(p.parent / c.mesh)
    return LoadedModel(assembly=art.data, base_dir=p.parent, input_files=files)
