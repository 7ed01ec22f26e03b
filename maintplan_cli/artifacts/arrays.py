"""Large numpy arrays embedded in an artifact: zlib-compressed, base64, exact.

An ``EncodedArray`` keeps the artifact a single text file while storing a 256^3
voxel grid in a few hundred kilobytes. Compression is deterministic (fixed level),
so equal arrays give byte-identical artifacts.
"""

from __future__ import annotations

import base64
import zlib
from typing import Literal

import numpy as np
from pydantic import Field, field_validator

from maintplan_cli.artifacts.envelope import Strict

_DTYPES = {"bool", "uint8", "int8", "uint16", "int16", "uint32", "int32", "int64", "float32", "float64"}
# zlib level 6 is the usual speed/size balance; level 1 is ~3x faster on 256^3 grids
# and only ~10 % larger, which matters for the 0.5 s read/write target.
_LEVEL = 1


# an array whose first _PROBE bytes do not shrink below _WORTH of their size is stored
# uncompressed: zlib runs at ~35 MB/s on incompressible float data (a relation graph's
# 10,000 unit directions: 7 ms to encode, 2.4 ms to decode, for 4 % smaller)
_PROBE = 1 << 14
_WORTH = 0.9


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

    def to_numpy(self) -> np.ndarray:
        """Decode; raises ValueError when the payload does not match dtype and shape."""
        try:
            raw = base64.b64decode(self.data.encode("ascii"), validate=True)
            if self.encoding == "zlib+base64":
                raw = zlib.decompress(raw)
        except Exception as exc:  # binascii.Error, zlib.error
            raise ValueError(f"array payload is corrupt ({exc})") from None
        dt = np.dtype(self.dtype).newbyteorder("<")
        expected = int(np.prod(self.shape, dtype=np.int64)) * dt.itemsize
        if len(raw) != expected:
            raise ValueError(f"array payload has {len(raw)} bytes, shape {self.shape} needs {expected}")
        arr = np.frombuffer(raw, dtype=dt).reshape(self.shape)
        return arr.astype(dt.newbyteorder("="), copy=True)


def encode_array(arr: np.ndarray) -> EncodedArray:
    """Encode an array exactly (dtype and shape kept)."""
    a = np.ascontiguousarray(arr)
    if a.dtype == np.bool_:
        payload = a.astype(np.uint8).tobytes()
        name = "bool"
    else:
        name = a.dtype.name
        payload = a.astype(a.dtype.newbyteorder("<"), copy=False).tobytes()
    head = payload[:_PROBE]
    if len(payload) > _PROBE and len(zlib.compress(head, _LEVEL)) > _WORTH * len(head):
        return EncodedArray(encoding="base64", dtype=name, shape=list(a.shape),
                            data=base64.b64encode(payload).decode("ascii"))
    comp = zlib.compress(payload, _LEVEL)
    return EncodedArray(dtype=name, shape=list(a.shape), data=base64.b64encode(comp).decode("ascii"))


def decode_array(enc: EncodedArray) -> np.ndarray:
    arr = enc.to_numpy()
    return arr
