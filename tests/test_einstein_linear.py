"""The linear-regime Einstein temperature on hand-made response tables with a known answer."""

from __future__ import annotations

import math

import pandas as pd
import pytest

from analysis.study import einstein_linear


def runs(mu_of_f, D_of_f, seeds=(1, 2, 3), forces=(0.0, 0.005, 0.01, 0.02), err=0.01):
    """Per-run rows: mobility mu_of_f(f) and D_of_f(f), relative error err, seed offsets of
    +-err so the seed scatter is err too."""
    rows = []
    for s in seeds:
        jitter = 1 + err * (s - 2)
        for f in forces:
            mu = mu_of_f(f) * jitter if f > 0 else math.nan
            rows.append(
                {"nu": 0.86, "v_wall": 1.0, "species": "all", "seed": s, "force_per_pressure": f,
                 "mu": mu, "mu_err": abs(mu) * err if f > 0 else math.nan,
                 "D": D_of_f(f) * jitter, "D_err": D_of_f(f) * err,
                 "P": 1000.0, "T_k": 0.2, "T_g": 10.0}
            )  # fmt: skip
    return pd.DataFrame(rows)


def test_linear_regime_gives_D0_over_mu():
    table = einstein_linear.linear_regime(runs(lambda f: 1.5e-4, lambda f: 0.033))
    row = table.iloc[0]
    assert row["status"] == "linear" and row["amplitudes"] == 3 and row["n_seeds"] == 3
    assert row["D_0"] == pytest.approx(0.033)
    assert row["mu"] == pytest.approx(1.5e-4)
    assert row["T_ER"] == pytest.approx(0.033 / 1.5e-4)
    assert row["T_ER_over_P"] == pytest.approx(0.033 / 1.5e-4 / 1000.0)
    assert row["p_mu"] > 0.5 and row["p_D"] > 0.5


def test_a_field_that_raises_D_is_not_linear():
    # D doubles at 0.02 P d_m (as the colours driven through each other spread)
    table = einstein_linear.linear_regime(
        runs(lambda f: 1.5e-4, lambda f: 0.033 * (1 + 2500 * f * f))
    )
    row = table.iloc[0]
    assert row["status"] == "nonlinear D" and row["p_D"] < 0.01
    assert math.isnan(row["T_ER"])


def test_a_mobility_that_grows_with_the_field_is_not_linear():
    table = einstein_linear.linear_regime(runs(lambda f: 1.5e-4 * (1 + 50 * f), lambda f: 0.033))
    assert table.iloc[0]["status"] == "nonlinear mu"


def test_too_few_weak_amplitudes_and_no_field_free_run():
    few = einstein_linear.linear_regime(
        runs(lambda f: 1.5e-4, lambda f: 0.033, forces=(0.0, 0.01, 0.05))
    )
    assert few.iloc[0]["status"] == "too few amplitudes" and few.iloc[0]["amplitudes"] == 1
    free = einstein_linear.linear_regime(
        runs(lambda f: 1.5e-4, lambda f: 0.033, forces=(0.005, 0.01, 0.02))
    )
    assert free.iloc[0]["status"] == "no field-free run"
