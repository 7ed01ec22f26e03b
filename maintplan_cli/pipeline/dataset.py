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
import os
from collections.abc import Iterator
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


def _head(path: Path) -> str | None:
    try:
        with open(path, encoding="utf-8", errors="replace") as fh:
            return fh.read()
    except OSError:
        return None


def _is_model(path: Path) -> bool:
    head = _head(path)
    return head is not None and "maintplan.assembly" in head[:4096]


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
    skipped: list[tuple[str, str]] = []
    found = list(scan(root, config, seed=seed, max_targets=max_targets, skipped=skipped))
    return found, skipped


def scan(root: Path, config: Path | None = None, *, seed: int = 0, max_targets: int | None = None,
         skipped: list[tuple[str, str]] | None = None) -> Scan:
    """:func:`discover` as a stream: the entries one by one, in name order.

    The folder and the dataset-wide ``batch.yaml`` are checked before this returns (a bad
    one raises at once); each sub-folder is read only when the next entry is asked for,
    so a batch can run its first jobs while the rest of the dataset is still being read.
    Skipped folders are appended to ``skipped`` as they are met.
    """
    root = Path(root).resolve()
    config = Path(config).resolve() if config is not None else None
    if not root.is_dir():
        raise InputError(f"{root}: not a folder (give the dataset folder)")
    cfg_file = config or (root / CONFIG_NAME if (root / CONFIG_NAME).exists() else None)
    base = _load_config(cfg_file) if cfg_file else BatchConfig()
    cfg_root = cfg_file.parent if cfg_file else root
    # one listing per folder and one read per model: the scan is the batch's serial part, and
    # pathlib's per-call stat()s would dominate it on a large dataset
    subs = sorted(d.name for d in os.scandir(root) if d.is_dir() and not d.name.startswith((".", "__")))
    return Scan(_entries(root, subs, base, cfg_root, seed, max_targets, skipped if skipped is not None else []),
                len(subs))


class Scan:
    """The entries of :func:`scan` (iterate once) and how many sub-folders there are to read."""

    def __init__(self, entries: Iterator[Entry], folders: int) -> None:
        self._entries = entries
        self.folders = folders

    def __iter__(self) -> Iterator[Entry]:
        return self._entries


def _entries(root: Path, subs: list[str], base: BatchConfig, cfg_root: Path, seed: int, max_targets: int | None,
             skipped: list[tuple[str, str]]) -> Iterator[Entry]:
    for name in subs:
        sub = root / name
        files = sorted(f.name for f in os.scandir(sub) if f.is_file())
        model, text = None, None
        ordered = [n for n in MODEL_NAMES if n in files] + [
            f for ext in (".yaml", ".yml", ".json") for f in files if f not in MODEL_NAMES and f.endswith(ext)]
        for cand in ordered:
            head = _head(sub / cand)
            if head is not None and "maintplan.assembly" in head[:4096]:
                model, text = sub / cand, head
                break
        meshes = [f for f in files if os.path.splitext(f)[1].lower() in MESH_SUFFIXES]
        if model is None:
            # an assembly.yaml that is no model (wrong kind, junk, another encoding) is the job's
            # model all the same: its job fails with relgraph's reason instead of the meshes beside
            # it silently standing in (assembly.json may be a mesh folder's unit note)
            broken = [n for n in MODEL_NAMES if n in files and (n != "assembly.json" or _mesh_unit(sub) is None)]
            if broken:
                model, text = sub / broken[0], None
        if model is not None:
            entry = Entry(name, model, "model")
        elif meshes:
            entry = Entry(name, sub, "meshes", unit=_mesh_unit(sub))
        else:
            skipped.append((name, "no maintplan.assembly model and no top-level mesh files"))
            continue
        local = _load_config(sub / CONFIG_NAME) if CONFIG_NAME in files else base.assemblies.get(name)
        targets, entry.scene, entry.options, limit = _merge(base, local, sub, cfg_root)
        limit = max_targets or limit
        try:
            ids = component_ids(entry.path, text)
        except InputError:  # a broken model is a failed job (relgraph says why), not a failed batch
            ids = []
        entry.targets = list(targets) if targets is not None else ids
        if limit is not None and len(entry.targets) > limit:
            import numpy as np

            from maintplan_cli.pipeline.batch import job_seed

            pick = np.random.default_rng(job_seed(seed, name)).choice(len(entry.targets), limit, replace=False)
            entry.targets = [entry.targets[i] for i in sorted(pick)]
        if not entry.targets:
            entry.targets = [NO_TARGET]  # one row that records why the assembly gave no targets
        yield entry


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
