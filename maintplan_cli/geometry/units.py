"""Length units of CAD input: read from the file where the format has one, else given,
else guessed with its reason; part sizes checked for plausibility.

Where a unit comes from, in this order:

1. **the file**: a STEP file's ``LENGTH_UNIT`` (``SI_UNIT(.MILLI.,.METRE.)``, an inch
   ``CONVERSION_BASED_UNIT``, ...); a glTF file's ``extras.unit`` (asset or scene),
   else the metre that the glTF 2.0 specification fixes;
2. **the folder**: an ``assembly.json`` next to the part files with ``unit_to_mm``,
   ``unit_to_m`` or ``unit`` (``mm|cm|m``) -- the shared reference folders have one;
3. **the option** ``--unit mm|cm|m`` (a stated unit that contradicts 1 or 2 is an error);
4. **a guess** from the largest part's extent (> 5 units: mm, else m), printed with the
   reason and the option that makes it sure.

STL, OBJ, PLY and OFF carry no unit. After conversion, a part larger than
``ERROR_SIZE`` (kilometres from a wrong unit) stops the run; one larger than
``WARN_LARGE`` or smaller than ``WARN_SMALL`` warns.
"""

from __future__ import annotations

import json
import re
from dataclasses import dataclass
from pathlib import Path

from maintplan_cli.errors import InputError, UsageError

#: units a user may state (``--unit``), to metres
UNITS = {"mm": 1e-3, "cm": 1e-2, "m": 1.0}
#: units a file may state, to metres (STEP prefixes and conversion-based units)
FILE_UNITS = {**UNITS, "um": 1e-6, "dm": 0.1, "km": 1e3, "in": 0.0254, "ft": 0.3048}
_SI_PREFIX = {"$": "m", ".MILLI.": "mm", ".CENTI.": "cm", ".DECI.": "dm", ".MICRO.": "um", ".KILO.": "km"}
_CONVERSION = {"INCH": "in", "FOOT": "ft", "MILLIMETRE": "mm", "MILLIMETER": "mm", "CENTIMETRE": "cm",
               "CENTIMETER": "cm", "METRE": "m", "METER": "m"}
#: a machine part larger than this (m) comes from a wrong unit: error
ERROR_SIZE = 50.0
#: larger than this (m) or smaller than ``WARN_SMALL`` (m): a warning
WARN_LARGE = 5.0
WARN_SMALL = 5e-4


@dataclass(frozen=True)
class UnitChoice:
    """The unit of some CAD input and why.

    Attributes
    ----------
    unit : name (``mm``, ``cm``, ``m``, ``in``, ...)
    to_m : factor to metres
    source : where it came from (``file``, ``folder``, ``option``, ``guess``)
    reason : one phrase for messages, e.g. ``assembly.json unit_to_mm 10``
    """

    unit: str
    to_m: float
    source: str
    reason: str


def check_unit_option(unit: str | None, option: str = "--unit") -> str | None:
    """``unit`` if it is mm|cm|m (or None); a UsageError naming ``option`` otherwise."""
    if unit is None or unit in UNITS:
        return unit
    hint = " (the unit's name, not a factor)" if re.fullmatch(r"[0-9.eE+-]+", unit) else ""
    raise UsageError(f"{option}: {unit!r} is not one of mm, cm, m{hint}")


def step_unit(path: Path) -> tuple[str, str] | None:
    """(unit, reason) from a STEP file's LENGTH_UNIT entity, or None when it has none."""
    try:
        text = Path(path).read_bytes()[:4_000_000].decode("latin-1")
    except OSError:
        return None
    flat = re.sub(r"\s+", "", text)
    for ent in re.findall(r"=\(([^;]*LENGTH_UNIT\(\)[^;]*)\);", flat):
        m = re.search(r"SI_UNIT\((\$|\.[A-Z]+\.),\.METRE\.\)", ent)
        if m and m.group(1) in _SI_PREFIX:
            return _SI_PREFIX[m.group(1)], f"its LENGTH_UNIT SI_UNIT({m.group(1)},.METRE.)"
        m = re.search(r"CONVERSION_BASED_UNIT\('([A-Za-z]+)'", ent)
        if m and m.group(1).upper() in _CONVERSION:
            return _CONVERSION[m.group(1).upper()], f"its LENGTH_UNIT {m.group(1)}"
    return None


def gltf_unit(path: Path) -> tuple[str, str] | None:
    """(unit, reason) of a glTF/GLB file: ``extras.unit`` of the asset or a scene, else the
    metre of the glTF 2.0 specification; None when the JSON cannot be read."""
    p = Path(path)
    try:
        raw = p.read_bytes()
        if p.suffix.lower() == ".glb":
            if raw[:4] != b"glTF" or len(raw) < 20:
                return None
            n = int.from_bytes(raw[12:16], "little")
            raw = raw[20 : 20 + n]
        doc = json.loads(raw.decode("utf-8"))
    except (OSError, ValueError, UnicodeDecodeError):
        return None
    for where, holder in [("asset", doc.get("asset") or {})] + [
        (f"scenes[{i}]", s) for i, s in enumerate(doc.get("scenes") or [])
    ]:
        extras = holder.get("extras") if isinstance(holder, dict) else None
        if isinstance(extras, dict) and isinstance(extras.get("unit"), str):
            u = extras["unit"].strip().lower()
            if u in FILE_UNITS:
                return u, f"its {where}.extras.unit"
    return "m", "the glTF 2.0 specification (metres)"


def file_unit(path: Path) -> tuple[str, str] | None:
    """(unit, reason) stated by the file itself, or None (STL/OBJ/PLY/OFF have none)."""
    suf = Path(path).suffix.lower()
    if suf in (".step", ".stp"):
        return step_unit(path)
    if suf in (".gltf", ".glb"):
        return gltf_unit(path)
    return None


def folder_unit(folder: Path) -> tuple[str, str] | None:
    """(unit, reason) from ``folder/assembly.json`` (``unit_to_mm``, ``unit_to_m`` or
    ``unit``); None when there is none or it states no unit."""
    meta = Path(folder) / "assembly.json"
    if not meta.is_file():
        return None
    try:
        doc = json.loads(meta.read_text())
    except (OSError, ValueError) as exc:
        raise InputError(f"{meta}: not valid JSON ({exc}); fix it or remove it") from None
    if not isinstance(doc, dict) or doc.get("kind"):  # a maintplan artifact, not unit metadata
        return None
    for key, per_m in (("unit_to_mm", 1e3), ("unit_to_m", 1.0)):
        if key in doc:
            try:
                to_m = float(doc[key]) / per_m
            except (TypeError, ValueError):
                raise InputError(f"{meta}: {key}: {doc[key]!r} is not a number") from None
            for name, f in FILE_UNITS.items():
                if abs(f - to_m) <= 1e-9 * f:
                    return name, f"{meta.name} {key} {doc[key]}"
            raise InputError(f"{meta}: {key}: {doc[key]} is no known unit (mm, cm, m, in: use one of them)")
    if isinstance(doc.get("unit"), str):
        u = doc["unit"].strip().split()[0].lower() if doc["unit"].strip() else ""
        if u in FILE_UNITS:
            return u, f"{meta.name} unit {u}"
        raise InputError(f"{meta}: unit: {doc['unit']!r} is not one of mm, cm, m, in")
    return None


def guess_unit(extent: float) -> str:
    """The unit a largest-extent value most likely uses: > 5 -> mm, else m.

    A part whose bounding box spans 25 units is ~25 mm, not 25 m (robot cells hold
    parts from 1 mm to ~2 m).
    """
    return "mm" if extent > 5.0 else "m"


def resolve_unit(files: list[Path], folder: Path | None, option: str | None, largest_extent) -> UnitChoice:
    """The unit of part ``files`` (module order: file, folder, option, guess).

    Parameters
    ----------
    files : the part files
    folder : their folder (for ``assembly.json``), or None
    option : the user's ``--unit`` (mm|cm|m) or None
    largest_extent : callable returning the largest part extent in file units (for a guess)

    Raises
    ------
    InputError : files stating different units, or a stated ``--unit`` contradicting them
    """
    stated = {}
    for f in files:
        got = file_unit(f)
        if got is not None:
            stated[f] = got
    if stated:
        units = {u for u, _ in stated.values()}
        if len(units) > 1:
            (fa, (ua, why)), *rest = stated.items()
            fb, (ub, _) = next((f, got) for f, got in rest if got[0] != ua)
            raise InputError(f"{fa}: unit {ua} ({why}), but {fb.name} says {ub}: export all parts in one unit")
        if len(stated) == len(files):
            f, (u, why) = next(iter(stated.items()))
            choice = UnitChoice(u, FILE_UNITS[u], "file", f"{f.name}: {why}")
            return _agree(choice, option)
    meta = folder_unit(folder) if folder is not None else None
    if meta is not None:
        u, why = meta
        if stated and next(iter(stated.values()))[0] != u:
            f, (fu, fwhy) = next(iter(stated.items()))
            raise InputError(f"{f}: unit {fu} ({fwhy}), but {why} says {u}: make them agree")
        return _agree(UnitChoice(u, FILE_UNITS[u], "folder", why), option)
    if stated:  # some files state it, the others (STL, OBJ) follow them
        f, (u, why) = next(iter(stated.items()))
        return _agree(UnitChoice(u, FILE_UNITS[u], "file", f"{f.name}: {why}"), option)
    if option is not None:
        return UnitChoice(option, UNITS[option], "option", f"--unit {option}")
    extent = float(largest_extent())
    u = guess_unit(extent)
    why = (
        f"no unit in the files, no assembly.json and no --unit: the largest part spans {extent:.4g} units, "
        f"read as {u} (pass --unit mm|cm|m to be sure)"
    )
    return UnitChoice(u, UNITS[u], "guess", why)


def _agree(choice: UnitChoice, option: str | None) -> UnitChoice:
    if option is not None and abs(UNITS[option] - choice.to_m) > 1e-12 * choice.to_m:
        raise InputError(
            f"--unit {option} contradicts {choice.reason} ({choice.unit}): drop --unit, or fix the file's unit"
        )
    return choice


def check_sizes(sizes: dict[str, float], where: str, choice: UnitChoice | None = None) -> list[str]:
    """Warnings for implausible part sizes (m); an InputError for parts past ``ERROR_SIZE``.

    Parameters
    ----------
    sizes : part id -> largest extent, m
    where : the input, named in the messages
    choice : the unit used (named in the fix)
    """
    if not sizes:
        return []
    how = f" (unit {choice.unit} from {choice.reason})" if choice is not None and choice.source != "guess" else ""
    fix = "pass the right --unit mm|cm|m" if choice is None or choice.source in ("option", "guess") else (
        "fix the unit in the file")
    big = max(sizes, key=lambda k: (sizes[k], k))
    if sizes[big] > ERROR_SIZE:
        raise InputError(
            f"{where}: part {big} is {sizes[big]:.4g} m long{how}, implausible for a machine part: {fix}"
        )
    out = []
    if sizes[big] > WARN_LARGE:
        out.append(f"{where}: part {big} is {sizes[big]:.4g} m long{how}; if that is wrong, {fix}")
    small = min(sizes, key=lambda k: (sizes[k], k))
    if sizes[small] < WARN_SMALL:
        out.append(f"{where}: part {small} is only {sizes[small] * 1e3:.3g} mm long{how}; if that is wrong, {fix}")
    return out
