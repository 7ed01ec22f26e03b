"""Direction sets on the unit sphere S (paper §III.A.1, Algorithm 1, ``marsagliaSphere``).

The sphere ``S = {x in R^3 : |x| = 1}`` stands for every translational disassembly
direction of an unconnected component. It is sampled with Marsaglia's (1972) method
exactly as in Algorithm 1; :func:`unique_rays` merges the exact candidate rays that the
relation-graph stage appends to the samples.
"""

from __future__ import annotations

import numpy as np

#: decimals used to recognise two exact rays as the same direction when merging
#: candidate sets: 1e-9 is far below any angular tolerance we use (1e-6 rad) and far
#: above the 1e-16 round-off of normalising the same vector twice.
RAY_DECIMALS = 9

#: the six coordinate axes, in the order of ``artifacts.common.AXES`` (+x -x +y -y +z -z)
AXIS_RAYS = np.array(
    [[1.0, 0, 0], [-1.0, 0, 0], [0, 1.0, 0], [0, -1.0, 0], [0, 0, 1.0], [0, 0, -1.0]], dtype=np.float64
)


def marsaglia_sphere(n: int, rng: np.random.Generator) -> np.ndarray:
    """Sample ``n`` directions uniformly on the unit sphere (Algorithm 1, ``marsagliaSphere``).

    Parameters
    ----------
    n : int
        Number of samples (the paper uses the default n = 10,000).
    rng : numpy.random.Generator
        The run's generator (from ``--seed``).

    Returns
    -------
    samples : (n, 3) float64, unit vectors

    Notes
    -----
    Draw ``w1, w2 ~ U(-1, 1)``; keep the pair when ``s = w1^2 + w2^2 < 1`` and map it to
    ``x = 2 w1 sqrt(1 - s)``, ``y = 2 w2 sqrt(1 - s)``, ``z = 1 - 2 s``. The rejection
    loop of Algorithm 1 is vectorised in batches; the accepted pairs are used in the
    order drawn, so the result equals the scalar loop for the same stream of numbers.
    """
    if n < 0:
        raise ValueError("n must be >= 0")
    out = np.empty((n, 3), dtype=np.float64)
    filled = 0
    while filled < n:
        need = n - filled
        # acceptance rate is pi/4 ~ 0.785; 1.3x plus a margin makes one batch enough
        # almost always.
        batch = int(need * 1.3) + 16
        w = rng.uniform(-1.0, 1.0, size=(batch, 2))
        s = w[:, 0] ** 2 + w[:, 1] ** 2
        w, s = w[s < 1.0], s[s < 1.0]
        take = min(len(s), need)
        w, s = w[:take], s[:take]
        root = np.sqrt(1.0 - s)
        out[filled : filled + take, 0] = 2.0 * w[:, 0] * root
        out[filled : filled + take, 1] = 2.0 * w[:, 1] * root
        out[filled : filled + take, 2] = 1.0 - 2.0 * s
        filled += take
    return out


def ray_keys(rays: np.ndarray) -> np.ndarray:
    """Rounded copies of unit ``rays`` (k, 3) used as exact-equality keys (``-0.0`` folded to 0)."""
    return np.round(np.asarray(rays, dtype=np.float64), RAY_DECIMALS) + 0.0


def unique_rays(rays: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Merge equal rays, keeping first occurrences in their original order.

    Parameters
    ----------
    rays : (k, 3) float, unit vectors

    Returns
    -------
    unique : (u, 3) float64, the first occurrence of every distinct ray
    inverse : (k,) int64, ``unique[inverse[i]]`` equals ``rays[i]``
    """
    rays = np.asarray(rays, dtype=np.float64).reshape(-1, 3)
    if len(rays) == 0:
        return rays.copy(), np.zeros(0, dtype=np.int64)
    _, first, inv = np.unique(ray_keys(rays), axis=0, return_index=True, return_inverse=True)
    inv = inv.reshape(-1)
    order = np.argsort(first, kind="stable")  # unique groups in first-occurrence order
    rank = np.empty_like(order)
    rank[order] = np.arange(len(order))
    return rays[first[order]], rank[inv].astype(np.int64)
