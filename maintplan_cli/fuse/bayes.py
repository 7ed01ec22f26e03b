"""Binary Bayes filter per component, all components at once (paper Eq. 6-7).

Each component :math:`C_i` carries the belief that it is where the CAD model puts it.
In log-odds, with :math:`l_0 = \\operatorname{logit} bel(C_i^-)`,

.. math:: l_t = l_{t-1} + \\operatorname{logit} P(C_i | z_t) - l_0,

which with a prior of 0.5 (:math:`l_0 = 0`) is the logarithm of the paper's odds
product, Eq. (6); stacking the components gives the diagonal update of Eq. (7).

Notes
-----
*Clamping.* As OctoMap does, the belief is kept inside ``[clamp_min, clamp_max]``
after every update, so that a run of wrong detections cannot push it so far that many
correct ones are needed to bring it back. OctoMap's bounds (log-odds -2 and 3.5, i.e.
0.1192 and 0.9707) are the defaults; ``clamp=None`` gives the unbounded filter.

*Visibility.* A component the camera does not see in a frame gets no update: its
probability in that frame is NaN in the dense ``(T, N)`` matrix.

*Kernels.* The clamped filter runs in odds form (``o_t = o_{t-1} * s_t`` then clip),
which is Eq. (6) itself and needs no logarithm per observation; log-odds are computed
from its output only where asked (the bounded odds cannot overflow). The unbounded
filter runs in log-odds with a cumulative sum, since odds products overflow after a
few hundred confident frames.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from maintplan_cli.errors import InputError

#: OctoMap's default clamping thresholds, in log-odds (probabilities 0.1192 and 0.9707).
OCTOMAP_CLAMP_LOG_ODDS = (-2.0, 3.5)

State = Literal["accepted", "rejected", "uncertain"]


def logit(p):
    """log(p / (1 - p)), elementwise."""
    p = np.asarray(p, dtype=float)
    return np.log(p / (1.0 - p))


def expit(x):
    """Inverse of :func:`logit`: 1 / (1 + exp(-x)), elementwise."""
    return 1.0 / (1.0 + np.exp(-np.asarray(x, dtype=float)))


@dataclass(frozen=True)
class FilterOptions:
    """Thresholds of the filter (probabilities).

    ``p_trust``: accepted when bel >= p_trust (paper: bel(C_i,t) >= P_trust,i);
    ``p_reject``: rejected when bel <= p_reject; ``clamp``: (min, max) bounds or None;
    ``latch``: states with hysteresis (:func:`latched_states`) rather than from the last belief.
    """

    p_trust: float = 0.9
    p_reject: float = 0.15
    clamp: tuple[float, float] | None = (float(expit(-2.0)), float(expit(3.5)))
    latch: bool = True

    def check(self) -> None:
        """Raise InputError unless 0 < clamp_min <= p_reject < p_trust <= clamp_max < 1."""
        for name, v in (("p_trust", self.p_trust), ("p_reject", self.p_reject)):
            if not (np.isfinite(v) and 0.0 < v < 1.0):
                raise InputError(f"--{name.replace('_', '-')} {v}: must lie in (0, 1)")
        if not self.p_reject < self.p_trust:
            raise InputError(f"--p-reject {self.p_reject} must be below --p-trust {self.p_trust}")
        if self.clamp is not None:
            lo, hi = self.clamp
            if not (0.0 < lo < hi < 1.0):
                raise InputError(f"--clamp {lo},{hi}: need 0 < min < max < 1")
            if self.p_reject < lo or self.p_trust > hi:
                raise InputError(
                    f"--clamp {lo:.4g},{hi:.4g} does not contain p_reject..p_trust = "
                    f"{self.p_reject}..{self.p_trust} (a clamped belief could never be decided; widen it)"
                )


@dataclass(frozen=True)
class FilterResult:
    """Beliefs after every frame.

    ``history`` is (T, N) float in ``domain`` ("odds" or "log_odds"); ``initial`` is
    (N,) float log-odds of bel(C_i,0); ``final`` is (N,) float, in ``domain``.
    """

    history: np.ndarray
    domain: Literal["odds", "log_odds"]
    initial: np.ndarray
    final: np.ndarray

    def log_odds(self) -> np.ndarray:
        """(T, N) float64 log-odds after every frame."""
        h = np.asarray(self.history, dtype=float)
        return h if self.domain == "log_odds" else np.log(h)

    def probability(self) -> np.ndarray:
        """(T, N) float64 probabilities after every frame."""
        h = np.asarray(self.history, dtype=float)
        return h / (1.0 + h) if self.domain == "odds" else expit(h)

    def final_log_odds(self) -> np.ndarray:
        """(N,) float64 log-odds after the last frame (the prior when there are no frames)."""
        return self.final if self.domain == "log_odds" else np.log(self.final)

    def final_probability(self) -> np.ndarray:
        """(N,) float64 belief after the last frame."""
        return self.final / (1.0 + self.final) if self.domain == "odds" else expit(self.final)


#: below this many (frame, component) cells the clamped filter runs as a numpy loop over
#: frames: importing and loading the compiled kernel (~0.3 s) costs more than it saves.
NUMBA_MIN_CELLS = 1_000_000


def _clamped_numpy(P, inv_prior_odds, odds0, lo, hi, out):
    """The kernel of :mod:`.kernels_bayes` as one vectorised step per frame (same arithmetic)."""
    o = odds0.copy()
    for t in range(P.shape[0]):
        row = P[t]
        with np.errstate(invalid="ignore"):
            v = o * (row / (1.0 - row) * inv_prior_odds)
            np.clip(v, lo, hi, out=v)
        np.copyto(o, v, where=~np.isnan(row))
        out[t] = o
    return o


def run_filter(
    P: np.ndarray,
    prior: np.ndarray | float = 0.5,
    *,
    clamp: tuple[float, float] | None = FilterOptions.clamp,
    history_dtype=np.float64,
    kernel: Literal["auto", "numba", "numpy"] = "auto",
    out: np.ndarray | None = None,
) -> FilterResult:
    """Run one binary Bayes filter per component over all frames, Eq. (6)-(7).

    Parameters
    ----------
    P : (T, N) float, P(C_i | z_t) in (0, 1); NaN where component i is not observed in
        frame t (out of view or occluded: no update). Not validated here, see
        :func:`check_probabilities`.
    prior : (N,) float or float, bel(C_i^-) in (0, 1); also the initial belief.
    clamp : (min, max) probabilities or None for the unbounded filter.
    history_dtype : dtype of the stored history (float32 halves its memory).
    kernel : clamped filter only: the compiled kernel, the numpy loop, or by size.
    out : clamped filter only: a (T, N) float64/float32 buffer for the history (reused
        across calls it saves allocating and first touching T*N values).

    Returns
    -------
    FilterResult
    """
    P = np.ascontiguousarray(P, dtype=np.float64)
    if P.ndim != 2:
        raise ValueError(f"P must be (T, N), got shape {P.shape}")
    T, N = P.shape
    prior = np.broadcast_to(np.asarray(prior, dtype=np.float64), (N,)).copy()
    l0 = logit(prior)
    if clamp is None:
        S = np.subtract(1.0, P)  # the one (T, N) temporary; every step below is in place
        np.divide(P, S, out=S)
        np.log(S, out=S)
        S -= l0
        S[np.isnan(S)] = 0.0
        if T:
            S[0] += l0
        for t in range(1, T):  # row by row: ~3x faster than np.cumsum(axis=0) on (1000, 10000)
            np.add(S[t - 1], S[t], out=S[t])
        final = S[-1].copy() if T else l0.copy()
        return FilterResult(S.astype(history_dtype, copy=False), "log_odds", l0, final)
    lo, hi = clamp
    odds_prior = prior / (1.0 - prior)
    if out is None:
        out = np.empty((T, N), dtype=history_dtype)
    elif out.shape != (T, N) or not out.flags.c_contiguous:
        raise ValueError(f"out must be a C-contiguous ({T}, {N}) array")
    args = (P, 1.0 / odds_prior, odds_prior, lo / (1.0 - lo), hi / (1.0 - hi), out)
    if kernel == "numba" or (kernel == "auto" and T * N >= NUMBA_MIN_CELLS):
        from maintplan_cli.fuse.kernels_bayes import clamped_odds_filter

        final = clamped_odds_filter(*args)
    else:
        final = _clamped_numpy(*args)
    return FilterResult(out, "odds", l0, np.asarray(final))


def check_probabilities(P: np.ndarray) -> tuple[int, int] | None:
    """First (t, i) whose value is neither NaN nor inside (0, 1), or None when all are fine.

    Infinite values count as bad; NaN means "not observed" in the dense matrix.
    """
    P = np.asarray(P, dtype=float)
    with np.errstate(invalid="ignore"):
        bad = ~((P > 0.0) & (P < 1.0)) & ~np.isnan(P)
    if not bad.any():
        return None
    t, i = np.unravel_index(int(np.argmax(bad)), P.shape)
    return int(t), int(i)


def classify(p_final: np.ndarray, p_trust: np.ndarray | float, p_reject: float) -> list[State]:
    """State per component from one belief: accepted (>= P_trust), rejected (<= P_reject), uncertain."""
    p_final = np.asarray(p_final, dtype=float)
    trust = np.broadcast_to(np.asarray(p_trust, dtype=float), p_final.shape)
    out: list[State] = []
    for p, pt in zip(p_final, trust):
        out.append("accepted" if p >= pt else "rejected" if p <= p_reject else "uncertain")
    return out


def latched_states(prob: np.ndarray, prior: np.ndarray, p_trust, p_reject: float) -> list[State]:
    """State with hysteresis: the last threshold the belief reached, prior included.

    A component is accepted once its belief reaches P_trust and stays accepted until it
    falls to P_reject (then rejected, until it reaches P_trust again); one that reached
    neither is uncertain. ``prob``: (T, N) float beliefs; ``prior``: (N,) float.
    """
    full = np.vstack([np.asarray(prior, dtype=float)[None, :], np.asarray(prob, dtype=float)])
    trust = np.broadcast_to(np.asarray(p_trust, dtype=float), full.shape[1:])
    last_acc = _last_true(full >= trust[None, :])
    last_rej = _last_true(full <= p_reject)
    return ["accepted" if a > r else "rejected" if r > a else "uncertain" for a, r in zip(last_acc, last_rej)]


def _last_true(mask: np.ndarray) -> np.ndarray:
    """(N,) int, index of the last True row per column, -1 where none."""
    T = mask.shape[0]
    rev = np.argmax(mask[::-1], axis=0)
    return np.where(mask.any(axis=0), T - 1 - rev, -1)


def first_crossing(prob: np.ndarray, threshold: np.ndarray | float, above: bool = True) -> np.ndarray:
    """(N,) int, index of the first frame whose belief is >= (or <=) ``threshold``; -1 if never.

    ``prob`` is (T, N) float probabilities.
    """
    prob = np.asarray(prob, dtype=float)
    if prob.shape[0] == 0:
        return np.full(prob.shape[1], -1, dtype=np.int64)
    hit = prob >= threshold if above else prob <= threshold
    idx = np.argmax(hit, axis=0)
    return np.where(hit.any(axis=0), idx, -1).astype(np.int64)
