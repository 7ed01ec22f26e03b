"""Seeded mutations of valid inputs, each with the oracle its kind implies.

Every mutator takes the valid file's bytes and a ``numpy.random.Generator`` and returns
``(label, bytes, expect)``: ``expect`` is ``"reject"`` when the mutation makes the input
invalid by construction (truncated JSON, NaN, a wrong kind, a probability of 1.5 where
``rules`` says a probability belongs, a dangling reference...), ``"any"`` when it may
stay valid (a coordinate made huge, an optional key deleted, a list emptied).

``rules`` map a field path pattern to what the field must be; a pattern is the dotted
path with list indices written ``[*]`` and ``*`` for any mapping key, e.g.
``data.components[*].probability[*]``. Kinds: ``prob`` [0, 1], ``prob_open`` (0, 1),
``pos`` (> 0), ``nonneg`` (>= 0), ``int_pos`` (integer >= 1), ``ref`` (a string that must
name something else: a made-up name is invalid), ``exact`` (a list whose entries are
fixed by something else, a vector's length or another list: emptying it, dropping or
duplicating an entry is invalid).
"""

from __future__ import annotations

import json
import re
from typing import Any

import numpy as np
import yaml

DEEP = 20_000
NOT_PARAMS = re.compile(r"^(params|timing|producer|inputs\[\d+\]\.sha256)(\.|\[|$)")


# --------------------------------------------------------------------------- document walking
# the key parts of every path leaves() made: a mapping key may itself hold a dot (tool "gr.2f")
_PARTS: dict[str, list] = {}


def leaves(doc: Any, path: str = "", parts: tuple = ()) -> list[tuple[str, Any]]:
    """Every (path, value) of the document, containers included (root excluded)."""
    out = []
    if isinstance(doc, dict):
        items = [(f"{path}.{k}" if path else str(k), k, v) for k, v in doc.items()]
    elif isinstance(doc, list):
        items = [(f"{path}[{i}]", i, v) for i, v in enumerate(doc)]
    else:
        return out
    for p, k, v in items:
        _PARTS[p] = [*parts, k]
        out.append((p, v))
        out.extend(leaves(v, p, (*parts, k)))
    return out


def pattern_of(path: str) -> str:
    return re.sub(r"\[\d+\]", "[*]", path)


def matches(path: str, pattern: str) -> bool:
    """``[*]`` any index, ``*`` any key, a leading ``**.`` any prefix."""
    deep = pattern.startswith("**.")
    if deep:
        pattern = pattern[3:]
    rx = ("^(.*[.])?" if deep else "^") + re.escape(pattern).replace(r"\[\*\]", r"\[\d+\]").replace(r"\*", r"[^.\[]+") + "$"
    return re.match(rx, path) is not None


def rule_for(path: str, rules: dict[str, str]) -> str | None:
    for pat, kind in rules.items():
        if matches(path, pat):
            return kind
    return None


_TOKEN = re.compile(r"\.([^.\[]+)|\[(\d+)\]|^([^.\[]+)")


def _split(path: str) -> list[str | int]:
    if path in _PARTS:
        return _PARTS[path]
    parts: list[str | int] = []
    for m in _TOKEN.finditer(path):
        if m.group(2) is not None:
            parts.append(int(m.group(2)))
        else:
            parts.append(m.group(1) or m.group(3))
    return parts


def get_parent(doc: Any, path: str) -> tuple[Any, str | int]:
    parts = _split(path)
    cur = doc
    for p in parts[:-1]:
        cur = cur[p]
    return cur, parts[-1]


def set_at(doc: Any, path: str, value: Any) -> None:
    parent, key = get_parent(doc, path)
    parent[key] = value


def delete_at(doc: Any, path: str) -> None:
    parent, key = get_parent(doc, path)
    del parent[key]


# --------------------------------------------------------------------------- text forms
class Doc:
    """A parsed JSON or YAML artifact and how to write it back."""

    def __init__(self, raw: bytes, fmt: str):
        self.raw = raw
        self.fmt = fmt
        text = raw.decode("utf-8")
        self.doc = json.loads(text) if fmt == "json" else yaml.safe_load(text)

    def copy(self) -> Any:
        return json.loads(json.dumps(self.doc))

    def dump(self, doc: Any, tokens: dict[str, str] | None = None) -> bytes:
        """Serialise; ``tokens`` replace quoted sentinel strings by raw text (NaN, 1e400, deep nesting)."""
        if self.fmt == "json":
            text = json.dumps(doc, indent=1)
            for sentinel, raw in (tokens or {}).items():
                text = text.replace(json.dumps(sentinel), raw)
        else:
            text = yaml.safe_dump(doc, sort_keys=False, width=200)
            for sentinel, raw in (tokens or {}).items():
                text = re.sub(rf"'?{re.escape(sentinel)}'?", lambda _m, r=raw: r, text)
        return text.encode("utf-8")


NONFINITE_JSON = ["NaN", "Infinity", "-Infinity", "1e400", "-1e999"]
NONFINITE_YAML = [".nan", ".inf", "-.inf", "1e400"]


def _pick(rng: np.random.Generator, items: list) -> Any:
    return items[int(rng.integers(len(items)))]


def _numeric(d: Doc) -> list[str]:
    return [p for p, v in leaves(d.doc) if isinstance(v, (int, float)) and not isinstance(v, bool)
            and not NOT_PARAMS.match(p)]


def _mutable(d: Doc) -> list[str]:
    return [p for p, _ in leaves(d.doc) if not NOT_PARAMS.match(p) and p not in ("kind", "schema_version")]


# --------------------------------------------------------------------------- mutators
def m_truncate(d: Doc, rng, rules):
    text = d.raw.rstrip()
    cut = int(rng.integers(1, max(2, len(text) - 1)))
    # a JSON object cut short never parses; a YAML document may (a key left out): any
    return "truncate", d.raw[:cut], "reject" if d.fmt == "json" else "any"


def m_empty(d: Doc, rng, rules):
    return "empty", _pick(rng, [b"", b"\n\n", b"   "]), "reject"


def m_junk(d: Doc, rng, rules):
    n = int(rng.integers(1, 400))
    junk = rng.integers(0, 256, n, dtype=np.uint8).tobytes()
    form = int(rng.integers(3))
    if form == 0:
        return "binary", b"\xff\xfe" + junk, "reject"
    if form == 1:
        return "utf16", d.raw.decode("utf-8").encode("utf-16"), "reject"
    pos = int(rng.integers(len(d.raw)))
    return "nul-bytes", d.raw[:pos] + b"\x00\x80\xfe" + d.raw[pos:], "reject"


def m_envelope(d: Doc, rng, rules):
    doc = d.copy()
    choice = int(rng.integers(5))
    if choice == 0:
        key = _pick(rng, ["kind", "schema_version", "data"])
        del doc[key]
        return f"delete:{key}", d.dump(doc), "reject"
    if choice == 1:
        doc["kind"] = _pick(rng, ["maintplan.relgraph", "maintplan.mpset", "maintplan.beliefs", "maintplan.scene",
                                  "maintplan.paths", "maintplan.nosuch", "", 7, None, ["maintplan.mpset"]])
        if doc["kind"] == d.doc.get("kind"):
            doc["kind"] = "maintplan.nosuch"
        return "wrong-kind", d.dump(doc), "reject"
    if choice == 2:
        doc["schema_version"] = _pick(rng, [0, 2, 99, -1, "1", 1.5, True, None, [1]])
        return "schema-version", d.dump(doc), "reject"
    if choice == 3:
        return "top-level-list", d.dump([doc]), "reject"
    doc["data"] = _pick(rng, [None, [], "data", 3, {}])
    return "data-swap", d.dump(doc), "reject"


def m_deep(d: Doc, rng, rules):
    doc = d.copy()
    paths = _mutable(d)
    path = _pick(rng, paths)
    set_at(doc, path, "@@DEEP@@")
    depth = int(rng.integers(1000, DEEP + 1))
    nest = "[" * depth + "]" * depth if d.fmt == "json" or rng.random() < 0.5 else "{a: " * depth + "1" + "}" * depth
    return "deep-nesting", d.dump(doc, {"@@DEEP@@": nest}), "reject"


def m_nonfinite(d: Doc, rng, rules):
    nums = _numeric(d)
    if not nums:
        return m_envelope(d, rng, rules)
    doc = d.copy()
    path = _pick(rng, nums)
    set_at(doc, path, "@@NF@@")
    tok = _pick(rng, NONFINITE_JSON if d.fmt == "json" else NONFINITE_YAML)
    return f"nonfinite:{pattern_of(path)}", d.dump(doc, {"@@NF@@": tok}), "reject"


def m_number(d: Doc, rng, rules):
    """A numeric field made huge, negative, zero or tiny; invalid only where a rule says so."""
    nums = _numeric(d)
    if not nums:
        return m_envelope(d, rng, rules)
    ruled = [p for p in nums if rule_for(p, rules) in ("prob", "prob_open", "pos", "nonneg", "int_pos")]
    doc = d.copy()
    if ruled and rng.random() < 0.6:
        path = _pick(rng, ruled)
        kind = rule_for(path, rules)
        bad = {"prob": [-0.1, 1.5, 2.0, -1e-3, 1e300], "prob_open": [0.0, 1.0, -0.5, 1.5],
               "pos": [0.0, -1.0, -1e-9, -1e300], "nonneg": [-1.0, -1e-6, -1e300],
               "int_pos": [0, -1, -1000]}[kind]
        value = _pick(rng, bad)
        if isinstance(get_parent(doc, path)[0][get_parent(doc, path)[1]], int) and kind == "int_pos":
            value = int(value)
        set_at(doc, path, value)
        return f"range:{kind}:{pattern_of(path)}", d.dump(doc), "reject"
    path = _pick(rng, nums)
    old = get_parent(doc, path)[0][get_parent(doc, path)[1]]
    value = _pick(rng, [1e300, -1e300, 0, -1, 1e-300, 10**12, -(10**12), 2**63, 0.5])
    if isinstance(old, int) and isinstance(value, float) and value.is_integer():
        value = int(value)
    set_at(doc, path, value)
    return f"number:{pattern_of(path)}", d.dump(doc), "any"


def m_type(d: Doc, rng, rules):
    """A value replaced by one of another JSON type (never valid for a typed field)."""
    doc = d.copy()
    path = _pick(rng, _mutable(d))
    parent, key = get_parent(doc, path)
    old = parent[key]
    if isinstance(old, bool):
        new = _pick(rng, ["yes-ish", [True], {"a": 1}])
    elif isinstance(old, (int, float)):
        new = _pick(rng, ["abc", [old], {"v": old}, "1.0.0"])
    elif isinstance(old, str):
        new = _pick(rng, [[old], {"id": old}, 12345, 1.5])
    elif isinstance(old, list):
        new = _pick(rng, ["list", 7, {"0": old[:1]}])
    elif isinstance(old, dict):
        new = _pick(rng, ["mapping", 7, [old]])
    else:  # None: an optional field left empty; a container for it is still wrong
        new = _pick(rng, [[[[]]], {"x": {}}])
    parent[key] = new
    # a field declared str | int | list ... would take it: params/timing are excluded above
    return f"type:{pattern_of(path)}", d.dump(doc), "reject"


def m_structure(d: Doc, rng, rules):
    """A key deleted, a list entry dropped or duplicated, a list emptied: invalid where a rule says so."""
    doc = d.copy()
    lists = [p for p, v in leaves(d.doc) if isinstance(v, list) and v and not NOT_PARAMS.match(p)]
    keys = [p for p in _mutable(d) if isinstance(get_parent(d.doc, p)[0], dict)]
    choice = int(rng.integers(4))
    if choice == 0 and keys:
        path = _pick(rng, keys)
        delete_at(doc, path)
        return f"delete:{pattern_of(path)}", d.dump(doc), "reject" if rule_for(path, rules) == "required" else "any"
    if not lists:
        return m_envelope(d, rng, rules)
    path = _pick(rng, lists)
    rule = rule_for(path, rules)
    value = get_parent(doc, path)[0][get_parent(doc, path)[1]]
    if choice == 1:
        value.clear()
        return f"empty-list:{pattern_of(path)}", d.dump(doc), "reject" if rule == "exact" else "any"
    if choice == 2:
        del value[int(rng.integers(len(value)))]
        return f"drop-entry:{pattern_of(path)}", d.dump(doc), "reject" if rule == "exact" else "any"
    value.append(json.loads(json.dumps(value[int(rng.integers(len(value)))])))
    return f"dup-entry:{pattern_of(path)}", d.dump(doc), "reject" if rule == "exact" else "any"


def m_ref(d: Doc, rng, rules):
    """A reference made to name nothing."""
    refs = [p for p, v in leaves(d.doc) if isinstance(v, str) and rule_for(p, rules) == "ref"]
    if not refs:
        return m_type(d, rng, rules)
    doc = d.copy()
    path = _pick(rng, refs)
    set_at(doc, path, _pick(rng, ["no_such_thing", "pull:ghost", "", "twist:nothing_here"]))
    return f"dangling:{pattern_of(path)}", d.dump(doc), "reject"


def m_shape(d: Doc, rng, rules):
    """An encoded array's shape no longer agreeing with its payload."""
    shapes = [p for p, v in leaves(d.doc) if p.endswith(".shape") and isinstance(v, list)
              and isinstance(get_parent(d.doc, p)[0], dict) and "dtype" in get_parent(d.doc, p)[0]]
    if not shapes:
        return m_number(d, rng, rules)
    doc = d.copy()
    path = _pick(rng, shapes)
    shape = get_parent(doc, path)[0]["shape"]
    choice = int(rng.integers(4))
    if choice == 0 and shape:
        shape[int(rng.integers(len(shape)))] = 0
    elif choice == 1 and shape:
        shape[int(rng.integers(len(shape)))] += int(rng.integers(1, 5))
    elif choice == 2:
        shape.append(2)
    else:
        get_parent(doc, path)[0]["data"] = _pick(rng, ["", "!!!!", "eJwDAAAAAAE="])
        return f"payload:{pattern_of(path)}", d.dump(doc), "reject"
    return f"shape:{pattern_of(path)}", d.dump(doc), "reject"


def m_yaml_text(d: Doc, rng, rules):
    """YAML only: a duplicate key or an unsafe tag."""
    if d.fmt != "yaml":
        return m_nonfinite(d, rng, rules)
    lines = d.raw.decode("utf-8").splitlines(keepends=True)
    keyed = [i for i, ln in enumerate(lines) if re.match(r"^\s*[A-Za-z_][\w-]*:\s*\S", ln) and not ln.lstrip().startswith("-")]
    if rng.random() < 0.5 and keyed:
        i = _pick(rng, keyed)
        return "yaml:duplicate-key", "".join(lines[:i + 1] + [lines[i]] + lines[i + 1:]).encode(), "reject"
    tag = _pick(rng, ["!!python/object/apply:os.system ['true']", "!!python/name:os.system", "!!binary aGk=",
                      "!custom {a: 1}"])
    if keyed:
        i = _pick(rng, keyed)
        key = lines[i].split(":", 1)[0]
        lines[i] = f"{key}: {tag}\n"
        return "yaml:unsafe-tag", "".join(lines).encode(), "reject"
    return "yaml:unsafe-tag", (tag + "\n").encode(), "reject"


ARTIFACT_MUTATORS = [
    (m_truncate, 2), (m_empty, 1), (m_junk, 2), (m_envelope, 2), (m_deep, 1), (m_nonfinite, 3), (m_number, 4),
    (m_type, 4), (m_structure, 3), (m_ref, 2), (m_shape, 2), (m_yaml_text, 2),
]


def mutate_artifact(raw: bytes, fmt: str, rng: np.random.Generator, rules: dict[str, str] | None = None,
                    weights: dict | None = None):
    """One seeded mutation of a valid JSON/YAML artifact: (label, bytes, expect)."""
    d = Doc(raw, fmt)
    fns = [f for f, _ in ARTIFACT_MUTATORS]
    w = np.array([(weights or {}).get(f.__name__, wt) for f, wt in ARTIFACT_MUTATORS], dtype=float)
    fn = fns[int(rng.choice(len(fns), p=w / w.sum()))]
    return fn(d, rng, rules or {})


# --------------------------------------------------------------------------- meshes (binary STL)
def mutate_stl(raw: bytes, rng: np.random.Generator):
    """A binary STL made degenerate, non-finite, truncated or junk: all invalid for a part's mesh."""
    head, n = raw[:80], int(np.frombuffer(raw[80:84], "<u4")[0])
    tri = np.frombuffer(raw[84:84 + 50 * n], dtype=np.dtype([("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")])).copy()
    choice = int(rng.integers(7))
    if choice == 0:  # every triangle collapsed to a point or a line: zero area
        if rng.random() < 0.5:
            tri["v"][:] = tri["v"][:, :1, :]
        else:
            tri["v"][:, 2] = tri["v"][:, 1]
        label = "stl:zero-area"
    elif choice == 1:
        k = int(rng.integers(len(tri)))
        tri["v"][k, int(rng.integers(3)), int(rng.integers(3))] = _pick(rng, [np.nan, np.inf, -np.inf])
        label = "stl:nonfinite-vertex"
    elif choice == 2:
        cut = int(rng.integers(84, len(raw) - 1))
        return "stl:truncated", raw[:cut], "reject"
    elif choice == 3:
        return "stl:empty", _pick(rng, [b"", head + b"\x00\x00\x00\x00"]), "reject"
    elif choice == 4:
        return "stl:junk", rng.integers(0, 256, int(rng.integers(10, 300)), dtype=np.uint8).tobytes(), "reject"
    elif choice == 5:  # all triangles at one huge coordinate
        tri["v"][:] = 3e38
        label = "stl:flat-huge"
    else:
        tri["v"][:] = 0.0
        label = "stl:all-zero"
    body = head + np.uint32(len(tri)).tobytes() + tri.tobytes()
    return label, body, "reject"


# --------------------------------------------------------------------------- TSPLIB text
def mutate_tsplib(raw: bytes, rng: np.random.Generator):
    """A TSPLIB file with a broken header, section, weight or precedence."""
    text = raw.decode()
    lines = text.splitlines()
    sec = lines.index("EDGE_WEIGHT_SECTION")
    is_sop = "TYPE: SOP" in text
    first = sec + 2 if is_sop else sec + 1
    rows = [ln.split() for ln in lines[first:first + 100] if ln and ln[0] in "-0123456789"]
    choice = int(rng.integers(10))

    def put(rows_):
        body = lines[:first] + [" ".join(r) for r in rows_] + ["EOF"]
        return ("\n".join(body) + "\n").encode()

    n = len(rows)
    if choice == 0:
        key = _pick(rng, ["TYPE", "DIMENSION", "EDGE_WEIGHT_TYPE", "EDGE_WEIGHT_FORMAT"])
        return f"tsp:delete-{key}", "\n".join(ln for ln in lines if not ln.startswith(key)).encode() + b"\n", "reject"
    if choice == 1:
        value = _pick(rng, ["0", "-3", "abc", str(n + 1), str(n - 1), "1e12", "99999999999"])
        out = [f"DIMENSION: {value}" if ln.startswith("DIMENSION") else ln for ln in lines]
        if is_sop and value.lstrip("-").isdigit():
            out[sec + 1] = value
        return "tsp:dimension", ("\n".join(out) + "\n").encode(), "reject"
    if choice == 2:
        i, j = int(rng.integers(n)), int(rng.integers(n))
        while i == j or (is_sop and (rows[i][j] == "-1" or j == 0 or i == n - 1)):
            i, j = int(rng.integers(n)), int(rng.integers(n))
        rows[i][j] = _pick(rng, ["inf", "nan", "1e400", "abc", "-5", "1e999", "-inf"])
        return "tsp:bad-weight", put(rows), "reject"
    if choice == 3:  # every weight about 1e300: the sums overflow
        big = [[r[k] if (r[k] == "-1" or k == idx) else "1e300" for k in range(len(r))] for idx, r in enumerate(rows)]
        return "tsp:overflow-1e300", put(big), "reject"
    if choice == 4:
        k = int(rng.integers(n))
        rows[k] = rows[k][:-1]
        return "tsp:short-row", put(rows), "reject"
    if choice == 5:
        cut = int(rng.integers(sec + 1, len(text.rstrip())))
        return "tsp:truncated", text[:cut].encode(), "reject"
    if choice == 6:
        return "tsp:type", text.replace("TYPE: SOP", "TYPE: TSP").replace("TYPE: ATSP", "TYPE: CVRP").encode(), "reject"
    if choice == 7 and is_sop and n > 3:  # a precedence cycle: a before b and b before a
        a, b = int(rng.integers(1, n - 1)), int(rng.integers(1, n - 1))
        while a == b:
            b = int(rng.integers(1, n - 1))
        rows[a][b] = "-1"
        rows[b][a] = "-1"
        return "tsp:precedence-cycle", put(rows), "reject"
    if choice == 8:
        return "tsp:junk", rng.integers(0, 256, 200, dtype=np.uint8).tobytes(), "reject"
    rows.append(rows[-1])
    return "tsp:extra-row", put(rows), "reject"
