"""Which temperatures agree and how they scale: the ratio verdict, the weighted fit and the
two tables against hand-computed values."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from analysis.stats import verdicts
from analysis.stats.fits import weighted_linear_fit
from analysis.study import temperature_agreement as ta


def test_weighted_line_through_exact_points_has_the_analytic_covariance():
    fit = weighted_linear_fit([0.0, 1.0, 2.0], [1.0, 3.0, 5.0], [1.0, 1.0, 1.0])
    assert (fit.intercept, fit.slope) == pytest.approx((1.0, 2.0))
    # (X^T X)^-1 = [[5, -3], [-3, 3]] / 6 for x = 0, 1, 2; no scatter, no scaling
    assert fit.slope_err == pytest.approx(math.sqrt(0.5))
    assert fit.intercept_err == pytest.approx(math.sqrt(5 / 6))


def test_scatter_beyond_the_errors_widens_them():
    # residuals of about 1 about a line: with errors 0.1 the chi-square scales them up
    x, y = [0.0, 1.0, 2.0, 3.0], [1.0, 0.0, 3.0, 2.0]
    tight = weighted_linear_fit(x, y, [0.1] * 4)
    loose = weighted_linear_fit(x, y, [10.0] * 4)
    assert tight.slope == pytest.approx(loose.slope)
    assert tight.slope_err == pytest.approx(weighted_linear_fit(x, y, [1.0] * 4).slope_err)
    assert loose.slope_err > tight.slope_err  # errors larger than the scatter are kept
    with pytest.raises(ValueError, match="every error must be > 0"):
        weighted_linear_fit(x, y, [1.0, 0.0, 1.0, 1.0])


@pytest.mark.parametrize(
    ("ratio", "err", "expected"),
    [
        (1.0, 0.05, "reproduced"),  # within 1.25 and 2 excluded by far
        (3.0, 0.1, "refuted"),  # outside 1.25 by far and beyond 2
        (1.5, 1.0, "not resolved"),  # both allowed
        (-0.2, 0.1, "not resolved"),  # not positive
    ],
)
def test_ratio_verdict(ratio, err, expected):
    assert verdicts.ratio_verdict(ratio, err, 1.25, 2.0) == expected


def test_interval_p_is_one_inside_and_the_gaussian_tail_outside():
    assert verdicts.interval_p(0.1, 0.05, 0.0, math.log(1.25)) == 1.0
    # |ln 2| - ln 1.25 = 0.47 = 2 sigma of 0.235: p = 0.0455
    sigma = (math.log(2.0) - math.log(1.25)) / 2.0
    assert verdicts.interval_p(math.log(2.0), sigma, 0.0, math.log(1.25)) == pytest.approx(
        0.0455, abs=1e-4
    )


def _state(nu, v, inertial, P, **members):
    row = {"nu": nu, "v_wall": v, "I": inertial, "P": P}
    for name, (value, err) in members.items():
        row[name], row[f"{name}_err"] = value, err
        row[f"{name}_over_P"], row[f"{name}_over_P_err"] = value / P, err / P
    return row


def test_agreement_ratios_to_the_green_kubo_temperature():
    table = pd.DataFrame(
        [_state(0.86, 1.0, 1e-3, 10.0, T_GK=(2.0, 0.1), T_k=(2.1, 0.1), T_g=(40.0, 1.0),
                T_ER_all=(-1.0, 0.5))]  # fmt: skip
    )
    out = ta.agreement(table).set_index("member")
    assert list(out.index) == ["T_k", "T_g"]  # T_ER not positive; the rest not measured
    assert out.loc["T_k", "ratio"] == pytest.approx(1.05)
    assert out.loc["T_k", "ratio_err"] == pytest.approx(1.05 * math.hypot(0.1 / 2.1, 0.05))
    assert out.loc["T_k", "verdict"] == "reproduced"
    assert out.loc["T_g", "ratio"] == pytest.approx(20.0)
    assert out.loc["T_g", "verdict"] == "refuted"


def test_scaling_exponents_of_a_power_law():
    inertial = np.array([1e-3, 1e-2, 1e-1])
    P = np.array([1.0, 2.0, 4.0])
    over_p = 0.5 * inertial**0.3
    rows = [
        _state(0.80, v, i, p, T_GK=(o * p, 0.01 * o * p), T_k=(o * p, 0.01 * o * p))
        for v, i, p, o in zip((1.0, 2.0, 4.0), inertial, P, over_p)
    ]
    rows.append(_state(0.86, 1.0, 1e-3, 1.0, T_GK=(1.0, 0.1)))  # one point: no exponent
    out = ta.scaling(pd.DataFrame(rows)).set_index("member")
    assert set(out.index) == {"T_k", "T_GK"} and (out["nu"] == 0.80).all()
    assert out.loc["T_GK", "exp_I"] == pytest.approx(0.3)
    # ln T = ln 0.5 + 0.3 ln I + ln P with ln I linear in ln P: slope 1 + 0.3 ln 10 / ln 2
    assert out.loc["T_GK", "exp_P"] == pytest.approx(1 + 0.3 * math.log(10) / math.log(2))
    assert out.loc["T_GK", "points"] == 3


def test_the_report_blocks_show_the_ratios_and_exponents(tmp_path):
    from analysis.core.tables import write_table
    from analysis.study import report_blocks

    rows = [
        _state(0.80, v, i, p, T_GK=(2.0 * p, 0.1 * p), T_k=(2.1 * p, 0.1 * p))
        for v, i, p in ((1.0, 1e-3, 1.0), (2.0, 1e-2, 2.0), (4.0, 1e-1, 4.0))
    ]
    (tmp_path / "s" / "tables").mkdir(parents=True)
    write_table(pd.DataFrame(rows), tmp_path / "s" / "tables" / "temperature_comparison.csv")
    agreement = report_blocks.temperature_agreement_block(tmp_path, "s").splitlines()
    assert len(agreement) == 2 + 3
    assert "| 0.8 | 1 | 0.001 | 1.050 ± 0.073 (reproduced) | – |" in agreement[2]
    scaling = report_blocks.temperature_scaling_block(tmp_path, "s").splitlines()
    # T/(P d^2) is the same at every point (exponent 0 against I), T grows as P
    assert scaling[2].startswith("| 0.8 | T_k | 3 | 0.001-0.1 | 0.000 ± ")
    assert "| 1.000 ± " in scaling[2]
