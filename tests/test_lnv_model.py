"""The ln v model comparison and the verdict rule, on data with a known answer."""

from __future__ import annotations

import math

import numpy as np
import pytest

from analysis.stats import lnv_model, verdicts

V = np.array([0.001, 0.003, 0.01, 0.03, 0.1, 0.3])


def test_weighted_line_hand_computed():
    # x = 0, 1, 2; y = 0, 2, 2; err = 1, 1, 2 -> w = 1, 1, 1/4: sw = 2.25, sx = 1.5, sy = 2.5,
    # sxx = 2, sxy = 3 -> det = 2.25 * 2 - 2.25 = 2.25; slope = (2.25*3 - 1.5*2.5)/2.25 = 4/3;
    # intercept = (2.5 - 2)/2.25 = 2/9; var(slope) = sw / det = 1.
    fit = lnv_model.weighted_line([0.0, 1.0, 2.0], [0.0, 2.0, 2.0], [1.0, 1.0, 2.0])
    assert fit.slope == pytest.approx(4 / 3)
    assert fit.intercept == pytest.approx(2 / 9)
    assert fit.slope_err == pytest.approx(1.0)
    resid = np.array([0 - 2 / 9, 2 - 2 / 9 - 4 / 3, (2 - 2 / 9 - 8 / 3) / 2])
    assert fit.chi2 == pytest.approx(float(resid @ resid))


def test_exact_line_is_not_broken():
    y = 2.0 + 0.5 * np.log(V)
    r = lnv_model.compare(V, y, np.full(V.size, 0.1), n_boot=200)
    assert r["chi2_line"] == pytest.approx(0.0, abs=1e-18)
    assert r["slope"] == pytest.approx(0.5)
    assert math.isnan(r["v_break"])  # the best break is the slowest speed: no flat part
    assert r["lr"] == pytest.approx(0.0, abs=1e-12)
    assert r["p_lr"] == pytest.approx(1.0)
    assert r["p_line"] == pytest.approx(1.0)


def test_exact_plateau_is_found():
    """y = 3 below v_b = 0.02, 3 + 1.5 ln(v / 0.02) above: chi^2 0 at the true break."""
    v_b = 0.02
    y = 3.0 + 1.5 * np.log(np.maximum(V, v_b) / v_b)
    r = lnv_model.compare(V, y, np.full(V.size, 0.05), n_boot=500)
    assert r["v_break"] == pytest.approx(v_b, rel=1e-3)
    assert r["chi2_broken"] == pytest.approx(0.0, abs=1e-6)
    assert r["slope_above_break"] == pytest.approx(1.5, rel=1e-4)
    assert r["p_line"] < 1e-6 and r["p_lr"] < 0.01
    assert r["delta_aic"] < -10
    # disjoint segments: the slower three on the plateau (slope about 0), the faster three
    # above the break
    assert r["slow_speeds"] == "0.001-0.01" and r["fast_speeds"] == "0.03-0.3"
    assert abs(r["slow_slope"]) < 0.5 and r["fast_slope"] == pytest.approx(1.5)
    assert verdicts.verdict(r["p_line"], r["p_broken"]) == "refuted"


@pytest.mark.slow  # 100 comparisons with their bootstraps: about 15 s
def test_bootstrap_p_value_is_calibrated_under_the_line():
    """Data drawn from a line with Gaussian errors: the likelihood ratio's bootstrap p-value
    falls below 0.05 in about 5 % of the data sets (100 sets: at most 12)."""
    rng = np.random.default_rng(5)
    err = np.full(V.size, 0.3)
    small = 0
    for _ in range(100):
        y = 1.0 + 0.4 * np.log(V) + err * rng.standard_normal(V.size)
        small += lnv_model.compare(V, y, err, n_boot=199)["p_lr"] < 0.05
    assert small <= 12


def test_compare_refuses_too_few_speeds_and_bad_errors():
    with pytest.raises(ValueError, match="at least 4 speeds"):
        lnv_model.compare(V[:3], V[:3], np.ones(3))
    with pytest.raises(ValueError, match="errors must be > 0"):
        lnv_model.compare(V, V, np.zeros(V.size))


@pytest.mark.parametrize(
    ("p_claim", "p_alt", "expected"),
    [
        (0.5, 0.001, "reproduced"),
        (0.5, 0.03, "consistent"),
        (0.5, math.nan, "consistent"),
        (0.5, 0.5, "not resolved"),
        (0.03, 0.001, "not resolved"),
        (0.001, 0.4, "refuted"),
        (0.001, 0.02, "not reproduced"),
        (0.001, math.nan, "not reproduced"),
    ],
)
def test_verdict_rule(p_claim, p_alt, expected):
    assert verdicts.verdict(p_claim, p_alt) == expected


def test_verdict_combination_and_values():
    assert verdicts.combine(["reproduced", "reproduced"]) == "reproduced"
    assert verdicts.combine(["reproduced", "refuted"]) == "partly"
    with pytest.raises(ValueError, match="unknown"):
        verdicts.combine(["fine"])
    with pytest.raises(ValueError, match="claim's p-value"):
        verdicts.verdict(math.nan, 0.5)
    # a = 1.59 +- 0.14 against the paper's 2.0 (alternative 1.5): 2.9 sigma off the claim
    assert verdicts.value_verdict(1.59, 0.14, claimed=2.0, alternative=1.5) == "refuted"
    assert verdicts.p_value_of_z(1.959963984540054) == pytest.approx(0.05)
