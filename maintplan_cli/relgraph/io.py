"""Inputs of the relgraph stage: a relational model file or a folder of part meshes.

``load_model`` returns the model plus, on demand, each component's mesh in the
assembly frame (metres), resolved relative to the model file. For a folder, the
top-level mesh files are the parts (id = file stem) and the model is derived by
``relgraph.contacts.extract_assembly``.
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


def load_model(
    path: Path, *, unit: str | None = None, warn: Callable[[str], None] | None = None, tol=None, rng=None
) -> LoadedModel:
    """Read a ``maintplan.assembly`` model (YAML or JSON), or derive one from a mesh folder."""
    from maintplan_cli.artifacts.assembly import Assembly
    from maintplan_cli.artifacts.io import read_artifact

    p = Path(path)
    if p.is_dir():
        return load_mesh_folder(p, unit=unit, warn=warn, tol=tol, rng=rng)
    art = read_artifact(p, Assembly)
    files = [p]
    for i, c in enumerate(art.data.components):
        if c.mesh is None:
            continue
        if not (p.parent / c.mesh).is_file():
            raise InputError(
                f"{p}: components[{i}].mesh: {c.mesh} not found next to the model (fix the path or remove mesh:)"
            )
        files.append(p.parent / c.mesh)
    return LoadedModel(assembly=art.data, base_dir=p.parent, input_files=files)


def mesh_files(folder: Path) -> list[Path]:
    """The folder's top-level part meshes, sorted by name (STEP too when cascadio is installed)."""
    from maintplan_cli.geometry.meshes import MESH_SUFFIXES, STEP_SUFFIXES, step_supported

    ok = MESH_SUFFIXES + (STEP_SUFFIXES if step_supported() else ())
    return sorted(f for f in folder.iterdir() if f.is_file() and f.suffix.lower() in ok)


def load_mesh_folder(
    folder: Path, *, unit: str | None = None, warn: Callable[[str], None] | None = None, rng=None, tol=None
) -> LoadedModel:
    """Load every part mesh of ``folder`` and derive the relational model from contacts."""
    import numpy as np

    from maintplan_cli.geometry.meshes import UNITS, guess_unit, load_mesh
    from maintplan_cli.relgraph.contacts import extract_assembly

    files = mesh_files(folder)
    steps = [f for f in folder.iterdir() if f.suffix.lower() in (".step", ".stp")]
    if not files:
        hint = " (STEP files need `pip install maintplan[step]`, or convert them to STL/OBJ/GLB)" if steps else ""
        raise InputError(f"{folder}: no STL/OBJ/GLB/PLY part meshes at the top level{hint}")
    stems = [f.stem for f in files]
    dup = sorted({s for s in stems if stems.count(s) > 1})
    if dup:
        raise InputError(f"{folder}: two mesh files share the part id {dup[0]!r} (rename one)")
    raw = {f.stem: load_mesh(f, 1.0, where=str(f)) for f in files}
    extent = max(float(np.max(m.extents)) for m in raw.values())
    if unit is None:
        unit = guess_unit(extent)
        if warn is not None and (extent > 5.0 or 0.5 < extent <= 5.0):
            warn(
                f"{folder}: no --unit given; the largest part spans {extent:.4g} units, "
                f"read as {unit} (pass --unit mm|cm|m to be sure)"
            )
    scale = UNITS[unit]
    meshes = {k: m.copy() for k, m in raw.items()}
    for m in meshes.values():
        m.apply_scale(scale)
    asm = extract_assembly(
        meshes,
        name=folder.resolve().name,
        unit_to_m=scale,
        mesh_paths={f.stem: f.name for f in files},
        rng=rng,
        **({"tol": tol} if tol is not None else {}),
    )
    loaded = LoadedModel(assembly=asm, base_dir=folder, from_meshes=True, unit=unit, input_files=list(files))
    loaded._meshes = meshes
    return loaded


def write_model(path: Path, loaded: LoadedModel, fmt: str | None = None) -> None:
    """``--emit-model``: the derived model with mesh paths relative to ``path``."""
    import os

    from maintplan_cli.artifacts.assembly import Assembly
    from maintplan_cli.artifacts.io import refs, write_artifact

    out_dir = Path(path).resolve().parent
    comps = []
    for c in loaded.assembly.components:
        if c.mesh is not None:
            rel = os.path.relpath((loaded.base_dir / c.mesh).resolve(), out_dir)
            c = c.model_copy(update={"mesh": Path(rel).as_posix()})
        comps.append(c)
    data = loaded.assembly.model_copy(update={"components": comps})
    art = Assembly(data=data, inputs=refs(path, *loaded.input_files), params={"unit": loaded.unit})
    write_artifact(path, art, fmt=fmt)
