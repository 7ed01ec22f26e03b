"""Occupancy-grid file formats: ``.npy`` (+ origin/resolution) and ``.binvox``.

``.npy``: any integer/bool/float array of 3 dimensions, index order x, y, z; 0 = free,
any other value = occupied; origin and resolution are given separately.

``.binvox`` (Patrick Min's format): an ASCII header ``#binvox 1``, ``dim nx ny nz``,
``translate tx ty tz``, ``scale s``, ``data``, then run-length pairs (value, count
1..255) over voxels in x-z-y order (y fastest, then z, then x: ``index = x * wz * wy +
z * wy + y``). ``translate`` is the grid's lower corner and ``scale`` its longest
edge, so a voxel is ``scale / max(dim)`` wide.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from maintplan_cli.errors import InputError


# --------------------------------------------------------------------------- npy
def read_npy_grid(path: str | Path) -> np.ndarray:
    """(nx, ny, nz) bool occupancy from a ``.npy`` file (0 = free, else occupied)."""
    p = Path(path)
    if not p.is_file():
        raise InputError(f"{p}: no such file (check the --npy path)")
    try:
        arr = np.load(p, allow_pickle=False)
    except Exception as exc:  # ValueError, OSError, pickle refusal
        raise InputError(f"{p}: not a readable .npy array ({exc})") from None
    if arr.ndim != 3 or min(arr.shape) <= 0:
        raise InputError(f"{p}: expected a non-empty 3-D array (x, y, z), got shape {list(arr.shape)}")
    if arr.dtype.kind not in "biuf":
        raise InputError(f"{p}: dtype {arr.dtype} is not numeric or bool")
    if arr.dtype.kind == "f" and not np.all(np.isfinite(arr)):
        raise InputError(f"{p}: contains NaN or infinity (write 0 for free, 1 for occupied)")
    return arr != 0


def write_npy_grid(path: str | Path, occupied: np.ndarray) -> bytes:
    """Bytes of a uint8 ``.npy`` (1 = occupied) for ``atomic_write_bytes``; also returned."""
    import io

    buf = io.BytesIO()
    np.save(buf, np.ascontiguousarray(occupied, dtype=np.uint8), allow_pickle=False)
    return buf.getvalue()


# --------------------------------------------------------------------------- binvox
def read_binvox(path: str | Path) -> tuple[np.ndarray, np.ndarray, float]:
    """Read a ``.binvox`` file.

    Returns
    -------
    occupied : (nx, ny, nz) bool
    origin : (3,) float, m (the header's translate)
    resolution : float, m (scale / max(dim))
    """
    p = Path(path)
    if not p.is_file():
        raise InputError(f"{p}: no such file (check the --binvox path)")
    raw = p.read_bytes()
    where = str(p)
    pos = 0

    def line() -> str:
        nonlocal pos
        end = raw.find(b"\n", pos)
        if end < 0:
            raise InputError(f"{where}: truncated binvox header (no 'data' line)")
        text = raw[pos:end].decode("ascii", "replace").strip()
        pos = end + 1
        return text

    if not line().startswith("#binvox"):
        raise InputError(f"{where}: not a binvox file (first line must be '#binvox 1')")
    dims = translate = scale = None
    while True:
        text = line()
        if text == "data":
            break
        key, *vals = text.split()
        try:
            if key == "dim":
                dims = [int(v) for v in vals]
            elif key == "translate":
                translate = [float(v) for v in vals]
            elif key == "scale":
                scale = float(vals[0])
        except (ValueError, IndexError):
            raise InputError(f"{where}: bad binvox header line {text!r}") from None
    if dims is None or len(dims) != 3 or min(dims) <= 0:
        raise InputError(f"{where}: binvox header needs 'dim nx ny nz' with positive sizes")
    translate = translate or [0.0, 0.0, 0.0]
    scale = 1.0 if scale is None else scale
    if len(translate) != 3 or not scale > 0:
        raise InputError(f"{where}: binvox header needs 'translate tx ty tz' and a positive 'scale'")
    pairs = np.frombuffer(raw[pos:], dtype=np.uint8)
    if pairs.size % 2:
        raise InputError(f"{where}: binvox data has an odd number of bytes (truncated file?)")
    values, counts = pairs[0::2], pairs[1::2].astype(np.int64)
    n = int(np.prod(dims))
    if int(counts.sum()) != n:
        raise InputError(f"{where}: binvox data holds {int(counts.sum())} voxels, dim needs {n}")
    flat = np.repeat(values != 0, counts)
    nx, ny, nz = dims
    occ = flat.reshape(nx, nz, ny).transpose(0, 2, 1)  # stored x, z, y (y fastest)
    return np.ascontiguousarray(occ), np.asarray(translate, float), float(scale) / max(dims)


def binvox_bytes(occupied: np.ndarray, origin, resolution: float) -> bytes:
    """Encode a (nx, ny, nz) occupancy as ``.binvox`` bytes (lossless for a cubic voxel size)."""
    occ = np.ascontiguousarray(np.asarray(occupied, dtype=bool))
    nx, ny, nz = occ.shape
    flat = occ.transpose(0, 2, 1).reshape(-1).astype(np.uint8)
    # run-length encode with runs of at most 255
    change = np.flatnonzero(np.diff(flat)) + 1
    starts = np.concatenate([[0], change])
    lengths = np.diff(np.concatenate([starts, [flat.size]]))
    vals = flat[starts]
    reps = (lengths + 254) // 255
    v = np.repeat(vals, reps)
    c = np.full(v.size, 255, dtype=np.int64)
    last = np.cumsum(reps) - 1
    c[last] = lengths - 255 * (reps - 1)
    body = np.empty(2 * v.size, dtype=np.uint8)
    body[0::2], body[1::2] = v, c
    o = [repr(float(x)) for x in origin]
    header = (f"#binvox 1\ndim {nx} {ny} {nz}\ntranslate {o[0]} {o[1]} {o[2]}\n"
              f"scale {float(resolution) * max(nx, ny, nz)!r}\ndata\n").encode("ascii")
    return header + body.tobytes()
