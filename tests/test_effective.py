"""The effective-temperature table from hand-made per-run estimates (no LAMMPS)."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from analysis.study import effective


def runs_table(mu_2f=2.0, D_2f=4.0, T_ER=2.0) -> pd.DataFrame:
    """Two seeds at f = 0.05 and 0.1 of one (nu, v): D = 4 +- 0.1, mu = 2 +- 0.1 at f."""
    rows = []
    for seed, shift in ((1, -0.1), (2, 0.1)):
        for f, mu, D in ((0.05, 2.0, 4.0), (0.1, mu_2f, D_2f)):
            rows.append(
                {
                    "species": "all",
                    "force_per_pressure": f,
                    "seed": seed,
                    "nu": 0.86,
                    "v_wall": 1.0,
                    "D": D + shift,
                    "D_err": 0.1,
                    "mu": mu + shift,
                    "mu_err": 0.1,
                    "T_ER": T_ER + shift,
                    "T_ER_err": 0.1,
                    "T_slope": T_ER,
                    "T_slope_err": 0.1,
                    "T_ky": 0.5,
                    "T_ky_err": 0.01,
                    "T_k2": 0.4,
                    "T_k2_err": 0.01,
                    "P": 100.0,
                    "T_g": 1.0,
                    "T_k": 0.4,
                    **{q: 1.0 for q in effective.SYSTEM_COLUMNS if q not in ("P", "T_g", "T_k")},
                }
            )
    return pd.DataFrame(rows)


SWEEP = pd.DataFrame(
    {"nu": [0.86], "v_wall": [1.0], "T_m": [4.0], "T_m_err": [0.5], "T_m_lab": [8.0]}
    | {"T_m_lab_err": [1.0], "T_m_system": [1.0], "T_m_system_err": [0.2]}
)


def test_seed_means_ratios_and_the_sweep_model_temperature():
    (row,) = effective.effective_temperatures(runs_table(), SWEEP).to_dict("records")
    assert row["status"] == "ok" and row["n_seeds"] == 2
    assert row["T_ER"] == pytest.approx(2.0)
    # seeds 1.9 and 2.1: s = 0.2 / sqrt(2), error s / sqrt(2) = 0.1
    assert row["T_ER_err"] == pytest.approx(0.1)
    assert row["T_m"] == 4.0
    assert row["T_ER_over_T_m"] == pytest.approx(0.5)
    # every dU2 definition's T_m; one the sweep table lacks stays NaN
    assert row["T_ER_over_T_m_lab"] == pytest.approx(0.25) and row["T_m_lab_err"] == 1.0
    assert row["T_ER_over_T_m_system"] == pytest.approx(2.0)
    assert np.isnan(row["T_m_comoving"]) and np.isnan(row["T_ER_over_T_m_comoving"])
    assert row["T_ER_over_T_g"] == pytest.approx(2.0)
    assert row["T_ER_over_P"] == pytest.approx(0.02)
    assert row["z_mu_at_0.1"] == pytest.approx(0.0)


def test_a_mobility_that_changes_with_the_force_is_nonlinear():
    (row,) = effective.effective_temperatures(runs_table(mu_2f=3.0), SWEEP).to_dict("records")
    assert row["status"] == "nonlinear" and np.isnan(row["T_ER_reported"])
    assert row["T_ER"] == pytest.approx(2.0)  # the estimate is kept, the verdict says why not


def test_a_diffusion_that_grows_with_the_force_is_extrapolated_to_zero_field():
    (row,) = effective.effective_temperatures(runs_table(D_2f=6.0), SWEEP).to_dict("records")
    assert row["status"] == "D extrapolated"
    # D(f) = D_0 + a f^2 through (0.05, 4) and (0.1, 6): a = 800/3, D_0 = 4 - 2/3
    assert row["D_0"] == pytest.approx(10.0 / 3.0)
    assert row["T_ER_reported"] == pytest.approx(row["D_0"] / 2.0)
    # errors: (0.01 * 0.1, 0.0025 * 0.1) over 0.0075, the seed errors 0.1 at both amplitudes
    assert row["D_0_err"] == pytest.approx(np.hypot(0.01 * 0.1, 0.0025 * 0.1) / 0.0075)


def test_zero_field_extrapolation_of_a_quadratic_is_exact():
    D_0, _ = effective.zero_field(0.05, 1.0 + 3.0 * 0.05**2, 0.0, 0.2, 1.0 + 3.0 * 0.2**2, 0.0)
    assert D_0 == pytest.approx(1.0)


def test_the_reference_is_the_smallest_resolved_amplitude():
    runs = runs_table()
    small = runs["force_per_pressure"] == 0.05
    runs.loc[small, "T_ER"] = np.nan  # the mobility at f is not resolved, at 2f it is
    runs.loc[small, "mu"] = [-1.0, 5.0]  # seed mean 2 +- 3
    (row,) = effective.effective_temperatures(runs, SWEEP).to_dict("records")
    assert row["force_per_pressure"] == 0.1
    assert row["status"] == "unchecked"  # no resolved second amplitude to compare with
    assert np.isnan(row["T_ER_reported"])


def test_an_unresolved_mobility_gives_no_temperature():
    (row,) = effective.effective_temperatures(runs_table(T_ER=np.nan), pd.DataFrame()).to_dict(
        "records"
    )
    assert row["status"] == "unresolved" and np.isnan(row["T_m"])


def _with_field_free(runs: pd.DataFrame, D: float) -> pd.DataFrame:
    """The runs plus a field-free continuation (f = 0) of each seed with D +- 0.1, no mu."""
    free = runs[runs["force_per_pressure"] == 0.05].assign(
        force_per_pressure=0.0, mu=np.nan, mu_err=np.nan, T_ER=np.nan, T_ER_err=np.nan
    )
    free["D"] = D + np.array([-0.1, 0.1])
    return pd.concat([runs, free], ignore_index=True)


def test_a_field_free_run_gives_the_zero_field_diffusion():
    """D(f = 0) measured replaces the extrapolation: D grows with the field (4 -> 6), the
    field-free D is 3, so T_ER = 3 / mu(0.05) = 1.5 with the status naming it."""
    runs = _with_field_free(runs_table(D_2f=6.0), D=3.0)
    (row,) = effective.effective_temperatures(runs, SWEEP).to_dict("records")
    assert row["force_per_pressure"] == 0.05  # the field-free run is never the reference
    assert row["status"] == "D field-free"
    assert row["D_0"] == pytest.approx(3.0) and row["D_0_err"] == pytest.approx(0.1)
    assert row["T_ER_reported"] == pytest.approx(1.5)
    assert row["z_D_at_0"] == pytest.approx((3.0 - 4.0) / np.hypot(0.1, 0.1))  # as z_D_at_<f>
    # a field-free D equal to the reference's: linear response all through, T_ER = D/mu
    same = _with_field_free(runs_table(), D=4.0)
    (row,) = effective.effective_temperatures(same, SWEEP).to_dict("records")
    assert row["status"] == "ok" and row["T_ER_reported"] == pytest.approx(2.0)
