"""Array aliases used in signatures and docstrings (shapes are given in docstrings)."""

from __future__ import annotations

from typing import Annotated

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]
BoolArray = NDArray[np.bool_]
Vec3 = Annotated[FloatArray, (3,)]
Mat4 = Annotated[FloatArray, (4, 4)]
