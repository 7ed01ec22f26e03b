"""Small models shared by several kinds."""

from __future__ import annotations

from typing import Literal

from pydantic import Field, field_validator

from maintplan_cli.artifacts.envelope import Strict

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
