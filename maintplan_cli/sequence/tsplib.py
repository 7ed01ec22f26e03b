"""TSPLIB 95 reader for ``.sop`` (sequential ordering) and ``.atsp`` (asymmetric TSP) files.

Only ``EDGE_WEIGHT_TYPE: EXPLICIT`` with ``EDGE_WEIGHT_FORMAT: FULL_MATRIX`` is used by these
two types. Notes that matter (see ``../shared/data/tsplib/README.md``):

* SOP files repeat DIMENSION as the first token of ``EDGE_WEIGHT_SECTION``, so the section
  holds ``n*n + 1`` numbers; the leading token is checked against DIMENSION and dropped
  (tsplib95 0.7.1 keeps it and shifts every entry by one).
* In an SOP matrix ``w[i][j] == -1`` means node j must come before node i; node 1 is the
  start and node n the end. The value is the cost of the path from node 1 to node n.
* ATSP rows may wrap over several lines; the diagonal (often 9999 or 0) is ignored.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from maintplan_cli.artifacts.common import find_cycle
from maintplan_cli.errors import InputError
from maintplan_cli.sequence.problem import Problem, atsp_problem, big_m

_SUPPORTED_TYPES = ("SOP", "ATSP")
# the largest instance read: n^2 weights are parsed in Python (10^8 for 10,000 nodes) and the
# exact solvers hold n x n matrices; TSPLIB's largest SOP/ATSP instances have 380 and 443 nodes
MAX_DIMENSION = 10_000
# the sum of all weights must stay far from float64's 1.8e308: tour costs, bounds and the
# big-M of forbidden arcs (4 x the sum) are sums of weights
MAX_TOTAL = 1e200


def _tokens(lines: list[str], start: int) -> tuple[list[str], list[int], int]:
    """Numbers after ``EDGE_WEIGHT_SECTION`` with their 1-based line numbers, and the EOF line."""
    toks: list[str] = []
    where: list[int] = []
    end = len(lines)
    for k in range(start, len(lines)):
        text = lines[k].strip()
        if text == "EOF" or (text and text[0].isalpha()):
            end = k
            break
        parts = text.split()
        toks.extend(parts)
        where.extend([k + 1] * len(parts))
    return toks, where, end


def read_tsplib(path: str | Path) -> Problem:
    """Read a TSPLIB ``.sop`` or ``.atsp`` file as a canonical :class:`Problem`.

    Raises
    ------
    InputError
        Unsupported type/format, a DIMENSION that does not match the matrix, a row of the
        wrong length, a non-numeric or negative entry; the message names the line.
    """
    p = Path(path)
    name = str(path)
    if not p.is_file():
        raise InputError(f"{name}: no such file (check the path)")
    lines = p.read_text(encoding="utf-8", errors="replace").splitlines()
    header: dict[str, tuple[str, int]] = {}
    section = None
    for k, line in enumerate(lines):
        text = line.strip()
        if text.startswith("EDGE_WEIGHT_SECTION"):
            section = k + 1
            break
        if ":" in text:
            key, _, value = text.partition(":")
            header[key.strip().upper()] = (value.strip(), k + 1)
    if section is None:
        raise InputError(f"{name}: no EDGE_WEIGHT_SECTION (only explicit FULL_MATRIX files are read)")
    typ = header.get("TYPE", ("", 0))[0].upper()
    if typ not in _SUPPORTED_TYPES:
        line = header.get("TYPE", ("", 1))[1]
        raise InputError(f"{name}:{line}: TYPE {typ or '(missing)'!r} is not read here (use a SOP or ATSP file)")
    wtype, wline = header.get("EDGE_WEIGHT_TYPE", ("", 1))
    if wtype.upper() != "EXPLICIT":
        raise InputError(f"{name}:{wline}: EDGE_WEIGHT_TYPE {wtype or '(missing)'!r} is not read (use EXPLICIT)")
    fmt, fline = header.get("EDGE_WEIGHT_FORMAT", ("", 1))
    if fmt.upper() != "FULL_MATRIX":
        raise InputError(f"{name}:{fline}: EDGE_WEIGHT_FORMAT {fmt or '(missing)'!r} is not read (use FULL_MATRIX)")
    if "DIMENSION" not in header:
        raise InputError(f"{name}: DIMENSION missing (add 'DIMENSION: n' to the header)")
    dim_text, dline = header["DIMENSION"]
    try:
        n = int(dim_text)
    except ValueError:
        raise InputError(f"{name}:{dline}: DIMENSION {dim_text!r} is not an integer") from None
    if n < 2:
        raise InputError(f"{name}:{dline}: DIMENSION {n} is too small (need at least 2 nodes)")
    if n > MAX_DIMENSION:
        raise InputError(f"{name}:{dline}: DIMENSION {n} exceeds the limit of {MAX_DIMENSION} nodes")
    toks, where, end = _tokens(lines, section)
    if typ == "SOP":
        if not toks:
            raise InputError(f"{name}:{section + 1}: EDGE_WEIGHT_SECTION is empty")
        if toks[0] != str(n):
            raise InputError(
                f"{name}:{where[0]}: SOP matrix must start with the DIMENSION token {n}, found {toks[0]!r} "
                f"(DIMENSION at line {dline})"
            )
        toks, where = toks[1:], where[1:]
    if len(toks) != n * n:
        _raise_shape(name, n, dline, toks, where, section, end)
    try:
        w = np.array([float(t) for t in toks], dtype=np.float64).reshape(n, n)
    except ValueError:
        bad = next(i for i, t in enumerate(toks) if not _is_number(t))
        raise InputError(f"{name}:{where[bad]}: entry {toks[bad]!r} is not a number") from None
    if not np.isfinite(w).all():
        k = int(np.argmax(~np.isfinite(w.ravel())))
        raise InputError(f"{name}:{where[k]}: entry {toks[k]!r} from node {k // n + 1} to {k % n + 1} is not finite "
                         "(write a finite cost)")
    off = ~np.eye(n, dtype=bool)
    total = float(np.abs(w[off]).sum())
    if not total < MAX_TOTAL:
        raise InputError(f"{name}: the weights add up to {total:.3g}, beyond {MAX_TOTAL:g}: sums of them would lose "
                         "all precision or overflow (scale the weights down)")
    labels = [str(i + 1) for i in range(n)]
    if typ == "ATSP":
        off = ~np.eye(n, dtype=bool)
        if np.any(w[off] < 0):
            r, c = np.argwhere((w < 0) & off)[0]
            raise InputError(f"{name}:{where[r * n + c]}: negative cost {w[r, c]:g} from node {r + 1} to {c + 1}")
        return atsp_problem(w, labels)
    return _sop_problem(name, w, where, labels)


def read_name(path: str | Path) -> str:
    """The instance's NAME (without a ``.sop`` suffix), else the file stem."""
    for line in Path(path).read_text(encoding="utf-8", errors="replace").splitlines():
        key, sep, value = line.partition(":")
        if sep and key.strip().upper() == "NAME":
            name = value.strip()
            return name[:-4] if name.endswith(".sop") else name
        if line.strip().startswith("EDGE_WEIGHT_SECTION"):
            break
    return Path(path).stem


def _sop_problem(name: str, w: np.ndarray, where: list[int], labels: list[str]) -> Problem:
    n = w.shape[0]
    off = ~np.eye(n, dtype=bool)
    bad = (w < 0) & (w != -1) & off
    if np.any(bad):
        r, c = np.argwhere(bad)[0]
        raise InputError(f"{name}:{where[r * n + c]}: negative cost {w[r, c]:g} (only -1 marks a precedence)")
    prec = (w == -1) & off  # prec[i, j]: j before i
    cycle = find_cycle({labels[i]: [labels[j] for j in np.nonzero(prec[i])[0]] for i in range(n)})
    if cycle:
        raise InputError(f"{name}: precedence cycle: {' -> '.join(reversed(cycle))} (-1 entries: the column's node "
                         "comes before the row's; remove one of them)")
    before = prec.T.copy()
    costs = np.where(prec, np.inf, w)
    big = big_m(costs)
    costs = np.where(np.isfinite(costs), costs, big)
    return Problem(costs, before, labels, kind="sop", big=big)


def _is_number(t: str) -> bool:
    try:
        float(t)
    except ValueError:
        return False
    return True


def _raise_shape(name: str, n: int, dline: int, toks: list[str], where: list[int], section: int, end: int) -> None:
    """A one-line message for a matrix that does not hold n*n entries."""
    counts: dict[int, int] = {}
    for ln in where:
        counts[ln] = counts.get(ln, 0) + 1
    rows = list(counts.items())
    sizes = [c for _, c in rows]
    if rows and len(set(sizes)) == 1 and len(rows) == sizes[0]:
        raise InputError(
            f"{name}:{dline}: DIMENSION is {n} but EDGE_WEIGHT_SECTION (lines {section + 1}-{end}) is a "
            f"{len(rows)}x{sizes[0]} matrix (fix DIMENSION or the matrix)"
        )
    if rows and 2 * sizes.count(n) >= len(rows):
        odd = next((ln for ln, c in rows if c != n), None)
        if odd is not None:
            raise InputError(
                f"{name}:{odd}: row has {counts[odd]} entries, expected {n} (DIMENSION {n} at line {dline}; "
                "the matrix must be square)"
            )
    raise InputError(
        f"{name}:{end}: EDGE_WEIGHT_SECTION holds {len(toks)} numbers, expected {n}x{n} = {n * n} "
        f"(DIMENSION {n} at line {dline}; the matrix must be square)"
    )
