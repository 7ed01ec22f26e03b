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
    unit : unit of the mesh files (``mm``, ``cm``, ``m``, ...)
    unit_reason : where the unit came from (``geometry.units.UnitChoice.reason``)
    clearance : radial clearance accepted between coaxial surfaces, m (mesh folders)
    input_files : files recorded as the artifact's inputs
    """

    assembly: AssemblyData
    base_dir: Path
    from_meshes: bool = False
    unit: str = "m"
    unit_reason: str = ""
    clearance: float | None = None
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
    path: Path,
    *,
    unit: str | None = None,
    warn: Callable[[str], None] | None = None,
    tol=None,
    rng=None,
    clearance: float | None = None,
) -> LoadedModel:
    """Read a ``maintplan.assembly`` model (YAML or JSON), or derive one from a mesh folder.

    ``unit`` (mm|cm|m) and ``clearance`` (m) apply to a mesh folder only; so does ``rng`` (the
    surface samples' generator, from the request's seed), which a mesh folder or STEP file needs.
    """
    from maintplan_cli.artifacts.assembly import Assembly
    from maintplan_cli.artifacts.io import read_artifact

    p = Path(path)
    if rng is None and (p.is_dir() or p.suffix.lower() in (".step", ".stp")):
        raise TypeError(f"load_model({p}): deriving a model samples the surfaces: pass rng (from the request's seed)")
    if p.is_dir():
        return load_mesh_folder(p, unit=unit, warn=warn, tol=tol, rng=rng, clearance=clearance)
    if p.suffix.lower() in (".step", ".stp"):
        from maintplan_cli.geometry.meshes import STEP_FIX, step_supported

        if not step_supported():
            raise InputError(f"{p}: reading STEP needs OpenCASCADE: {STEP_FIX}")
        from maintplan_cli.cad.model import load_step

        return load_step(p, unit=unit, warn=warn, tol=tol, rng=rng, clearance=clearance)
    art = read_artifact(p, Assembly)
    files = [p]
    for i, c in enumerate(art.data.components):
        if c.mesh is None:
            continue
        if not (p.parent / c.mesh.split("#", 1)[0]).is_file():
            raise InputError(
                f"{p}: components[{i}].mesh: {c.mesh} not found next to the model (fix the path or remove mesh:)"
            )
        files.append(p.parent / c.mesh.split("#", 1)[0])
    files = list(dict.fromkeys(files))
    return LoadedModel(assembly=art.data, base_dir=p.parent, input_files=files)


def mesh_files(folder: Path) -> list[Path]:
    """The folder's top-level part files (meshes and STEP), sorted by name.

    Every file with a part suffix is a part: one that cannot be read stops the run
    (a STEP file without the ``step`` extra included), it is never skipped.
    """
    from maintplan_cli.geometry.meshes import MESH_SUFFIXES, STEP_SUFFIXES

    ok = MESH_SUFFIXES + STEP_SUFFIXES
    return sorted(f for f in folder.iterdir() if f.is_file() and f.suffix.lower() in ok)


def load_part(path: Path, where: str | None = None):
    """One part file as a ``trimesh.Trimesh`` in its own units (STEP through OCP)."""
    from maintplan_cli.geometry.meshes import STEP_FIX, STEP_SUFFIXES, load_mesh, step_supported

    if path.suffix.lower() in STEP_SUFFIXES:
        if not step_supported():
            raise InputError(f"{where or path}: a STEP part, and reading STEP needs OpenCASCADE: {STEP_FIX}")
        from maintplan_cli.cad.step import step_part_mesh

        return step_part_mesh(path)
    return load_mesh(path, 1.0, where=where or str(path))


def load_mesh_folder(
    folder: Path,
    *,
    unit: str | None = None,
    warn: Callable[[str], None] | None = None,
    rng,
    tol=None,
    clearance: float | None = None,
) -> LoadedModel:
    """Load every part file of ``folder`` and derive the relational model from contacts.

    The unit comes from the files, an ``assembly.json``, ``unit`` or a guess, in that
    order (``geometry.units``); a guess and implausible part sizes are reported
    through ``warn``, parts kilometres long stop the run.
    """
    import numpy as np

    from maintplan_cli.geometry.tol import DEFAULT
    from maintplan_cli.geometry.units import check_sizes, check_unit_option, resolve_unit
    from maintplan_cli.relgraph.contacts import REF_SIZE, assembly_scale, extract_assembly

    check_unit_option(unit)
    files = mesh_files(folder)
    if not files:
        raise InputError(f"{folder}: no STL/OBJ/GLB/PLY/STEP part files at the top level")
    stems = [f.stem for f in files]
    dup = sorted({s for s in stems if stems.count(s) > 1})
    if dup:
        raise InputError(f"{folder}: two part files share the part id {dup[0]!r} (rename one)")
    raw = {f.stem: load_part(f) for f in files}
    choice = resolve_unit(files, folder, unit, lambda: max(float(np.max(m.extents)) for m in raw.values()))
    if choice.source == "guess" and warn is not None:
        warn(f"{folder}: {choice.reason}")
    scale = choice.to_m
    meshes = {k: m.copy() for k, m in raw.items()}
    for m in meshes.values():
        m.apply_scale(scale)
    from maintplan_cli.relgraph.surface import part_size

    for w in check_sizes({k: float(part_size(m)[0]) for k, m in meshes.items()}, str(folder), choice):
        if warn is not None:
            warn(w)
    tol = tol if tol is not None else DEFAULT
    if clearance is None:
        clearance = tol.radial_clearance * assembly_scale(meshes) / REF_SIZE
    asm = extract_assembly(
        meshes,
        name=folder.resolve().name,
        unit_to_m=scale,
        mesh_paths={f.stem: f.name for f in files},
        rng=rng,
        tol=tol,
        clearance=clearance,
    )
    loaded = LoadedModel(assembly=asm, base_dir=folder, from_meshes=True, unit=choice.unit,
                         unit_reason=choice.reason, clearance=clearance, input_files=list(files))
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
