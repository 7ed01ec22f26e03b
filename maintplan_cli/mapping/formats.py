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
# trimesh parses the header and run-length codes (as fast as a reader of our own, and faster
# writing); the geometry follows the binvox spec, not trimesh's
# VoxelGrid (which spans ``scale`` over dim - 1 voxel centres and refuses a non-cubic grid).
def read_binvox(path: str | Path) -> tuple[np.ndarray, np.ndarray, float]:
    """Read a ``.binvox`` file.

    Returns
    -------
    occupied : (nx, ny, nz) bool
    origin : (3,) float, m (the header's translate)
    resolution : float, m (scale / max(dim))
    """
    from trimesh.exchange.binvox import parse_binvox
    from trimesh.voxel.runlength import rle_to_dense

    p = Path(path)
    if not p.is_file():
        raise InputError(f"{p}: no such file (check the --binvox path)")
    with p.open("rb") as f:
        if not f.read(7).startswith(b"#binvox"):
            raise InputError(f"{p}: not a binvox file (first line must be '#binvox 1')")
        f.seek(0)
        try:
            bv = parse_binvox(f)
        except (OSError, ValueError, IndexError) as exc:
            raise InputError(f"{p}: bad binvox header ({exc}; it needs 'dim nx ny nz', 'translate', 'scale', "
                             "'data')") from None
    dims = [int(v) for v in np.atleast_1d(bv.shape)]
    if len(dims) != 3 or min(dims) <= 0:
        raise InputError(f"{p}: binvox header needs 'dim nx ny nz' with positive sizes")
    translate = np.asarray(bv.translate, float).reshape(-1)
    scale = float(bv.scale)
    if translate.size != 3 or not scale > 0:
        raise InputError(f"{p}: binvox header needs 'translate tx ty tz' and a positive 'scale'")
    pairs = bv.rle_data
    if pairs.size % 2:
        raise InputError(f"{p}: binvox data has an odd number of bytes (truncated file?)")
    n, held = int(np.prod(dims)), int(pairs[1::2].sum(dtype=np.int64))
    if held != n:
        raise InputError(f"{p}: binvox data holds {held} voxels, dim needs {n}")
    flat = rle_to_dense(pairs, dtype=bool)
    nx, ny, nz = dims
    occ = flat.reshape(nx, nz, ny).transpose(0, 2, 1)  # stored x, z, y (y fastest)
    return np.ascontiguousarray(occ), translate, scale / max(dims)


def binvox_bytes(occupied: np.ndarray, origin, resolution: float) -> bytes:
    """Encode a (nx, ny, nz) occupancy as ``.binvox`` bytes (lossless for a cubic voxel size):
    ``translate`` the lower corner, ``scale`` the longest edge, as the spec says."""
    from trimesh.exchange.binvox import binvox_header
    from trimesh.voxel.runlength import dense_to_rle

    occ = np.asarray(occupied, dtype=bool)
    nx, ny, nz = occ.shape
    flat = np.ascontiguousarray(occ.transpose(0, 2, 1)).reshape(-1).view(np.uint8)
    rle = dense_to_rle(flat, dtype=np.uint8)  # runs of at most 255
    o = [repr(float(x)) for x in origin]
    header = binvox_header((nx, ny, nz), o, repr(float(resolution) * max(nx, ny, nz)))
    return header.encode("ascii") + rle.tobytes()
