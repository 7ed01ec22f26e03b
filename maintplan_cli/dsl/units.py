"""The ``units`` header item: the program's units and their factors to SI.

Files and code are SI everywhere (DESIGN.md); a program may be written in the units a
technician reads best (``units mm, deg;``) and the interpreter converts each value once,
here. Without a ``units`` item, a program is in metres, newtons, newton metres and radians.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

#: unit -> (dimension, factor to the SI unit)
UNITS: dict[str, tuple[str, float]] = {
    "m": ("length", 1.0),
    "cm": ("length", 1e-2),
    "mm": ("length", 1e-3),
    "N": ("force", 1.0),
    "kN": ("force", 1e3),
    "Nm": ("torque", 1.0),
    "Nmm": ("torque", 1e-3),
    "rad": ("angle", 1.0),
    "deg": ("angle", math.pi / 180.0),
}
DIMENSION_OF = {u: d for u, (d, _) in UNITS.items()}
SI = {"length": "m", "force": "N", "torque": "Nm", "angle": "rad"}


@dataclass(frozen=True)
class Units:
    """Chosen unit per dimension (defaults: SI)."""

    length: str = "m"
    force: str = "N"
    torque: str = "Nm"
    angle: str = "rad"

    def with_unit(self, unit: str) -> Units:
        return replace(self, **{UNITS[unit][0]: unit})

    def factor(self, dimension: str) -> float:
        """Multiply a value in this program's unit of ``dimension`` by this to get SI."""
        return UNITS[getattr(self, dimension)][1]

    def names(self) -> list[str]:
        return [self.length, self.force, self.torque, self.angle]
