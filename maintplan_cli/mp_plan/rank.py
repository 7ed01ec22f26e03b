"""Eq. (1)'s rank test and the sdof rule on the small sets a re-query meets.

A re-query's allowed set is a handful of exact candidate rays and at most a few dozen
half-space normals, where numpy's per-call overhead (~1-5 us a call) costs more than the
arithmetic. These functions compute what ``RelationQuery.dimension`` and
``relgraph.classify.classify`` compute, with plain floats, in the same order of
operations; ``tests/mp_plan/test_rank.py`` checks them against the numpy versions.

* :func:`probe_margin` -- how far the best interior probe of a cone of half-spaces
  lies inside all of them (sine of the angle); the caller reads rank 3 from a margin
  of at least ``SOLID_MARGIN``, a flat set from a margin <= 1e-9.
* :func:`probe_margin_vector` -- the same with numpy, for large sets.
* :func:`classify_cells` -- the sdof rule table of ``relgraph.classify`` for the
  cells of one answer (``fits``/``lin`` from the first allowed ray, ``rot``/``fix``
  from the coaxiality of the screwed and concentric cells).
"""

from __future__ import annotations

import math

import numpy as np

from maintplan_cli.geometry.tol import Tolerances

Vec = tuple[float, float, float]


def _dot(a: Vec, b: Vec) -> float:
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def _cross(a: Vec, b: Vec) -> Vec:
    return a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]


def _sum(vs) -> Vec:
    x = y = z = 0.0
    for a, b, c in vs:
        x += a
        y += b
        z += c
    return x, y, z


def probe_margin(uniq: list[Vec], ok: list[Vec], eps: float) -> float:
    """Best interior margin of the cone ``{d : d . n >= 0 for n in uniq}`` (distinct normals).

    Probes: the sum of the normals (inside a half-space, a hemisphere's pole); the sum
    of the allowed exact rays ``ok`` (inside a pointed cone, whose extreme rays are among
    them); for coplanar normals (a wedge or a plane, lineality ``L = n0 x n``) the sum of
    the edges ``+-L x n`` that every half-space allows (eps: the membership slack).

    Returns
    -------
    max over unit probes p of min over n of p . n (0.0 when no probe has a length)
    """
    probes = [_sum(uniq)]
    if ok:
        probes.append(_sum(ok))
    if len(uniq) >= 2:
        u0 = uniq[0]
        best, lin = -1.0, None
        for n in uniq[1:]:
            c = _cross(u0, n)
            norm = math.sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2])
            if norm > best:
                best, lin = norm, c
        if best > 1e-9:
            lin = (lin[0] / best, lin[1] / best, lin[2] / best)
            if max(abs(_dot(n, lin)) for n in uniq) < 1e-9:  # coplanar normals
                edges = [_cross(lin, n) for n in uniq]
                edges += [(-x, -y, -z) for x, y, z in edges]
                inside = [e for e in edges if all(_dot(e, n) >= -eps for n in uniq)]
                if inside:
                    probes.append(_sum(inside))
    margin = None
    for p in probes:
        norm = math.sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2])
        if norm > 1e-9:
            p = (p[0] / norm, p[1] / norm, p[2] / norm)
            m = min(_dot(p, n) for n in uniq)
            margin = m if margin is None else max(margin, m)
    return 0.0 if margin is None else margin


def probe_margin_vector(uniq: np.ndarray, ok_rays: np.ndarray, eps: float) -> float:
    """:func:`probe_margin` with numpy: (h, 3) distinct normals, (k, 3) allowed rays."""
    probes = [uniq.sum(axis=0)]
    if len(ok_rays):
        probes.append(ok_rays.sum(axis=0))
    if len(uniq) >= 2:
        u0 = np.broadcast_to(uniq[0], uniq[1:].shape)
        cr = np.stack([u0[:, 1] * uniq[1:, 2] - u0[:, 2] * uniq[1:, 1], u0[:, 2] * uniq[1:, 0] - u0[:, 0] * uniq[1:, 2],
                       u0[:, 0] * uniq[1:, 1] - u0[:, 1] * uniq[1:, 0]], axis=1)
        norms = np.linalg.norm(cr, axis=1)
        if norms.max() > 1e-9:
            lin = cr[int(np.argmax(norms))] / norms.max()
            if float(np.abs(uniq @ lin).max()) < 1e-9:  # coplanar normals: a wedge or a plane
                edges = np.stack([lin[1] * uniq[:, 2] - lin[2] * uniq[:, 1], lin[2] * uniq[:, 0] - lin[0] * uniq[:, 2],
                                  lin[0] * uniq[:, 1] - lin[1] * uniq[:, 0]], axis=1)
                edges = np.concatenate([edges, -edges])
                inside = edges[(edges @ uniq.T >= -eps).all(axis=1)]
                if len(inside):
                    probes.append(inside.sum(axis=0))
    P = np.array(probes)
    norm = np.linalg.norm(P, axis=1)
    P = P[norm > 1e-9] / norm[norm > 1e-9, None]
    return float((P @ uniq.T).min(axis=1).max()) if len(P) else 0.0


def rank(rays: list[Vec], flatness: float) -> int | None:
    """``relgraph.classify.dimension`` of a few unit rays, or None when too close to call.

    Notes
    -----
    The relation graph counts an eigenvalue of ``G = A^T A / m`` when
    ``sqrt(lambda / lambda_max) > flatness``. With ``r0`` the first ray, ``s1`` the
    largest ``|r x r0|`` (at ray ``r1``), ``n`` the unit normal of ``r0, r1`` and ``s2``
    the largest ``|r . n|`` (at ``r2``), and ``1/3 <= lambda_max <= 1``:

    * ``lambda_2 <= s1^2`` (``lambda_2 + lambda_3 = 1 - lambda_1 <= mean |r x r0|^2``) and
      ``lambda_2 >= (1 - |r0 . r1|) / m >= s1^2 / (2 m)`` (Courant-Fischer on span(r0, r1));
    * ``lambda_3 <= s2^2`` and ``lambda_3 >= det Gram(r0, r1, r2) / (9 m) = (s1 s2)^2 / (9 m)``.

    A ratio bounded below ``flatness / 4`` or above ``4 flatness`` is decided here; in
    between (a genuine spread near 1e-4 rad) None sends the caller to numpy's eigvalsh.
    """
    m = len(rays)
    if m == 0:
        return 0
    r0 = rays[0]
    s1, r1 = 0.0, None
    for r in rays:
        c = _cross(r, r0)
        s = c[0] * c[0] + c[1] * c[1] + c[2] * c[2]
        if s > s1:
            s1, r1 = s, c
    s1 = math.sqrt(s1)
    lo, hi = flatness / 4, flatness * 4
    if math.sqrt(3.0) * s1 < lo:
        return 1
    if s1 / math.sqrt(2.0 * m) <= hi:
        return None
    n = (r1[0] / s1, r1[1] / s1, r1[2] / s1)  # r x r0 is normal to the plane of r0 and r
    s2 = max(abs(_dot(r, n)) for r in rays)
    if math.sqrt(3.0) * s2 < lo:
        return 2
    if s1 * s2 / (3.0 * math.sqrt(m)) <= hi:
        return None
    return 3


def coaxial(e1: Vec, o1: Vec, e2: Vec, o2: Vec, tol: Tolerances) -> bool:
    """``relgraph.classify.coaxial`` on plain floats: the same line, either sense."""
    if abs(abs(_dot(e1, e2)) - 1.0) > 1.0 - math.cos(max(tol.angular, 1e-9)) + 1e-12:
        return False
    off = (o2[0] - o1[0], o2[1] - o1[1], o2[2] - o1[2])
    d2 = _dot(off, off) - _dot(off, e1) ** 2 / _dot(e1, e1)
    return d2 <= tol.distance**2


def classify_cells(dim: int, first_ray: Vec | None, concentric: list, screwed: list, tol: Tolerances):
    """The sdof rule of ``relgraph.classify.classify`` for a component with connections.

    Parameters
    ----------
    dim : rank of the allowed set
    first_ray : the first allowed exact ray (used when dim == 1)
    concentric, screwed : cells (``et``, ``ot`` plain-float axis and point), in order

    Returns
    -------
    sdof, the cell whose line is the free rotation axis (or None), and for ``fits``
    the sign (+1/-1) that turns ``first_ray`` into the rotation axis (else 0)
    """
    if dim >= 2:
        return "agpp", None, 0
    if dim == 1:
        cos_t = math.cos(tol.angular)
        along = [c for c in concentric if abs(_dot(c.et, first_ray)) >= cos_t]
        if along:
            c0 = along[0]
            if all(coaxial(c0.et, c0.ot, c.et, c.ot, tol) for c in concentric):
                return "fits", c0, 1 if _dot(first_ray, c0.et) > 0 else -1
        return "lin", None, 0
    if screwed:
        c0 = screwed[0]
        if all(coaxial(c0.et, c0.ot, c.et, c.ot, tol) for c in screwed + concentric):
            return "rot", c0, 0
    return "fix", None, 0
