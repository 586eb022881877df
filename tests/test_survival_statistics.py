"""Survival statistics of a sweep: Hs_crit from a logistic fit and Kaplan-Meier curves.

References:
* the logistic maximum likelihood against an independent fit of the usual parametrisation
  logit P = a + b Hs (scipy's BFGS), Hs_crit = -a / b: rtol 1e-5 (both stop at a gradient of
  ~1e-8 on a log-likelihood of ~50);
* synthetic samples drawn from a known logistic (Hs_crit 3.0 m, slope 2.5 1/m, heights 1 to 5 m
  by 0.5 m, 10 runs each: a sweep's usual size): the 95 % profile-likelihood interval must hold
  the true Hs_crit in 95 % of the samples. Over 120 seeded samples the count is binomial
  (114 expected, sd 2.4): 107 to 119 accepted (-3 sd to +2 sd; 110 measured; a Wald-like
  interval too narrow by a third would cover ~82 %, an interval far too wide all 120);
* no trend: at a constant 40 % capsize rate the fit must not beat a constant rate by the
  likelihood-ratio test but by chance (5 %): at most 3 of 20 seeded samples (binomial: a
  1.6 % chance of more);
* Kaplan-Meier against the product-limit formula by hand (a small censored sample, exact),
  and against the closed form S(t) = exp(-t / 600 s) of exponential times censored at 900 s
  (400 runs: within 3.5 Greenwood standard errors at every tested time).
"""
import math

import numpy as np
import pytest
from scipy.optimize import minimize
from scipy.special import expit, log_expit

from coupling.survival.statistics import (capsize_probability, critical_height, kaplan_meier,
                                          survival_curves)

TRUE_CRITICAL, TRUE_SLOPE = 3.0, 2.5
HEIGHTS = np.repeat(np.arange(1.0, 5.01, 0.5), 10)


def sample(seed, heights=HEIGHTS):
    rng = np.random.default_rng(seed)
    capsized = rng.random(heights.size) < expit(TRUE_SLOPE * (heights - TRUE_CRITICAL))
    return [dict(significant_height_m=float(h), capsized=int(c), status="done")
            for h, c in zip(heights, capsized)]


def test_the_fit_is_the_maximum_likelihood_of_the_usual_parametrisation():
    rows = sample(7)
    hs = np.array([r["significant_height_m"] for r in rows])
    y = np.array([r["capsized"] for r in rows], dtype=bool)

    def negative(ab):
        z = ab[0] + ab[1] * hs
        return -float(np.sum(np.where(y, log_expit(z), log_expit(-z))))

    a, b = minimize(negative, [0.0, 1.0], method="BFGS", options={"gtol": 1e-9}).x
    fit = critical_height(rows)
    assert fit.estimable
    assert fit.height == pytest.approx(-a / b, rel=1e-5)
    assert fit.slope == pytest.approx(b, rel=1e-4)
    assert fit.low < fit.height < fit.high
    assert capsize_probability([fit.height], fit)[0] == pytest.approx(0.5)


def test_the_interval_holds_the_true_height_95_percent_of_the_time():
    covered = 0
    for seed in range(120):
        fit = critical_height(sample(1000 + seed))
        assert fit.estimable
        covered += fit.low <= TRUE_CRITICAL <= fit.high
    assert 107 <= covered <= 119


def test_no_trend_or_a_falling_one_gives_no_critical_height():
    flat = 0
    for seed in range(20):
        rng = np.random.default_rng(500 + seed)
        rows = [dict(significant_height_m=float(h), capsized=int(c), status="done")
                for h, c in zip(HEIGHTS, rng.random(HEIGHTS.size) < 0.4)]
        flat += critical_height(rows).estimable
    assert flat <= 3
    # capsizes fall with Hs (8, 6, 4, 2 of 10): no critical height, and why
    falling = [dict(significant_height_m=h, capsized=int(i < n), status="done")
               for h, n in ((1.0, 8), (2.0, 6), (3.0, 4), (4.0, 2)) for i in range(10)]
    fit = critical_height(falling)
    assert not fit.estimable and "does not rise with Hs" in fit.reason
    one = [dict(significant_height_m=2.0, capsized=i % 2, status="done") for i in range(6)]
    assert critical_height(one).reason == "one height only: no trend with Hs to fit"


def test_separated_outcomes_give_bounds_not_a_number():
    rows = [dict(significant_height_m=h, capsized=int(h >= 3.5), status="done")
            for h in (1.0, 2.0, 3.0, 3.5, 4.0) for _ in range(4)]
    rows.append(dict(significant_height_m=5.0, capsized=0, status="failed: solver"))
    fit = critical_height(rows)
    assert not fit.estimable and math.isnan(fit.height)
    assert fit.all_survived_up_to == 3.0 and fit.all_capsized_from == 3.5
    assert fit.runs == 20 and fit.capsized == 8        # the failed run left out
    assert "separate" in fit.reason and "3.00 m" in fit.describe()
    assert "every run survived" in critical_height(
        [dict(significant_height_m=1.0, capsized=0, status="done")]).reason


def test_kaplan_meier_by_hand():
    # times 2, 3+, 5, 5, 7+, 11 (+: censored): at 2, 6 at risk, 1 event -> 5/6; at 5, 4 at risk,
    # 2 events -> 5/6 * 2/4 = 5/12; at 11, 1 at risk, 1 event -> 0.
    times, survival, error, at_risk, events = kaplan_meier(
        [2, 3, 5, 5, 7, 11], [True, False, True, True, False, True])
    np.testing.assert_array_equal(times, [2, 5, 11])
    np.testing.assert_array_equal(at_risk, [6, 4, 1])
    np.testing.assert_array_equal(events, [1, 2, 1])
    np.testing.assert_allclose(survival, [5 / 6, 5 / 12, 0.0], rtol=1e-15, atol=0.0)
    # Greenwood at 5: S^2 (1/(6*5) + 2/(4*2))
    assert error[1] == pytest.approx(5 / 12 * math.sqrt(1 / 30 + 2 / 8), rel=1e-14)


def test_kaplan_meier_of_exponential_times_is_the_closed_form():
    rng = np.random.default_rng(3)
    exposure, mean = 900.0, 600.0
    capsize_times = rng.exponential(mean, 400)
    rows = [dict(significant_height_m=2.0, capsized=int(t < exposure), status="done",
                 time_to_capsize_s=float(t) if t < exposure else math.nan)
            for t in capsize_times]
    (curve,) = survival_curves(rows, exposure)
    assert curve.runs == 400 and curve.exposure == exposure
    for t in (60.0, 200.0, 450.0, 800.0):
        index = np.searchsorted(curve.times, t, side="right") - 1
        assert abs(curve.at(t) - math.exp(-t / mean)) <= 3.5 * curve.standard_error[index]
    assert curve.at(0.0) == 1.0


def test_a_height_of_failed_runs_has_no_curve_and_an_early_capsize_counts_at_the_damage():
    rows = [dict(significant_height_m=1.0, capsized=0, status="failed: solver",
                 time_to_capsize_s=math.nan),
            dict(significant_height_m=2.0, capsized=1, status="capsized at t = 15 s",
                 time_to_capsize_s=-5.0),
            dict(significant_height_m=2.0, capsized=0, status="done", time_to_capsize_s=math.nan)]
    (curve,) = survival_curves(rows, 100.0)
    assert curve.significant_height == 2.0
    np.testing.assert_array_equal(curve.times, [0.0])
    assert curve.at(0.0) == 0.5 and curve.at(-1.0) == 1.0


def test_capsizes_at_every_height_with_one_survivor_give_no_estimate():
    """Capsizes at every height but one survivor in the middle: no rise with Hs to fit (the
    fit's best centre would run off below the lowest height sampled)."""
    outcomes = {1.0: (1, 1, 1), 2.0: (1, 1, 0), 3.0: (1, 1, 1), 4.0: (1, 1, 1)}
    rows = [dict(significant_height_m=h, capsized=c, status="done")
            for h, cs in outcomes.items() for c in cs]
    fit = critical_height(rows)
    assert not fit.estimable and "does not rise with Hs" in fit.reason
    assert "at no height did all survive" in fit.describe()
