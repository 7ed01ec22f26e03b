"""From a disassembly space W_D,i to the symbolic degree of freedom sdof (paper §III.A.1).

sdof ∈ {fix, lin, rot, fits, agpp, free} is read off the **dimension** of the allowed
set of directions (the tolerance-aware rank of the allowed unit vectors):

* no connection                   -> ``free``
* dimension 3 or 2                -> ``agpp`` (a solid cone such as a hemisphere, or a
  planar fan as left by a slot)
* dimension 1 (one axis, one or both ways) -> ``fits`` when a concentric feature along
  that axis holds the component and every concentric feature it has is coaxial with it
  (rotation about the axis stays free: a pin, an unscrewed screw whose head rests on a
  face, a hose on a nipple), else ``lin``
* dimension 0                     -> ``rot`` when a screwed feature holds it and all its
  screwed and concentric features are coaxial (rotation about that one axis is what is
  left; a part held by two parallel screws cannot turn), else ``fix``
"""

from __future__ import annotations

import math

import numpy as np

from maintplan_cli.geometry.tol import DEFAULT, Tolerances

#: relative singular value under which the allowed set counts as flat in that
#: direction. Exact rays are flat to ~1e-16; a sample can slip at most sin(1e-6 rad)
#: off a boundary through the membership tolerance; any genuine cone that 10,000
#: samples can hit is wider than ~0.02 rad. 1e-4 separates the two cleanly.
FLATNESS = 1e-4


#: mean resultant length under which a set has no preferred direction: a full sphere
#: of 10,000 samples has ~0.01, the smallest directed cone (a hemisphere) 0.5.
MEAN_RESULTANT_MIN = 0.05


def dimension(allowed: np.ndarray) -> int:
    """Rank (0..3) of a set of unit directions, tolerance-aware.

    Parameters
    ----------
    allowed : (m, 3) float, unit vectors
    """
    if len(allowed) == 0:
        return 0
    gram = allowed.T @ allowed / len(allowed)
    lam = np.clip(np.linalg.eigvalsh(gram), 0.0, None)
    top = lam[-1]
    if top <= 0:
        return 0
    return int(np.sum(np.sqrt(lam / top) > FLATNESS))


def coaxial(e1: np.ndarray, o1: np.ndarray, e2: np.ndarray, o2: np.ndarray, tol: Tolerances = DEFAULT) -> bool:
    """Two axes (unit ``e``, point ``o``) are the same line, either sense."""
    if abs(abs(float(e1 @ e2)) - 1.0) > 1.0 - math.cos(max(tol.angular, 1e-9)) + 1e-12:
        return False
    off = np.asarray(o2, dtype=float) - np.asarray(o1, dtype=float)
    # |off x e1| without np.cross (called for every pair of axes of every component)
    d2 = float(off @ off) - float(off @ e1) ** 2 / float(e1 @ e1)
    return d2 <= tol.distance**2


def parallel(e1: np.ndarray, e2: np.ndarray, tol: Tolerances = DEFAULT) -> bool:
    return abs(float(e1 @ e2)) >= math.cos(tol.angular)


def classify(
    dim: int,
    allowed_rays: np.ndarray,
    concentric: list[tuple[np.ndarray, np.ndarray]],
    screwed: list[tuple[np.ndarray, np.ndarray]],
    has_connections: bool,
    tol: Tolerances = DEFAULT,
) -> tuple[str, np.ndarray | None, np.ndarray | None]:
    """The sdof rule table of the module docstring.

    Parameters
    ----------
    dim : dimension of the allowed set
    allowed_rays : (k, 3) float, allowed exact candidate rays (used for the axis when dim == 1)
    concentric, screwed : lists of ``(e, o)`` axes (unit, signed for the component) and points, m
    has_connections : the component has at least one active connection

    Returns
    -------
    sdof : str
    rotation_axis : (3,) float or None, free rotation axis (fits, rot)
    rotation_origin : (3,) float or None, a point on it, m
    """
    if not has_connections:
        return "free", None, None
    if dim >= 2:
        return "agpp", None, None
    if dim == 1:
        u = allowed_rays[0]
        along = [(e, o) for e, o in concentric if parallel(e, u, tol)]
        if along:
            e0, o0 = along[0]
            if all(coaxial(e0, o0, e, o, tol) for e, o in concentric):
                axis = u if float(u @ e0) > 0 else -u
                return "fits", axis, o0
        return "lin", None, None
    if screwed:
        e0, o0 = screwed[0]
        if all(coaxial(e0, o0, e, o, tol) for e, o in screwed + concentric):
            return "rot", e0, o0
    return "fix", None, None


def summarize(allowed: np.ndarray) -> tuple[int, list[float] | None, float | None]:
    """n_allowed, unit mean direction and cone half-angle (rad) of the allowed directions.

    The mean is ``None`` for an empty set and for sets without a preferred direction
    (both ways of an axis, a whole plane); the half-angle is then ``None`` too.
    """
    n = int(len(allowed))
    if n == 0:
        return 0, None, None
    m = allowed.sum(axis=0) / n
    norm = float(np.linalg.norm(m))
    if norm < MEAN_RESULTANT_MIN:
        return n, None, None
    mean = m / norm
    cosines = np.clip(allowed @ mean, -1.0, 1.0)
    return n, [float(x) for x in mean], float(np.arccos(cosines.min()))


def extreme_rays(
    rays: np.ndarray, dim: int, normals: np.ndarray, n_axes: int, tol: Tolerances = DEFAULT
) -> np.ndarray:
    """The exact extreme rays of the allowed cone among the allowed candidate rays.

    For a one-dimensional set these are its axis rays (``+e`` and/or ``-e``). For a
    cone of dimension 2 or 3 a ray is an edge when it lies on the boundary of at least
    two independent constraints (the cross products of pairs of normals); a half-space
    or a whole plane has no extreme rays (the list is empty).

    Parameters
    ----------
    rays : (k, 3) float, allowed exact candidate rays
    dim : dimension of the allowed set
    normals : (h, 3) float, the component's half-space normals
    n_axes : number of axis constraints (each holds a ray on two independent planes)
    """
    if len(rays) == 0 or dim == 0:
        return np.zeros((0, 3))
    if dim == 1:
        return rays
    if n_axes:
        return rays  # an axis constraint leaves at most a one-dimensional set
    if len(normals) < 2:
        return np.zeros((0, 3))
    tight = np.abs(rays @ normals.T) <= math.sin(tol.angular) * 10
    keep = []
    for i in range(len(rays)):
        nt = normals[tight[i]]
        if len(nt) >= 2 and np.linalg.matrix_rank(nt, tol=1e-6) >= 2:
            keep.append(i)
    return rays[keep]
