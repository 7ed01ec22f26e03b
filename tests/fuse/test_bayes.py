"""The binary Bayes filter against its closed form and its clamping behaviour (Eq. 6-7)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from maintplan_cli.errors import InputError
from maintplan_cli.fuse.bayes import (
    FilterOptions,
    check_probabilities,
    classify,
    expit,
    first_crossing,
    logit,
    run_filter,
)

WIDE = (1e-12, 1 - 1e-12)  # clamping bounds far outside anything the tests reach


def odds(p):
    return p / (1 - p)


def test_closed_form_odds_product_equals_filter():
    """Eq. (6) with a prior of 0.5: bel_t as odds is the product of the detections' odds."""
    rng = np.random.default_rng(1)
    P = rng.uniform(0.2, 0.8, size=(40, 7))
    res = run_filter(P, 0.5, clamp=None)
    expected = np.cumprod(odds(P), axis=0)
    np.testing.assert_allclose(np.exp(res.log_odds()), expected, rtol=1e-10)
    np.testing.assert_allclose(res.probability(), expected / (1 + expected), rtol=1e-10)
    # the clamped kernel (odds form) agrees while the bounds are not reached
    res_c = run_filter(P, 0.5, clamp=WIDE)
    np.testing.assert_allclose(res_c.probability(), res.probability(), rtol=1e-10)


def test_closed_form_with_a_prior():
    """l_T = sum_t logit P_t - (T - 1) l_0 for a general prior (log of Eq. 6 with bel(C^-))."""
    rng = np.random.default_rng(2)
    P = rng.uniform(0.3, 0.9, size=(8, 4))  # short enough to stay inside WIDE
    prior = np.array([0.3, 0.5, 0.7, 0.9])
    l0 = logit(prior)
    closed = logit(P).sum(axis=0) - (P.shape[0] - 1) * l0
    for clamp in (None, WIDE):
        res = run_filter(P, prior, clamp=clamp)
        np.testing.assert_allclose(res.final_log_odds(), closed, rtol=1e-9)


@settings(max_examples=40, deadline=None)
@given(st.lists(st.floats(0.01, 0.99), min_size=1, max_size=30), st.floats(0.05, 0.95))
def test_single_filter_matches_scalar_recursion(ps, prior):
    """The vectorised diagonal update (Eq. 7) equals the scalar recursion, per component."""
    P = np.array(ps)[:, None]
    res = run_filter(np.hstack([P, P[::-1]]), prior, clamp=None)
    lt = logit(prior)
    for p in ps:
        lt = lt + logit(p) - logit(prior)
    assert res.final_log_odds()[0] == pytest.approx(float(lt), rel=1e-9, abs=1e-9)
    assert np.all((res.probability() >= 0) & (res.probability() <= 1))


def test_not_observed_frames_leave_the_belief_unchanged():
    P = np.array([[0.8, 0.8], [np.nan, 0.8], [0.8, np.nan]])
    for clamp in (None, WIDE, (0.1, 0.99)):
        res = run_filter(P, 0.5, clamp=clamp)
        prob = res.probability()
        assert prob[1, 0] == prob[0, 0]
        assert prob[2, 1] == prob[1, 1]
        assert prob[2, 0] == pytest.approx(prob[1, 1])


def test_recovery_after_wrong_detections_with_and_without_clamping():
    """20 wrong frames (p = 0.2) then correct ones (p = 0.8): clamping bounds the recovery."""
    wrong, right = 20, 40
    P = np.concatenate([np.full(wrong, 0.2), np.full(right, 0.8)])[:, None]
    opts = FilterOptions(p_trust=0.9, p_reject=0.15)
    frames_to_trust = {}
    for name, clamp in (("clamped", opts.clamp), ("unclamped", None)):
        prob = run_filter(P, 0.5, clamp=clamp).probability()[:, 0]
        assert prob[wrong - 1] <= opts.p_reject  # the wrong run rejects it either way
        after = np.nonzero(prob[wrong:] >= opts.p_trust)[0]
        assert after.size, name
        frames_to_trust[name] = int(after[0]) + 1
    step = float(logit(0.8))
    lo, hi = logit(np.array(opts.clamp))
    # clamped: from the lower bound to P_trust, independent of how long the wrong run was
    assert frames_to_trust["clamped"] == int(np.ceil((logit(0.9) - lo) / step))
    # unclamped: undo all 20 wrong frames first, then climb from 0.5
    assert frames_to_trust["unclamped"] == wrong + int(np.ceil(logit(0.9) / step))
    assert frames_to_trust["clamped"] < frames_to_trust["unclamped"]
    # and the clamped belief never leaves its bounds
    prob = run_filter(P, 0.5, clamp=opts.clamp).probability()
    assert prob.min() >= opts.clamp[0] - 1e-12 and prob.max() <= opts.clamp[1] + 1e-12
    assert float(expit(hi)) == pytest.approx(opts.clamp[1])


def test_no_frames_keeps_the_prior():
    res = run_filter(np.empty((0, 3)), np.array([0.2, 0.5, 0.95]), clamp=None)
    np.testing.assert_allclose(res.final_probability(), [0.2, 0.5, 0.95])
    res = run_filter(np.empty((0, 3)), 0.5)
    assert res.probability().shape == (0, 3)


def test_classify_and_first_crossing():
    states = classify(np.array([0.95, 0.05, 0.5, 0.91]), np.array([0.9, 0.9, 0.9, 0.95]), 0.1)
    assert states == ["accepted", "rejected", "uncertain", "uncertain"]
    prob = np.array([[0.5, 0.5], [0.92, 0.3], [0.95, 0.2]])
    assert first_crossing(prob, 0.9).tolist() == [1, -1]
    assert first_crossing(prob, 0.25, above=False).tolist() == [-1, 2]


def test_check_probabilities_finds_the_first_bad_value():
    P = np.full((3, 4), 0.5)
    P[1, 1] = np.nan  # not observed: fine
    assert check_probabilities(P) is None
    P[2, 3] = 1.0
    assert check_probabilities(P) == (2, 3)
    P[0, 2] = np.inf
    assert check_probabilities(P) == (0, 2)


@pytest.mark.parametrize(
    "kw",
    [dict(p_trust=1.2), dict(p_reject=0.95, p_trust=0.9), dict(clamp=(0.2, 0.97)), dict(clamp=(0.5, 0.4))],
)
def test_options_refuse_inconsistent_thresholds(kw):
    with pytest.raises(InputError):
        FilterOptions(**kw).check()
    FilterOptions().check()


def test_numpy_loop_and_compiled_kernel_agree():
    rng = np.random.default_rng(5)
    P = rng.uniform(0.02, 0.98, size=(60, 9))
    P[rng.random(P.shape) < 0.2] = np.nan
    prior = rng.uniform(0.2, 0.8, size=9)
    a = run_filter(P, prior, kernel="numpy")
    b = run_filter(P, prior, kernel="numba")
    np.testing.assert_allclose(a.history, b.history, rtol=1e-13)
    np.testing.assert_allclose(a.final, b.final, rtol=1e-13)


def test_latched_states_keep_the_last_threshold_reached():
    from maintplan_cli.fuse.bayes import latched_states

    prob = np.array([[0.95, 0.5, 0.5, 0.1], [0.7, 0.5, 0.95, 0.5], [0.5, 0.5, 0.1, 0.6]])
    states = latched_states(prob, np.full(4, 0.5), 0.9, 0.15)
    # reached trust then dropped: still accepted; never reached: uncertain; trust then reject: rejected
    assert states == ["accepted", "uncertain", "rejected", "rejected"]
    assert latched_states(np.empty((0, 2)), np.array([0.95, 0.5]), 0.9, 0.15) == ["accepted", "uncertain"]


def test_history_into_a_given_buffer():
    P = np.random.default_rng(9).uniform(0.1, 0.9, size=(20, 5))
    buf = np.empty((20, 5))
    res = run_filter(P, 0.5, out=buf)
    assert res.history is buf
    np.testing.assert_allclose(buf, run_filter(P, 0.5).history)
    with pytest.raises(ValueError):
        run_filter(P, 0.5, out=np.empty((5, 20)))
