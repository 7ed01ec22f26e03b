"""Fast, exact encoding of the voxel map's big arrays into ``EncodedArray`` (zlib + base64).

The bytes are the same kind ``artifacts.arrays`` reads (one zlib stream of the C-order
little-endian array), so every reader of the artifact decodes them with
``EncodedArray.to_numpy``. Writing is faster because the stream is deflated in chunks on
several threads (zlib releases the GIL), as pigz does: each chunk is raw deflate ended by
a sync flush, the last one by a final block, behind one zlib header and the adler-32 of
the whole. Reading skips the copies a general decoder makes. Output depends only on the
array (fixed chunk size and level), so artifacts stay byte-identical.
"""

from __future__ import annotations

import base64
import zlib
from concurrent.futures import ThreadPoolExecutor

import numpy as np

from maintplan_cli.artifacts.arrays import EncodedArray

_LEVEL = 1  # the level artifacts.arrays uses: ~3x faster than 6, ~10 % larger
_CHUNK = 1 << 23  # 8 MiB per thread task


def _deflate(view: memoryview, last: bool) -> bytes:
    c = zlib.compressobj(_LEVEL, zlib.DEFLATED, -15)
    return c.compress(view) + c.flush(zlib.Z_FINISH if last else zlib.Z_SYNC_FLUSH)


def zlib_parallel(buf: memoryview, pool: ThreadPoolExecutor) -> bytes:
    """One zlib stream of ``buf`` deflated chunk-wise on ``pool``."""
    n = len(buf)
    starts = list(range(0, max(n, 1), _CHUNK))
    check = pool.submit(zlib.adler32, buf)  # overlaps with the deflate tasks
    parts = list(pool.map(lambda s: _deflate(buf[s:s + _CHUNK], s + _CHUNK >= n), starts))
    return b"\x78\x01" + b"".join(parts) + check.result().to_bytes(4, "big")


def _bytes_view(arr: np.ndarray) -> memoryview:
    a = np.ascontiguousarray(arr)
    if a.dtype == np.bool_:
        a = a.view(np.uint8)
    elif a.dtype.byteorder == ">":
        a = a.astype(a.dtype.newbyteorder("<"))
    return memoryview(a.reshape(-1)).cast("B")


def encode_arrays(*arrays: np.ndarray) -> list[EncodedArray]:
    """EncodedArrays of ``arrays`` (bool stored as uint8 0/1, as ``encode_array`` does)."""
    with ThreadPoolExecutor(max_workers=3) as pool:
        streams = [zlib_parallel(_bytes_view(a), pool) for a in arrays]
    return [EncodedArray(dtype="bool" if a.dtype == np.bool_ else a.dtype.name, shape=list(a.shape),
                         data=base64.b64encode(s).decode("ascii")) for a, s in zip(arrays, streams)]


def decode_fast(enc: EncodedArray) -> np.ndarray:
    """Decode without extra copies; the result is read-only (copy before writing)."""
    try:
        raw = base64.b64decode(enc.data.encode("ascii"), validate=True)
        if enc.encoding == "zlib+base64":
            raw = zlib.decompress(raw)
    except Exception as exc:  # binascii.Error, zlib.error
        raise ValueError(f"array payload is corrupt ({exc})") from None
    dt = np.dtype(np.uint8 if enc.dtype == "bool" else enc.dtype).newbyteorder("<")
    expected = int(np.prod(enc.shape, dtype=np.int64)) * dt.itemsize
    if len(raw) != expected:
        raise ValueError(f"array payload has {len(raw)} bytes, shape {enc.shape} needs {expected}")
    arr = np.frombuffer(raw, dtype=dt).reshape(enc.shape)
    if enc.dtype == "bool":
        if arr.size and arr.max() > 1:
            raise ValueError("bool array payload holds values other than 0 and 1")
        return arr.view(np.bool_)
    return arr if dt.isnative else arr.astype(dt.newbyteorder("="))
