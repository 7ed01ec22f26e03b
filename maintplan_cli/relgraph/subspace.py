"""``getSubSpace``: the disassembly space W_D(FG_SSR, f) of one feature (Algorithm 1, line 6).

A feature is a symbolic spatial relation SSR on a feature geometry FG with the feature
vector ``f = [o e]``. Every connection's features are written for its component ``a``:
``e`` points away from the partner ``b``, i.e. along a direction ``a`` may leave in;
for ``b`` the same feature is used with ``-e``. The table of cells:

=============  ==========================  ==========================================
SSR            FG                          W_D (translations) and rotation left
=============  ==========================  ==========================================
congruent      plane, line, point, circle  closed half-space ``{d : d . e >= 0}`` (a
                                           hemisphere of S): face, edge, point or ring
                                           contact stops motion into the partner only
concentric     line, circle                ``{+e, -e}`` (only ``+e`` when ``blind``), a
                                           pin in a hole / hose on a nipple; rotation
                                           about ``e`` stays free
concentric     plane, point                ``{+e}``: a face or a centre point seated on
                                           the axis stops ``-e``; rotation about ``e``
screwed        any                         no translation; rotation about ``e`` only
=============  ==========================  ==========================================

Membership of a direction in a cell is tested with the one angular tolerance
``Tolerances.angular``: ``d . e >= -sin(tol)`` for half-spaces and ``angle(d, +-e) <= tol``
for axes, so exact candidate rays on a boundary stay inside despite round-off.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from maintplan_cli.geometry.tol import DEFAULT, Tolerances

HALFSPACE = "halfspace"
AXIS = "axis"
NONE = "none"

SSRS = ("concentric", "congruent", "screwed")
FGS = ("plane", "line", "point", "circle")


@dataclass(frozen=True)
class SubSpace:
    """W_D of one feature seen from one component.

    Attributes
    ----------
    kind : ``"halfspace"``, ``"axis"`` or ``"none"`` (no translation)
    e : (3,) float, unit normal (half-space) or axis, already signed for the component
    both_ways : for ``axis``: ``-e`` is allowed too
    rotation : rotation about ``e`` through ``origin`` is left by this feature
    origin : (3,) float, m, a point of the feature (on the axis for concentric/screwed)
    """

    kind: str
    e: np.ndarray
    both_ways: bool
    rotation: bool
    origin: np.ndarray


def get_sub_space(
    ssr: str, fg: str, origin: np.ndarray, e: np.ndarray, *, blind: bool = False, sign: float = 1.0
) -> SubSpace:
    """getSubSpace(FG_SSR, f): the disassembly space of one feature (see the module table).

    Parameters
    ----------
    ssr, fg : the cell, e.g. ``"concentric"``, ``"circle"``
    origin : (3,) float, o, m
    e : (3,) float, unit normal or axis written for component ``a``
    blind : the hole or shoulder stops one way (concentric only)
    sign : +1 for component ``a``, -1 for ``b`` (which leaves along ``-e``)
    """
    e = np.asarray(e, dtype=np.float64) * sign
    o = np.asarray(origin, dtype=np.float64)
    if ssr == "congruent":
        if fg not in FGS:
            raise ValueError(f"unknown feature geometry {fg!r} (use one of {', '.join(FGS)})")
        return SubSpace(HALFSPACE, e, False, False, o)
    if ssr == "concentric":
        if fg in ("line", "circle"):
            return SubSpace(AXIS, e, not blind, True, o)
        if fg in ("plane", "point"):
            return SubSpace(AXIS, e, False, True, o)
        raise ValueError(f"unknown feature geometry {fg!r} (use one of {', '.join(FGS)})")
    if ssr == "screwed":
        if fg not in FGS:
            raise ValueError(f"unknown feature geometry {fg!r} (use one of {', '.join(FGS)})")
        return SubSpace(NONE, e, False, True, o)
    raise ValueError(f"unknown symbolic spatial relation {ssr!r} (use one of {', '.join(SSRS)})")


def halfspace_eps(tol: Tolerances = DEFAULT) -> float:
    """Slack of the half-space test ``d . e >= -eps`` (sin of the angular tolerance)."""
    return math.sin(tol.angular)


def axis_cos(tol: Tolerances = DEFAULT) -> float:
    """Threshold of the axis test ``|d . e| >= cos(tol)``."""
    return math.cos(tol.angular)


def halfspaces_mask(dirs: np.ndarray, normals: np.ndarray, tol: Tolerances = DEFAULT) -> np.ndarray:
    """Directions inside every half-space ``{d . n >= 0}``.

    Parameters
    ----------
    dirs : (m, 3) float, unit directions
    normals : (h, 3) float, unit normals

    Returns
    -------
    mask : (m,) bool
    """
    if len(normals) == 0:
        return np.ones(len(dirs), dtype=bool)
    # (h, m): one contiguous row per half-space, so the AND runs along rows (several
    # times faster than reducing a (m, h) array over its short axis)
    dots = np.asarray(normals, dtype=np.float64) @ np.asarray(dirs).T
    return np.logical_and.reduce(dots >= -halfspace_eps(tol), axis=0)


def axis_mask(dirs: np.ndarray, e: np.ndarray, both_ways: bool, tol: Tolerances = DEFAULT) -> np.ndarray:
    """Directions within the angular tolerance of ``+e`` (or ``-e`` when ``both_ways``)."""
    c = dirs @ e
    cos_t = axis_cos(tol)
    return (c >= cos_t) | (c <= -cos_t) if both_ways else c >= cos_t
