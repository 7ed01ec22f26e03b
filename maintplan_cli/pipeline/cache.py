"""Skipping unchanged stages: file hashes, stage keys and the run manifest.

A stage is skipped when (1) its key, the sha256 of its command line and of every file
the command line names, equals the key recorded when it last succeeded, (2) its
output still has the hash recorded then, and (3) every input the output artifact
itself records (``inputs``: path + sha256, written by the stage) still has that hash.
(3) catches files a stage reads indirectly, such as the meshes an assembly model or a
scene names. The manifest is ``OUTDIR/.maintplan-run.json``; only stages that
succeeded are in it, so a failed or interrupted stage reruns and the ones before it
do not.
"""

from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path
from typing import Any

MANIFEST = ".maintplan-run.json"


class Hasher:
    """sha256 of files and folders, memoised on (path, size, mtime) within a run."""

    def __init__(self) -> None:
        self._memo: dict[tuple[str, int, int], str] = {}

    def file(self, path: Path) -> str:
        st = path.stat()
        key = (str(path), st.st_size, st.st_mtime_ns)
        hit = self._memo.get(key)
        if hit is None:
            h = hashlib.sha256()
            with open(path, "rb") as fh:
                for chunk in iter(lambda: fh.read(1 << 20), b""):
                    h.update(chunk)
            hit = self._memo[key] = h.hexdigest()
        return hit

    def path(self, path: Path) -> str:
        """A file's sha256; for a folder, the hash of its top-level files' names and hashes."""
        if path.is_dir():
            h = hashlib.sha256()
            for child in sorted(p for p in path.iterdir() if p.is_file() and not p.name.startswith(".")):
                h.update(child.name.encode() + b"\0" + self.file(child).encode() + b"\n")
            return "dir:" + h.hexdigest()
        return self.file(path)


_FINGERPRINT: list[str] = []


def code_fingerprint() -> str:
    """maintplan's version plus a digest of its source files' names, sizes and mtimes.

    An edited or upgraded stage reruns even when the version string is unchanged (as in a
    development checkout). Only ``stat`` calls: about a millisecond for the package.
    """
    if not _FINGERPRINT:
        from maintplan_cli import __version__

        root = str(Path(__file__).resolve().parents[1])
        h = hashlib.sha256(__version__.encode())
        for folder, dirs, files in os.walk(root):
            dirs[:] = sorted(d for d in dirs if d != "__pycache__")
            for name in sorted(files):
                if name.endswith((".py", ".yaml", ".json", ".g4")):
                    st = os.stat(os.path.join(folder, name))
                    h.update(f"{folder[len(root):]}/{name}:{st.st_size}:{st.st_mtime_ns}\n".encode())
        _FINGERPRINT.append(f"{__version__}+{h.hexdigest()[:16]}")
    return _FINGERPRINT[0]


def stage_key(argv: list[str], inputs: dict[str, str], version: str) -> str:
    """The identity of one stage invocation: its command line, input hashes and maintplan version."""
    doc = {"argv": argv, "inputs": dict(sorted(inputs.items())), "version": version}
    return hashlib.sha256(json.dumps(doc, sort_keys=True).encode()).hexdigest()


def recorded_inputs(artifact: Path) -> dict[str, str]:
    """Absolute path -> sha256 of the inputs an artifact records (empty for non-JSON/YAML outputs).

    Parsed with ``json``/``yaml`` only (no model validation), so a skipped stage costs
    a read, not an import of its library.
    """
    suffix = artifact.suffix.lower()
    try:
        if suffix == ".json":
            with open(artifact, encoding="utf-8") as fh:
                doc = json.load(fh)
        elif suffix in (".yaml", ".yml"):
            import yaml

            with open(artifact, encoding="utf-8") as fh:
                doc = yaml.safe_load(fh)
        else:
            return {}
    except (OSError, ValueError):
        return {}
    out: dict[str, str] = {}
    if not isinstance(doc, dict):
        return out
    for ref in doc.get("inputs") or []:
        if not isinstance(ref, dict) or ref.get("path") in (None, "-") or not ref.get("sha256"):
            continue
        out[str((artifact.parent / ref["path"]).resolve())] = str(ref["sha256"])
    return out


class Manifest:
    """What each successful stage of a run folder was made from."""

    def __init__(self, outdir: Path) -> None:
        self.file = outdir / MANIFEST
        self.stages: dict[str, dict[str, Any]] = {}
        if self.file.exists():
            try:
                doc = json.loads(self.file.read_text(encoding="utf-8"))
                if isinstance(doc, dict) and isinstance(doc.get("stages"), dict):
                    self.stages = doc["stages"]
            except (OSError, ValueError):
                self.stages = {}  # a damaged manifest only costs a rerun

    def is_current(self, name: str, key: str, output: Path, hasher: Hasher) -> bool:
        entry = self.stages.get(name)
        if not entry or entry.get("key") != key or not output.exists():
            return False
        if hasher.path(output) != entry.get("output_sha256"):
            return False
        for path, sha in (entry.get("recorded_inputs") or {}).items():
            p = Path(path)
            if not p.exists() or hasher.path(p) != sha:
                return False
        return True

    def record(self, name: str, key: str, output: Path, hasher: Hasher, summary: dict[str, Any]) -> None:
        entry = {
            "key": key,
            "output": output.name,
            "output_sha256": hasher.path(output),
            "recorded_inputs": recorded_inputs(output),
            "summary": summary,
        }
        self._update(name, entry)

    def forget(self, name: str) -> None:
        if name in self.stages:
            self._update(name, None)

    def _update(self, name: str, entry: dict[str, Any] | None) -> None:
        """Read-modify-write under a lock: ``make -j`` runs several stages of one folder at once."""
        import fcntl

        from maintplan_cli.artifacts.io import atomic_write_text

        with open(self.file.with_name(self.file.name + ".lock"), "a") as lock:
            fcntl.flock(lock, fcntl.LOCK_EX)
            try:
                self.stages = Manifest(self.file.parent).stages
                if entry is None:
                    self.stages.pop(name, None)
                else:
                    self.stages[name] = entry
                text = json.dumps({"stages": self.stages}, indent=2, sort_keys=True) + "\n"
                atomic_write_text(self.file, text)
            finally:
                fcntl.flock(lock, fcntl.LOCK_UN)


def relative_argv(argv: list[str], outdir: Path) -> list[str]:
    """Command line with paths written relative to OUTDIR, so a key survives a moved checkout."""
    out = []
    for tok in argv:
        if os.path.isabs(tok):
            out.append(os.path.relpath(tok, outdir))
        else:
            out.append(tok)
    return out
