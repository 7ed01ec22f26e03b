"""The one place for geometric tolerances.

Every stage takes a ``Tolerances`` (or the default) rather than scattering literals.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Tolerances:
    #: angle (rad) under which two directions count as equal; 1e-6 rad keeps exact
    #: candidate rays (feature axes, cross products of normals) inside a half-space
    #: whose boundary they lie on, despite float round-off.
    angular: float = 1e-6
    #: distance (m) under which two points or planes count as coincident; 10 µm is
    #: below machining tolerances and above float noise on metre-scale assemblies.
    distance: float = 1e-5
    #: radial clearance (m) accepted between coaxial cylinders (the shared peg-in-hole
    #: has 0.056 mm; 0.2 mm covers loose fits without merging distinct diameters).
    radial_clearance: float = 2e-4
    #: minimum overlap area (m^2) for a planar contact: 1 mm^2.
    contact_area: float = 1e-6
    #: rotation matrix orthonormality tolerance when checking rigid transforms.
    rigid: float = 1e-6
    #: shortest certified advance (m of robot motion) of a continuous motion check: a motion
    #: whose bodies pass closer than about this to the margin is rejected (conservative).
    motion: float = 1e-4


DEFAULT = Tolerances()
