"""Compiled inner loop of the clamped binary Bayes filter (imported lazily by :mod:`.bayes`).

One kernel only, so that CI compiles little. ``error_model="numpy"`` matters: with
numba's default Python error model every ``p / (1 - p)`` carries a zero-division
check, which stops LLVM from vectorising the loop (measured 47 ms against 24 ms for
10,000 components x 1,000 frames on the development machine).
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True, error_model="numpy")
def clamped_odds_filter(P, inv_prior_odds, odds0, lo, hi, out):  # pragma: no cover - compiled
    """Eq. (6)-(7) in odds form with clamping, all components per frame.

    Parameters
    ----------
    P : (T, N) float64, P(C_i | z_t); NaN where component i got no update in frame t
    inv_prior_odds : (N,) float64, 1 / bel(C_i^-) as odds (the ``- l_0`` of the log-odds form)
    odds0 : (N,) float64, initial odds bel(C_{i,0})
    lo, hi : float, clamping bounds in odds
    out : (T, N) float64 or float32, odds after every frame (written)

    Returns
    -------
    (N,) float64, odds after the last frame.
    """
    T, N = P.shape
    o = odds0.copy()
    for t in range(T):
        row = P[t]
        dst = out[t]
        for i in range(N):
            p = row[i]
            v = o[i] * (p / (1.0 - p) * inv_prior_odds[i])
            v = lo if v < lo else v
            v = hi if v > hi else v
            v = v if p == p else o[i]  # NaN: not observed, keep the belief
            o[i] = v
            dst[i] = v
    return o


def warm_up() -> None:
    """Compile (or load from cache) the kernel on a tiny input."""
    P = np.full((2, 2), 0.6)
    clamped_odds_filter(P, np.ones(2), np.ones(2), 0.1, 10.0, np.empty_like(P))
