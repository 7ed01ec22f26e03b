"""Small models shared by several kinds."""

from __future__ import annotations

import math
from typing import Annotated, Literal

import numpy as np
from pydantic import Field, field_validator

from maintplan_cli.artifacts.envelope import Strict
from maintplan_cli.geometry.poses import pose_matrix

# numbers in their range (every artifact field with a meaning that bounds it uses one)
Probability = Annotated[float, Field(ge=0, le=1)]
NonNegative = Annotated[float, Field(ge=0)]
Positive = Annotated[float, Field(gt=0)]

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
        n = math.hypot(*v)  # (no overflow warning for huge entries: the norm is just inf)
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


def find_cycle(after: dict[str, list[str]]) -> list[str] | None:
    """A cycle of ``after`` (node -> the nodes that must come before it) as ``[a, b, ..., a]``, or None.

    Iterative depth-first search: a hand-written file can hold thousands of entries.
    """
    state: dict[str, int] = {}
    for root in after:
        if state.get(root):
            continue
        stack = [(root, iter(after.get(root, ())))]
        path = [root]
        state[root] = 1
        while stack:
            node, it = stack[-1]
            nxt = next(it, None)
            if nxt is None:
                state[node] = 2
                stack.pop()
                path.pop()
                continue
            s = state.get(nxt, 0)
            if s == 1:
                return path[path.index(nxt):] + [nxt]
            if s == 0:
                state[nxt] = 1
                stack.append((nxt, iter(after.get(nxt, ()))))
                path.append(nxt)
    return None


def duplicate(items: list[str]) -> str | None:
    """The first item listed twice, or None."""
    seen: set[str] = set()
    for x in items:
        if x in seen:
            return x
        seen.add(x)
    return None
