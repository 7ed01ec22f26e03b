"""Reading, writing and validating artifacts.

Reading never trusts the file: every failure becomes an ``ArtifactError`` whose text
is one line, ``file: field.path: what is wrong (how to fix it)``. Writing is atomic
(temporary file beside the target, then ``os.replace``), never over one of the
artifact's own inputs, and deterministic (fixed key order, no timestamps outside
``timing``).
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import sys
import tempfile
from pathlib import Path
from typing import Any, TypeVar

import yaml
from pydantic import BaseModel, ValidationError

from maintplan_cli import TOOL_NAME, __version__
from maintplan_cli.artifacts import registry
from maintplan_cli.artifacts.envelope import InputRef, Producer
from maintplan_cli.errors import ArtifactError, InputError

M = TypeVar("M", bound=BaseModel)

STDIO = "-"


# --------------------------------------------------------------------------- paths
def display(path: str | Path) -> str:
    return "<stdin>" if str(path) == STDIO else str(path)


def format_of(path: str | Path, fmt: str | None = None) -> str:
    """``json`` or ``yaml`` (or ``text``), from ``fmt`` or the file extension."""
    if fmt:
        return fmt
    suffix = Path(str(path)).suffix.lower()
    if suffix in (".yaml", ".yml"):
        return "yaml"
    return "json"


def sha256_file(path: str | Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for chunk in iter(lambda: fh.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def refs(out: str | Path, *paths: str | Path | None, roles: list[str] | None = None) -> list[InputRef]:
    """InputRefs for ``paths`` relative to the folder of ``out`` (stdin is recorded as ``-``)."""
    base = Path.cwd() if str(out) == STDIO else Path(out).resolve().parent
    result = []
    for i, p in enumerate(paths):
        if p is None:
            continue
        role = roles[i] if roles and i < len(roles) else None
        if str(p) == STDIO:
            result.append(InputRef(path=STDIO, sha256="", role=role))
            continue
        rel = os.path.relpath(Path(p).resolve(), base)
        result.append(InputRef(path=Path(rel).as_posix(), sha256=sha256_file(p), role=role))
    return result


def resolve_input(artifact_path: str | Path, ref: InputRef) -> Path:
    """Where an input recorded in an artifact lives on disk."""
    base = Path.cwd() if str(artifact_path) == STDIO else Path(artifact_path).resolve().parent
    return (base / ref.path).resolve()


def check_inputs(artifact_path: str | Path, inputs: list[InputRef], *, roles: set[str] | None = None) -> None:
    """Raise when an input the artifact relies on is missing or has changed since."""
    for ref in inputs:
        if ref.path == STDIO or (roles is not None and ref.role not in roles):
            continue
        p = resolve_input(artifact_path, ref)
        if not p.exists():
            raise ArtifactError(f"{display(artifact_path)}: input {ref.path} is missing (regenerate the artifact)")
        if sha256_file(p) != ref.sha256:
            raise ArtifactError(
                f"{display(artifact_path)}: input {ref.path} changed since it was made (sha256 differs; rerun the stage)"
            )


# --------------------------------------------------------------------------- loading
# libyaml's C parser when PyYAML was built with it (about 10x faster on scenes and models);
# still a safe loader: only plain YAML types are constructed.
_BaseSafeLoader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


class _SafeLoader(_BaseSafeLoader):
    """Safe loader that refuses duplicate keys (a silent overwrite hides typos)."""


def _construct_mapping(loader: _SafeLoader, node: yaml.MappingNode, deep: bool = False) -> dict:
    loader.flatten_mapping(node)
    out: dict = {}
    for key_node, value_node in node.value:
        key = loader.construct_object(key_node, deep=deep)
        if key in out:
            mark = key_node.start_mark
            raise yaml.constructor.ConstructorError(
                None, None, f"duplicate key {key!r} at line {mark.line + 1}, column {mark.column + 1}", mark
            )
        out[key] = loader.construct_object(value_node, deep=deep)
    return out


_SafeLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_mapping)


def _reject_constant(name: str) -> float:
    raise ValueError(f"{name} is not a number (write a finite value)")


class _Overflow(Exception):
    """A JSON number literal that overflows to infinity (e.g. 1e400)."""


def _finite_float(literal: str) -> float:
    v = float(literal)
    if v - v != 0.0:  # inf; NaN has no literal form and the Infinity/NaN tokens are refused
        raise _Overflow
    return v


def _check_finite(doc: Any, where: str) -> None:
    bad = _nonfinite_path(doc)
    if bad:
        raise ArtifactError(f"{where}: {bad}: NaN or infinity is not allowed (write a finite number)")


def parse_text(text: str, fmt: str, where: str) -> Any:
    """Parse JSON or YAML text; errors name ``where`` and line:column; NaN/inf anywhere is an error."""
    try:
        return _parse_text(text, fmt, where)
    except RecursionError:
        raise ArtifactError(f"{where}: nested deeper than the reader allows ({sys.getrecursionlimit()} levels); "
                            "is this the right file?") from None


def _parse_text(text: str, fmt: str, where: str) -> Any:
    if fmt == "yaml":
        doc = _parse(text, fmt, where)
        _check_finite(doc, where)
        return doc
    # JSON: the parser itself refuses NaN/Infinity tokens and overflowing literals, a call per
    # float; a walk of the parsed document (1-3 ms per artifact) runs only to name the field
    try:
        return _parse(text, fmt, where)
    except _Overflow:
        _check_finite(json.loads(text), where)
        raise ArtifactError(f"{where}: a number overflows to infinity (write a finite number)") from None


def _parse(text: str, fmt: str, where: str) -> Any:
    if fmt == "yaml":
        try:
            return yaml.load(text, Loader=_SafeLoader)  # noqa: S506 - a SafeLoader subclass
        except yaml.YAMLError as exc:
            mark = getattr(exc, "problem_mark", None)
            loc = f":{mark.line + 1}:{mark.column + 1}" if mark is not None else ""
            problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
            raise ArtifactError(f"{where}{loc}: invalid YAML: {problem} (fix the syntax there)") from None
    try:
        return json.loads(text, parse_constant=_reject_constant, parse_float=_finite_float)
    except json.JSONDecodeError as exc:
        raise ArtifactError(
            f"{where}:{exc.lineno}:{exc.colno}: invalid JSON: {exc.msg} (the file may be truncated or hand-edited)"
        ) from None
    except ValueError as exc:
        raise ArtifactError(f"{where}: invalid JSON: {exc}") from None


def load_document(path: str | Path, fmt: str | None = None) -> Any:
    """Read a JSON or YAML document (``-`` = stdin); format from ``fmt`` or the extension.

    From stdin, JSON is tried first, then YAML.
    """
    where = display(path)
    if str(path) == STDIO:
        text = sys.stdin.read()
        if fmt is None:
            stripped = text.lstrip()
            fmt = "json" if stripped.startswith(("{", "[")) else "yaml"
    else:
        p = Path(path)
        if not p.exists():
            raise InputError(f"{where}: no such file (check the path)")
        if p.is_dir():
            raise InputError(f"{where}: is a folder, expected a file")
        try:
            text = p.read_text(encoding="utf-8")
        except UnicodeDecodeError as exc:
            raise ArtifactError(f"{where}: not UTF-8 text (byte {exc.start}); is this the right file?") from None
    if not text.strip():
        raise ArtifactError(f"{where}: file is empty (expected a {format_of(path, fmt).upper()} document)")
    return parse_text(text, format_of(path, fmt), where)


def _nonfinite_path(obj: Any, path: str = "") -> str | None:
    """Path of the first NaN/inf float anywhere in a parsed document."""
    if isinstance(obj, float):
        return path or "<root>" if not math.isfinite(obj) else None
    if isinstance(obj, dict):
        for k, v in obj.items():
            found = _nonfinite_path(v, f"{path}.{k}" if path else str(k))
            if found:
                return found
    elif isinstance(obj, list):
        for i, v in enumerate(obj):
            found = _nonfinite_path(v, f"{path}[{i}]")
            if found:
                return found
    return None


def _loc(loc: tuple) -> str:
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += f".{part}" if out else str(part)
    return out or "<root>"


_HINTS = {
    "missing": "add it",
    "extra_forbidden": "remove it or check its spelling",
    "literal_error": "use one of the allowed values",
    "finite_number": "write a finite number",
}


def _fields_at(model: Any, loc: tuple) -> list[str]:
    """The field names of the model found by following ``loc`` from ``model`` (through
    Optional, list and dict annotations), or [] where the path leaves the models."""
    import typing

    def models_in(ann):
        if isinstance(ann, type) and issubclass(ann, BaseModel):
            return [ann]
        return [m for a in typing.get_args(ann) for m in models_in(a)]

    cls = model
    for part in loc:
        if isinstance(part, int) or cls is None:
            continue
        field = getattr(cls, "model_fields", {}).get(part)
        found = models_in(field.annotation) if field is not None else []
        cls = found[0] if found else None
    return list(getattr(cls, "model_fields", {})) if cls is not None else []


def describe_validation(where: str, exc: ValidationError, model: Any = None) -> str:
    """One line for a pydantic error: the first problem and how many more there are
    (an unknown key: the closest known one, when ``model`` is given)."""
    errors = exc.errors(include_url=False)
    first = errors[0]
    parts = tuple(p for p in first["loc"] if not (isinstance(p, str) and p.startswith("function-")))
    loc = _loc(parts)
    msg = first["msg"]
    hint = _HINTS.get(first["type"])
    if first["type"] == "extra_forbidden" and model is not None and parts:
        from maintplan_cli.errors import did_you_mean

        known = _fields_at(model, parts[:-1])
        close = did_you_mean(str(parts[-1]), known).strip(" ()")
        if close:
            hint = close
        elif known:
            hint = f"known keys: {', '.join(known)}"
    more = f" (+{len(errors) - 1} more)" if len(errors) > 1 else ""
    text = f"{where}: {loc}: {msg}"
    if hint:
        text += f" ({hint})"
    return (text + more).replace("\n", " ")


def validate_document(doc: Any, model: type[M], where: str, *, parsed: bool = False) -> M:
    """Validate a document against ``model``, errors as one line.

    ``parsed``: the document came from :func:`parse_text`, which already refused NaN/inf.
    """
    try:
        if not parsed:
            _check_finite(doc, where)
        return model.model_validate(doc)
    except ValidationError as exc:
        raise ArtifactError(describe_validation(where, exc, model)) from None
    except RecursionError:
        raise ArtifactError(f"{where}: nested deeper than the reader allows; is this the right file?") from None
    except (ValueError, TypeError) as exc:  # validators that raise outside pydantic's wrapping
        raise ArtifactError(f"{where}: {exc}") from None


def check_envelope(doc: Any, where: str, expected_kind: str | None) -> tuple[str, int]:
    """(kind, schema_version) of a parsed document; ArtifactError naming ``where`` unless it is an envelope.

    ``expected_kind`` (or None for any) is the kind the reader wants.
    """
    if not isinstance(doc, dict):
        raise ArtifactError(f"{where}: expected a mapping with kind, schema_version and data at the top level")
    kind = doc.get("kind")
    if kind is None:
        raise ArtifactError(f"{where}: kind: field required (add e.g. kind: {expected_kind or 'maintplan.relgraph'})")
    if not isinstance(kind, str):
        raise ArtifactError(f"{where}: kind: expected a string")
    if expected_kind is not None and kind != expected_kind:
        raise ArtifactError(f"{where}: kind is {kind!r}, expected {expected_kind!r} (wrong file for this option?)")
    if kind not in registry.KINDS:
        raise ArtifactError(f"{where}: unknown kind {kind!r} (known: {', '.join(registry.known_kinds())})")
    version = doc.get("schema_version")
    if version is None:
        raise ArtifactError(f"{where}: schema_version: field required (add schema_version: 1)")
    if not isinstance(version, int) or isinstance(version, bool):
        raise ArtifactError(f"{where}: schema_version: expected an integer")
    model = registry.model_for(kind)
    supported = model.model_fields["schema_version"].default
    if version > supported:
        raise ArtifactError(
            f"{where}: unsupported schema_version {version} (this maintplan {__version__} reads {supported}; upgrade maintplan)"
        )
    if version < 1:
        raise ArtifactError(f"{where}: schema_version must be >= 1")
    return kind, version


def read_artifact(path: str | Path, model: type[M] | None = None, *, fmt: str | None = None) -> M:
    """Read and validate an artifact; ``model`` fixes the expected kind (else dispatch on ``kind``)."""
    where = display(path)
    doc = load_document(path, fmt)
    expected = None
    if model is not None:
        expected = model.model_fields["kind"].default
    kind, _ = check_envelope(doc, where, expected)
    target = model or registry.model_for(kind)
    return validate_document(doc, target, where, parsed=True)  # load_document refused NaN/inf


# --------------------------------------------------------------------------- writing
def dump_text(artifact: BaseModel, fmt: str) -> str:
    """Serialise deterministically (model field order, 2-space indent, trailing newline)."""
    if fmt == "yaml":
        doc = artifact.model_dump(mode="json", exclude_none=False, by_alias=True)
        return yaml.safe_dump(doc, sort_keys=False, allow_unicode=True, width=120)
    # pydantic-core's serializer writes the same text as json.dumps(doc, indent=2, ensure_ascii=False)
    # in compiled code (with an indent, the json module falls back to its pure-Python encoder,
    # which would be the main cost of a batch job's writes)
    text = artifact.model_dump_json(indent=2, by_alias=True)
    try:  # the C parser checks (cheaply) that no NaN/inf reached the file: it would not read back
        json.loads(text, parse_constant=_reject_constant)
    except ValueError as exc:
        raise ValueError(f"{artifact.__class__.__name__}: refusing to write a non-finite number ({exc})") from None
    return text + "\n"


def _umask_mode() -> int:
    """0o666 less the process umask: what open() would have given (mkstemp gives 0o600)."""
    mask = os.umask(0)
    os.umask(mask)
    return 0o666 & ~mask


_FILE_MODE = _umask_mode()


def check_output(path: str | Path, inputs: list[str | Path] = (), *, option: str | None = None) -> None:
    """Refuse an output path before any work: a folder, a parent that is a file, a folder we
    cannot write into (the nearest existing one, when folders are missing), or one of ``inputs`` (same resolved path or the same file
    through a link). ``-`` (stdout) is always fine. The error names the path (and ``option``).
    """
    if str(path) == STDIO:
        return
    target = Path(path)
    label = f"{option} {target}" if option else str(target)
    if target.is_dir():
        raise InputError(f"{label}: is a folder (give a file name for the output)")
    resolved = target.resolve()
    parent = resolved.parent
    while not parent.exists():  # missing folders are made when the output is written (make_parent)
        parent = parent.parent
    if not parent.is_dir():
        raise InputError(f"{label}: cannot make folder {target.resolve().parent} (a part of it, {parent}, is a file)")
    for f in inputs:
        if f is None or str(f) == STDIO:
            continue
        f = Path(f)
        if not f.exists():
            continue
        same = resolved == f.resolve()
        if not same and target.exists():
            try:
                same = os.path.samefile(target, f)
            except OSError:
                same = False
        if same:
            raise InputError(f"{label}: is one of this run's inputs ({f}); refusing to overwrite it (choose another output)")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise InputError(f"{label}: folder {parent} is not writable (choose another output)")
    if target.exists() and not os.access(target, os.W_OK) and not os.access(parent, os.W_OK):
        raise InputError(f"{label}: is not writable (choose another output)")


def atomic_write_text(path: str | Path, text: str, *, forbid: list[Path] | None = None) -> None:
    """Write ``text`` (UTF-8, ``\\n`` line ends) atomically; ``-`` writes to stdout.

    See :func:`atomic_write_bytes` for ``forbid`` and the guarantees.
    """
    if str(path) == STDIO:
        sys.stdout.write(text)
        sys.stdout.flush()
        return
    atomic_write_bytes(path, text.encode("utf-8"), forbid=forbid)


def make_parent(path: str | Path) -> Path:
    """The folder of an output file, created with its missing parents (as ``mkdir -p``);
    InputError when a part of it is a file or it cannot be made."""
    parent = Path(path).resolve().parent
    if parent.is_dir():
        return parent
    try:
        parent.mkdir(parents=True, exist_ok=True)
    except (FileExistsError, NotADirectoryError):
        raise InputError(f"{path}: cannot make folder {parent} (a part of it is a file)") from None
    except OSError as exc:
        raise InputError(f"{path}: cannot make folder {parent} ({exc.strerror})") from None
    return parent


def atomic_write_bytes(path: str | Path, payload: bytes, *, forbid: list[Path] | None = None) -> None:
    """Write ``payload`` to ``path`` via a temporary file beside it and a rename.

    The one atomic writer: a reader sees the old file or the new one, never part of
    one, and an interrupted write leaves no file behind. The file gets the mode
    ``open()`` would give (0o666 less the umask), not ``mkstemp``'s 0o600.
    ``forbid`` lists files that must never be overwritten (the inputs of the artifact).
    """
    target = Path(path)
    check_output(target, forbid or [])
    resolved = target.resolve()
    parent = resolved.parent
    try:
        parent = make_parent(target)
        fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=parent)
    except OSError as exc:
        raise InputError(f"{target}: cannot write into {parent} ({exc.strerror}; choose another output)") from None
    try:
        os.fchmod(fd, _FILE_MODE)
        with os.fdopen(fd, "wb") as fh:
            fh.write(payload)
        os.replace(tmp, resolved)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise


def producer() -> Producer:
    return Producer(name=TOOL_NAME, version=__version__)


def write_artifact(
    path: str | Path,
    artifact: BaseModel,
    *,
    fmt: str | None = None,
    artifact_path_for_inputs: str | Path | None = None,
) -> None:
    """Write an artifact atomically; fills ``producer``; refuses to overwrite an input."""
    if getattr(artifact, "producer", None) is None and "producer" in type(artifact).model_fields:
        artifact = artifact.model_copy(update={"producer": producer()})
    forbid = []
    for ref in getattr(artifact, "inputs", []) or []:
        if ref.path != STDIO:
            forbid.append(resolve_input(artifact_path_for_inputs or path, ref))
    text = dump_text(artifact, format_of(path, fmt))
    atomic_write_text(path, text, forbid=forbid)
