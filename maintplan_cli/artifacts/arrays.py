"""Large numpy arrays embedded in an artifact: zlib-compressed, base64, exact.

The one codec of the artifacts. An ``EncodedArray`` keeps the artifact a single text
file while storing a 256^3 voxel grid in a few hundred kilobytes. The payload is one
zlib stream of the C-order little-endian bytes (bool as uint8 0/1), or the plain bytes
when zlib does not pay. Large payloads are deflated in chunks on several threads (zlib
releases the GIL), as pigz does: each chunk is raw deflate ended by a sync flush, the
last one by a final block, behind one zlib header and the adler-32 of the whole; a
payload of one chunk is exactly what ``zlib.compress`` gives. Output depends only on
the array (fixed chunk size and level), so equal arrays give byte-identical artifacts.
"""

from __future__ import annotations

import base64
import math
import zlib
from concurrent.futures import ThreadPoolExecutor
from typing import Literal

import numpy as np
from pydantic import Field, PrivateAttr, field_validator, model_validator

from maintplan_cli.artifacts.envelope import Strict

_DTYPES = {"bool", "uint8", "int8", "uint16", "int16", "uint32", "int32", "int64", "float32", "float64"}
# zlib level 6 is the usual speed/size balance; level 1 is ~3x faster on 256^3 grids
# and only ~10 % larger, which matters for the 0.5 s read/write target.
_LEVEL = 1
_CHUNK = 1 << 23  # 8 MiB per thread task

# an array whose first _PROBE bytes do not shrink below _WORTH of their size is stored
# uncompressed: zlib runs at ~35 MB/s on incompressible float data
_PROBE = 1 << 14
_WORTH = 0.9


class _Decoded:
    """The array decoded at validation; derived from the fields, so never part of equality."""

    __slots__ = ("array",)

    def __init__(self, array: np.ndarray | None = None):
        self.array = array

    def __eq__(self, other: object) -> bool:
        return isinstance(other, _Decoded)

    __hash__ = None  # type: ignore[assignment]


class EncodedArray(Strict):
    """A numpy array stored as base64(zlib(C-order bytes)), or base64(bytes) when zlib does not pay."""

    encoding: Literal["zlib+base64", "base64"] = Field(
        default="zlib+base64", description="zlib+base64, or base64 for incompressible data (e.g. random floats)")
    dtype: str = Field(description="numpy dtype name, little-endian")
    shape: list[int] = Field(description="array shape")
    data: str = Field(description="base64 of the (zlib-compressed) C-order bytes")

    @field_validator("dtype")
    @classmethod
    def _known_dtype(cls, v: str) -> str:
        if v not in _DTYPES:
            raise ValueError(f"unsupported dtype {v!r} (use one of {sorted(_DTYPES)})")
        return v

    @field_validator("shape")
    @classmethod
    def _non_negative(cls, v: list[int]) -> list[int]:
        if any(s < 0 for s in v):
            raise ValueError("shape entries must be >= 0")
        return v

    _decoded: _Decoded = PrivateAttr(default_factory=_Decoded)

    @model_validator(mode="after")
    def _payload(self) -> EncodedArray:
        # decoded once here, so that a payload that disagrees with dtype and shape (or holds NaN)
        # is an error of the file being read, not a crash of the stage that uses it later;
        # decode_array returns this array, so the work is not done twice
        arr = _decode(self)
        if arr.dtype.kind == "f" and arr.size and not np.isfinite(arr).all():
            raise ValueError(f"array payload holds NaN or infinity ({int((~np.isfinite(arr)).sum())} entries)")
        arr.flags.writeable = False
        self._decoded = _Decoded(arr)
        return self

    def to_numpy(self) -> np.ndarray:
        """Decode into a new, writeable array; raises ValueError when the payload does not match."""
        return decode_array(self).copy()


def _deflate(view: memoryview, last: bool) -> bytes:
    c = zlib.compressobj(_LEVEL, zlib.DEFLATED, -15)
    return c.compress(view) + c.flush(zlib.Z_FINISH if last else zlib.Z_SYNC_FLUSH)


def _zlib_stream(buf: memoryview, pool: ThreadPoolExecutor | None) -> bytes:
    """One zlib stream of ``buf``; chunk-wise on ``pool`` when it is longer than one chunk."""
    n = len(buf)
    if pool is None or n <= _CHUNK:
        return zlib.compress(buf, _LEVEL)
    starts = list(range(0, n, _CHUNK))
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


def _encode(arr: np.ndarray, pool: ThreadPoolExecutor | None, probe: bool) -> EncodedArray:
    name = "bool" if arr.dtype == np.bool_ else arr.dtype.name
    if name not in _DTYPES:
        raise ValueError(f"cannot encode dtype {name!r} (use one of {sorted(_DTYPES)})")
    buf = _bytes_view(arr)
    head = buf[:_PROBE]
    if probe and len(buf) > _PROBE and len(zlib.compress(head, _LEVEL)) > _WORTH * len(head):
        return EncodedArray.model_construct(encoding="base64", dtype=name, shape=list(arr.shape),
                                            data=base64.b64encode(buf).decode("ascii"))
    # built from an array: nothing to check (the payload check decodes, which is for files read)
    return EncodedArray.model_construct(encoding="zlib+base64", dtype=name, shape=list(arr.shape),
                                        data=base64.b64encode(_zlib_stream(buf, pool)).decode("ascii"))


def encode_array(arr: np.ndarray) -> EncodedArray:
    """Encode an array exactly (dtype and shape kept); incompressible data is stored plain."""
    return _encode(np.asarray(arr), None, probe=True)


def encode_arrays(*arrays: np.ndarray) -> list[EncodedArray]:
    """Encode large arrays (voxel grids) exactly, deflating each on several threads; always zlib."""
    with ThreadPoolExecutor(max_workers=3) as pool:
        return [_encode(np.asarray(a), pool, probe=False) for a in arrays]


def decode_array(enc: EncodedArray) -> np.ndarray:
    """Decode without extra copies; the result may be read-only (copy before writing).

    Raises ValueError when the payload is corrupt or does not match dtype and shape.
    """
    cached = getattr(enc, "_decoded", None)
    if cached is not None and cached.array is not None:
        return cached.array
    return _decode(enc)


# the largest array an artifact may hold: 2^31 entries (a 1290^3 voxel grid, 8 GB as float32)
MAX_ENTRIES = 1 << 31


def _decode(enc: EncodedArray) -> np.ndarray:
    dt = np.dtype(np.uint8 if enc.dtype == "bool" else enc.dtype).newbyteorder("<")
    entries = math.prod(enc.shape)
    if entries > MAX_ENTRIES:
        raise ValueError(f"array shape {enc.shape} has {entries:.3g} entries, more than the limit {MAX_ENTRIES:.3g}")
    expected = entries * dt.itemsize
    try:
        raw = base64.b64decode(enc.data.encode("ascii"), validate=True)
        if enc.encoding == "zlib+base64":
            z = zlib.decompressobj()
            raw = z.decompress(raw, expected + 1)  # never inflate beyond what the shape needs
            if not z.eof and len(raw) <= expected:
                raise zlib.error("the stream ends early")
    except Exception as exc:  # binascii.Error, zlib.error
        raise ValueError(f"array payload is corrupt ({exc})") from None
    if len(raw) != expected:
        raise ValueError(f"array payload has {len(raw)} bytes, shape {enc.shape} needs {expected}")
    arr = np.frombuffer(raw, dtype=dt).reshape(enc.shape)
    if enc.dtype == "bool":
        if arr.size and arr.max() > 1:
            raise ValueError("bool array payload holds values other than 0 and 1")
        return arr.view(np.bool_)
    return arr if dt.isnative else arr.astype(dt.newbyteorder("="))
