"""Point-cloud and depth-frame files: PLY (ascii / binary little endian), PCD (ascii / binary), NPY.

Only the ``x, y, z`` fields are read. ``.npy`` holds (n, 3) points or an (h, w) depth
frame (m along the camera's +z; 0 or NaN = no return).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from maintplan_cli.errors import InputError

_PLY_TYPES = {"char": "i1", "int8": "i1", "uchar": "u1", "uint8": "u1", "short": "i2", "int16": "i2",
              "ushort": "u2", "uint16": "u2", "int": "i4", "int32": "i4", "uint": "u4", "uint32": "u4",
              "float": "f4", "float32": "f4", "double": "f8", "float64": "f8"}


def read_cloud(path: str | Path) -> np.ndarray:
    """(n, 3) float64 points, or (h, w) depth for a 2-D ``.npy``; NaN rows are kept (the caller counts them)."""
    p = Path(path)
    if not p.is_file():
        raise InputError(f"{p}: no such file (check the --cloud path)")
    suffix = p.suffix.lower()
    if suffix == ".npy":
        try:
            arr = np.load(p, allow_pickle=False)
        except Exception as exc:
            raise InputError(f"{p}: not a readable .npy array ({exc})") from None
        if arr.ndim == 2 and arr.shape[1] == 3 and arr.dtype.kind in "fiu":
            return arr.astype(np.float64)
        if arr.ndim == 2 and arr.dtype.kind in "fiu":
            return arr.astype(np.float64)  # depth frame
        raise InputError(f"{p}: expected (n, 3) points or an (h, w) depth frame, got shape {list(arr.shape)}")
    if suffix == ".ply":
        return _read_ply(p)
    if suffix == ".pcd":
        return _read_pcd(p)
    raise InputError(f"{p}: unknown cloud format {suffix!r} (use .ply, .pcd or .npy)")


def _read_ply(p: Path) -> np.ndarray:
    raw = p.read_bytes()
    end = raw.find(b"end_header")
    if not raw.startswith(b"ply") or end < 0:
        raise InputError(f"{p}: not a PLY file (no 'ply' magic or 'end_header')")
    header = raw[:end].decode("ascii", "replace").splitlines()
    body = raw[raw.index(b"\n", end) + 1:]
    fmt, count, props, in_vertex, before = None, 0, [], False, 0
    for line in header:
        parts = line.split()
        if not parts:
            continue
        if parts[0] == "format":
            fmt = parts[1]
        elif parts[0] == "element":
            in_vertex = parts[1] == "vertex"
            if in_vertex:
                count = int(parts[2])
            elif count == 0:
                before += 1  # elements before the vertices are not supported below
        elif parts[0] == "property" and in_vertex:
            if parts[1] == "list":
                raise InputError(f"{p}: list properties in the vertex element are not supported")
            if parts[1] not in _PLY_TYPES:
                raise InputError(f"{p}: unknown PLY property type {parts[1]!r}")
            props.append((parts[2], _PLY_TYPES[parts[1]]))
    names = [n for n, _ in props]
    if not all(a in names for a in "xyz"):
        raise InputError(f"{p}: the vertex element has no x, y, z properties")
    if fmt == "ascii":
        rows = body.decode("ascii", "replace").split("\n")[:count]
        try:
            data = np.array([[float(v) for v in r.split()[: len(props)]] for r in rows], dtype=float)
        except ValueError:
            raise InputError(f"{p}: bad number in the ASCII vertex list") from None
        if data.shape != (count, len(props)):
            raise InputError(f"{p}: expected {count} vertices of {len(props)} values")
        return data[:, [names.index(a) for a in "xyz"]]
    if fmt not in ("binary_little_endian", "binary_big_endian"):
        raise InputError(f"{p}: unsupported PLY format {fmt!r}")
    order = "<" if fmt == "binary_little_endian" else ">"
    dt = np.dtype([(n, order + t) for n, t in props])
    if len(body) < count * dt.itemsize:
        raise InputError(f"{p}: truncated PLY ({len(body)} bytes for {count} vertices)")
    rec = np.frombuffer(body, dtype=dt, count=count)
    return np.stack([rec[a].astype(np.float64) for a in "xyz"], axis=1)


def _read_pcd(p: Path) -> np.ndarray:
    raw = p.read_bytes()
    pos, fields, sizes, types, counts, npts, data_kind = 0, [], [], [], [], 0, None
    while pos < len(raw):
        end = raw.find(b"\n", pos)
        end = len(raw) if end < 0 else end
        line = raw[pos:end].decode("ascii", "replace").strip()
        pos = end + 1
        if not line or line.startswith("#"):
            continue
        key, *vals = line.split()
        key = key.upper()
        if key == "FIELDS":
            fields = vals
        elif key == "SIZE":
            sizes = [int(v) for v in vals]
        elif key == "TYPE":
            types = vals
        elif key == "COUNT":
            counts = [int(v) for v in vals]
        elif key == "POINTS":
            npts = int(vals[0])
        elif key == "DATA":
            data_kind = vals[0].lower()
            break
    if not all(a in fields for a in "xyz") or data_kind is None:
        raise InputError(f"{p}: PCD header needs FIELDS with x y z and a DATA line")
    counts = counts or [1] * len(fields)
    if data_kind == "ascii":
        try:
            rows = np.array([[float(v) for v in r.split()] for r in raw[pos:].decode().split("\n") if r.strip()])
        except ValueError:
            raise InputError(f"{p}: bad number in the ASCII point list") from None
        cols = np.cumsum([0] + counts)
        return rows[:npts][:, [cols[fields.index(a)] for a in "xyz"]].astype(np.float64)
    if data_kind != "binary":
        raise InputError(f"{p}: PCD DATA {data_kind!r} is not supported (use ascii or binary)")
    kinds = {"F": "f", "I": "i", "U": "u"}
    dt = np.dtype([(f, f"<{kinds[t]}{s}", (c,)) if c > 1 else (f, f"<{kinds[t]}{s}")
                   for f, s, t, c in zip(fields, sizes, types, counts)])
    if len(raw) - pos < npts * dt.itemsize:
        raise InputError(f"{p}: truncated PCD ({npts} points declared)")
    rec = np.frombuffer(raw[pos:], dtype=dt, count=npts)
    return np.stack([rec[a].astype(np.float64) for a in "xyz"], axis=1)


def ply_bytes(points: np.ndarray) -> bytes:
    """Binary little-endian PLY of (n, 3) float32 points."""
    pts = np.ascontiguousarray(points, dtype="<f4")
    header = (f"ply\nformat binary_little_endian 1.0\nelement vertex {len(pts)}\n"
              "property float x\nproperty float y\nproperty float z\nend_header\n").encode("ascii")
    return header + pts.tobytes()


def pcd_bytes(points: np.ndarray) -> bytes:
    """Binary PCD (v0.7) of (n, 3) float32 points."""
    pts = np.ascontiguousarray(points, dtype="<f4")
    header = (f"# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n"
              f"COUNT 1 1 1\nWIDTH {len(pts)}\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS {len(pts)}\nDATA binary\n")
    return header.encode("ascii") + pts.tobytes()
