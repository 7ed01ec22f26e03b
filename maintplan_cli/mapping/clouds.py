"""Point-cloud and depth-frame files: PLY (through trimesh), PCD (through pypcd4: ascii,
binary and binary_compressed, the PCL default), NPY.

Only the ``x, y, z`` fields are read. ``.npy`` holds (n, 3) points or an (h, w) depth
frame (m along the camera's +z; 0 or NaN = no return). NaN points are kept: the caller
counts and drops them (an organised cloud marks no return with NaN).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from maintplan_cli.errors import InputError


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
    """Vertices of a PLY (ascii, binary little or big endian; a mesh's vertices too), by trimesh."""
    from trimesh.exchange.ply import load_ply

    with p.open("rb") as f:
        if f.read(3) != b"ply":
            raise InputError(f"{p}: not a PLY file (no 'ply' magic)")
        f.seek(0)
        try:
            d = load_ply(f, prefer_color=None)
        except Exception as exc:  # trimesh raises ValueError/KeyError/IndexError on a bad header or body
            raise InputError(f"{p}: not a readable PLY ({type(exc).__name__}: {exc})") from None
    v = np.asarray(d.get("vertices", np.empty((0, 3))), dtype=np.float64)
    if v.ndim != 2 or v.shape[1] != 3:
        raise InputError(f"{p}: the vertex element has no x, y, z properties")
    return v


def _read_pcd(p: Path) -> np.ndarray:
    """x, y, z of a PCD (v0.7 / .7; ascii, binary or binary_compressed), by pypcd4."""
    from pypcd4 import PointCloud

    try:
        pc = PointCloud.from_path(p)
    except Exception as exc:  # pydantic ValidationError, ValueError, struct/lzf errors on a bad file
        first = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
        raise InputError(f"{p}: not a readable PCD ({first})") from None
    if not all(a in pc.fields for a in "xyz"):
        raise InputError(f"{p}: PCD FIELDS {' '.join(pc.fields)} has no x y z")
    return np.asarray(pc.numpy(("x", "y", "z")), dtype=np.float64).reshape(-1, 3)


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
