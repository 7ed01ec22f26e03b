"""Datasets for ``maintplan batch``: finding assemblies in a folder, and generating them.

A dataset is a folder whose sub-folders each hold one assembly: either a relational
model (a YAML/JSON file of kind ``maintplan.assembly``, ``assembly.yaml`` preferred) or
top-level mesh files, one per part in assembled pose (relgraph then derives the model).
A mesh folder may say its unit in an ``assembly.json`` with ``unit_to_mm`` (as
../shared/data/assemblies does). Every other sub-folder is skipped and listed with
the reason. A ``batch.yaml`` in the dataset root or in a sub-folder sets targets and
stage options (:class:`BatchConfig`).
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from pydantic import Field

from maintplan_cli.artifacts.envelope import Strict
from maintplan_cli.errors import InputError
from maintplan_cli.pipeline.config import MESH_SUFFIXES, component_ids

MODEL_NAMES = ("assembly.yaml", "assembly.yml", "assembly.json")
CONFIG_NAME = "batch.yaml"
NO_TARGET = "-"  # the row of an assembly whose components could not be read
_UNITS = {1.0: "mm", 10.0: "cm", 1000.0: "m"}


class BatchConfig(Strict):
    """``batch.yaml``: dataset-wide (root) or per assembly (its folder; overrides the root's keys)."""

    targets: list[str] | None = Field(default=None, description="targets to try; default: every component")
    max_targets: int | None = Field(default=None, ge=1, description="at most this many targets per assembly, "
                                    "drawn with the job's seed (scale tests)")
    scene: str | None = Field(default=None, description="scene file for the scene stages, relative to batch.yaml")
    options: dict[str, dict[str, Any]] = Field(default_factory=dict, description="stage -> long options")
    assemblies: dict[str, BatchConfig] = Field(default_factory=dict, description="root only: per-folder overrides")


BatchConfig.model_rebuild()


@dataclass
class Entry:
    """One assembly of the dataset."""

    name: str  # the sub-folder's name
    path: Path  # the model file or the mesh folder
    kind: str  # "model" | "meshes"
    unit: str | None = None  # --unit for mesh folders, from assembly.json
    targets: list[str] = field(default_factory=list)
    scene: Path | None = None
    options: dict[str, dict[str, Any]] = field(default_factory=dict)


def _is_model(path: Path) -> bool:
    try:
        head = path.read_text(encoding="utf-8", errors="replace")[:4096]
    except OSError:
        return False
    return "maintplan.assembly" in head


def _mesh_unit(folder: Path) -> str | None:
    meta = folder / "assembly.json"
    if not meta.exists() or _is_model(meta):
        return None
    try:
        doc = json.loads(meta.read_text(encoding="utf-8"))
        return _UNITS.get(float(doc.get("unit_to_mm")))
    except (ValueError, TypeError, AttributeError):
        return None


def _load_config(path: Path) -> BatchConfig:
    from maintplan_cli.artifacts.io import load_document, validate_document

    return validate_document(load_document(path, "yaml"), BatchConfig, str(path))


def _merge(base: BatchConfig, over: BatchConfig | None, folder: Path, root: Path):
    """(targets, scene, options, max_targets) of one folder: the root's, overridden by the folder's."""
    targets, scene, options = base.targets, (root / base.scene).resolve() if base.scene else None, dict(base.options)
    limit = base.max_targets
    if over is not None:
        if over.max_targets is not None:
            limit = over.max_targets
        if over.targets is not None:
            targets = over.targets
        if over.scene is not None:
            scene = (folder / over.scene).resolve()
        for k, v in over.options.items():
            options[k] = {**options.get(k, {}), **v}
    return targets, scene, options, limit


def discover(root: Path, config: Path | None = None, *, seed: int = 0,
             max_targets: int | None = None) -> tuple[list[Entry], list[tuple[str, str]]]:
    """(assemblies found, [(folder, why skipped)]), both sorted by name.

    ``max_targets`` (or the config's) keeps that many targets per assembly, drawn with
    the job's seed so the choice does not depend on the order of discovery.
    """
    root = Path(root).resolve()
    config = Path(config).resolve() if config is not None else None
    if not root.is_dir():
        raise InputError(f"{root}: not a folder (give the dataset folder)")
    cfg_file = config or (root / CONFIG_NAME if (root / CONFIG_NAME).exists() else None)
    base = _load_config(cfg_file) if cfg_file else BatchConfig()
    cfg_root = cfg_file.parent if cfg_file else root
    found: list[Entry] = []
    skipped: list[tuple[str, str]] = []
    for sub in sorted(p for p in root.iterdir() if p.is_dir()):
        if sub.name.startswith((".", "__")):
            continue
        model = next((sub / n for n in MODEL_NAMES if (sub / n).exists() and _is_model(sub / n)), None)
        if model is None:
            model = next((p for p in sorted(sub.glob("*.y*ml")) + sorted(sub.glob("*.json")) if _is_model(p)), None)
        meshes = [p for p in sub.iterdir() if p.is_file() and p.suffix.lower() in MESH_SUFFIXES]
        if model is not None:
            entry = Entry(sub.name, model, "model")
        elif meshes:
            entry = Entry(sub.name, sub, "meshes", unit=_mesh_unit(sub))
        else:
            skipped.append((sub.name, "no maintplan.assembly model and no top-level mesh files"))
            continue
        local = _load_config(sub / CONFIG_NAME) if (sub / CONFIG_NAME).exists() else base.assemblies.get(sub.name)
        targets, entry.scene, entry.options, limit = _merge(base, local, sub, cfg_root)
        limit = max_targets or limit
        try:
            ids = component_ids(entry.path)
        except InputError:  # a broken model is a failed job (relgraph says why), not a failed batch
            ids = []
        entry.targets = list(targets) if targets is not None else ids
        if limit is not None and len(entry.targets) > limit:
            import numpy as np

            from maintplan_cli.pipeline.batch import job_seed

            pick = np.random.default_rng(job_seed(seed, sub.name)).choice(len(entry.targets), limit, replace=False)
            entry.targets = [entry.targets[i] for i in sorted(pick)]
        if not entry.targets:
            entry.targets = [NO_TARGET]  # one row that records why the assembly gave no targets
        found.append(entry)
    return found, skipped


def generate(root: Path, n: int, seed: int, size: int | tuple[int, int] = (4, 12)) -> list[Path]:
    """Write ``n`` synthetic assemblies (relgraph's generator, seeded) as ``root/gen_XXXXX/assembly.json``.

    JSON rather than YAML: a thousand models are read back by the batch, and JSON parses
    about 20x faster than the duplicate-key-checking YAML loader.
    """
    import numpy as np

    from maintplan_cli.artifacts.assembly import Assembly, AssemblyData
    from maintplan_cli.artifacts.io import write_artifact

    try:
        from maintplan_cli.relgraph.generator import generate_assembly
    except ImportError:
        raise InputError("--generate: this maintplan has no assembly generator (maintplan_cli.relgraph.generator)") from None
    root.mkdir(parents=True, exist_ok=True)
    if any(root.iterdir()):
        raise InputError(f"{root}: not empty; --generate writes a new dataset (choose an empty folder)")
    rng = np.random.default_rng(seed)
    lo, hi = (size, size) if isinstance(size, int) else size
    written = []
    for i in range(n):
        k = int(rng.integers(lo, hi + 1))
        made = generate_assembly(k, rng)
        if isinstance(made, Assembly):
            art = made
        elif isinstance(made, AssemblyData):
            art = Assembly(data=made)
        else:
            art = Assembly.model_validate({"kind": "maintplan.assembly", "schema_version": 1, "data": made})
        folder = root / f"gen_{i:05d}"
        folder.mkdir()
        write_artifact(folder / "assembly.json", art.model_copy(update={"params": {"seed": seed, "index": i}}))
        written.append(folder)
    return written
