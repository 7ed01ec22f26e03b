"""Small models shared by several kinds."""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field, field_validator

from maintplan_cli.artifacts.envelope import Strict
from maintplan_cli.geometry.poses import pose_matrix

SDoF = Literal["fix", "lin", "rot", "fits", "agpp", "free"]
Op = Literal["move", "twist", "pull", "put"]
AXES = ("+x", "-x", "+y", "-y", "+z", "-z")


def _vec(n: int):
    def check(v: list[float]) -> list[float]:
        if len(v) != n:
            raise ValueError(f"expected {n} numbers, got {len(v)}")
        return v

    return check


class Box(Strict):
    """Axis-aligned box in metres."""

    min: list[float] = Field(description="[x, y, z] lower corner, m")
    max: list[float] = Field(description="[x, y, z] upper corner, m")

    @field_validator("min", "max")
    @classmethod
    def _three(cls, v: list[float]) -> list[float]:
        return _vec(3)(v)

    @field_validator("max")
    @classmethod
    def _ordered(cls, v, info):
        lo = info.data.get("min")
        if lo is not None and any(b <= a for a, b in zip(lo, v)):
            raise ValueError("max must exceed min on every axis (the box has zero or negative size)")
        return v


class Pose(Strict):
    position: list[float] = Field(default_factory=lambda: [0.0, 0.0, 0.0], description="[x, y, z] in metres")
    quaternion: list[float] = Field(
        default_factory=lambda: [0.0, 0.0, 0.0, 1.0], description="[x, y, z, w], scalar last, unit norm"
    )

    @field_validator("position")
    @classmethod
    def _three(cls, v: list[float]) -> list[float]:
        if len(v) != 3:
            raise ValueError("position needs 3 numbers [x, y, z]")
        return v

    @field_validator("quaternion")
    @classmethod
    def _unit(cls, v: list[float]) -> list[float]:
        if len(v) != 4:
            raise ValueError("quaternion needs 4 numbers [x, y, z, w]")
        n = float(np.linalg.norm(v))
        if abs(n - 1.0) > 1e-3:
            raise ValueError(f"quaternion norm is {n:.4g}, not 1 (normalise it)")
        return v

    def matrix(self) -> np.ndarray:
        """(4, 4) float homogeneous transform."""
        return pose_matrix(self.position, self.quaternion)

    @classmethod
    def from_matrix(cls, T: np.ndarray) -> Pose:
        """The pose of a (4, 4) rigid transform, with the quaternion's sign canonical (w >= 0)."""
        from scipy.spatial.transform import Rotation  # scipy.spatial costs ~0.3 s; every artifact imports this module

        q = Rotation.from_matrix(np.asarray(T)[:3, :3]).as_quat()
        if q[3] < 0:  # canonical sign: w >= 0, so equal poses serialise identically
            q = -q
        return cls(position=[float(x) for x in np.asarray(T)[:3, 3]], quaternion=[float(x) for x in q])
