"""The report's statements about the shipped tables (docs/results/) follow from those tables:
a change of the analysis that changes a verdict fails here, and so does a stale sentence."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from conftest import REPO_ROOT

from analysis.study import robustness
from analysis.study.claim_tests import lnv_law_test
from analysis.study.studytables import StudyTables

SHIPPED = REPO_ROOT / "docs" / "results"


def _study(name: str) -> StudyTables:
    path = SHIPPED / name
    if not (path / "tables").is_dir():
        pytest.fail(f"{path}: the shipped tables are missing (docs/results/README.md)")
    return StudyTables(path)


@pytest.mark.slow  # seconds of work, not LAMMPS (the fast tier stays an inner loop)
def test_the_viscous_law_refutes_the_ln_v_line_and_the_spring_law_has_no_rate_dependence():
    viscous = lnv_law_test(_study("robust_viscous")).set_index("quantity")
    spring = lnv_law_test(_study("robust_spring")).set_index("quantity")
    # docs/reproduction.md, Robustness: refuted for the viscous law (line p < 0.01, levelling
    # off accepted); the spring law's ln v slope of U is consistent with zero
    assert viscous.loc["U", "verdict"] == "refuted"
    assert viscous.loc["U", "p_line"] < 0.01 <= viscous.loc["U", "p_broken"]
    assert abs(spring.loc["U", "slope"]) < 2 * spring.loc["U", "slope_err"]


def test_the_softer_spring_is_a_detail_and_the_tangential_spring_is_not():
    base = _study("robust_viscous")
    soft = robustness.compare_at_equal_I(_study("robust_soft"), base)
    spring = robustness.compare_at_equal_I(_study("robust_spring"), base)
    for observable in ("U/(P d^2)", "T_g/(P d^2)"):
        rows = soft[soft["observable"] == observable]
        assert len(rows) >= 3 and (rows["verdict"] == "reproduced").all(), rows
        ratio = spring[spring["observable"] == observable]["ratio"]
        assert (ratio > 3.0).all() and (ratio < 7.0).all(), ratio


def test_the_coarser_time_step_is_a_detail_for_the_quasi_static_energies():
    base = _study("robust_viscous")
    coarse = robustness.compare_at_equal_I(_study("robust_dt_coarse"), base)
    for observable in ("U/(P d^2)", "T_g/(P d^2)", "mu_eff"):
        rows = coarse[coarse["observable"] == observable]
        assert len(rows) >= 3 and (rows["verdict"] == "reproduced").all(), rows


def test_green_kubo_and_einstein_temperatures_agree_at_the_weak_field_point():
    table = pd.read_csv(SHIPPED / "einstein_weak" / "tables" / "temperature_comparison.csv")
    row = table.iloc[0]
    assert (row["nu"], row["v_wall"], row["n_seeds"]) == (pytest.approx(0.86), 1.0, 3)
    gk, er = row["T_GK_over_P"], row["T_ER_all_over_P"]
    err = np.hypot(row["T_GK_over_P_err"], row["T_ER_all_over_P_err"])
    assert abs(gk - er) < err  # docs: ratio 1.15 +- 0.33
    assert min(gk, er) > 10 * row["T_g_over_P"] > 10 * row["T_k_over_P"]
    # the density temperature is not resolved there (its error about its value)
    assert row["T_rho_over_P_err"] > 0.5 * row["T_rho_over_P"]


def test_the_shipped_comparison_is_what_its_tables_give():
    """temperature_comparison.csv of einstein_weak is regenerated, to the last digit, from the
    study's other shipped tables (python -m analysis.study.temperature_comparison)."""
    from analysis.study import temperature_comparison

    study = SHIPPED / "einstein_weak"
    shipped = pd.read_csv(study / "tables" / "temperature_comparison.csv")
    again = temperature_comparison.compare_study(study)
    pd.testing.assert_frame_equal(
        again.reset_index(drop=True), shipped, check_exact=False, rtol=1e-12
    )


@pytest.mark.slow  # seconds of work, not LAMMPS (the fast tier stays an inner loop)
def test_hertz_mindlin_disks_have_the_static_friction_laws_scaled_energies():
    """docs/reproduction.md, Robustness: Hertz-Mindlin disks at nu = 0.86 carry the spring
    law's U/(P d_m^2) (3-6x the viscous law's at equal I), and their U falls with ln v, so
    the single line fits but the paper's rising law is refuted by its direction."""
    hertz, spring = _study("robust_hertz"), _study("robust_spring")
    base = _study("robust_viscous")
    ratios = robustness.compare_at_equal_I(hertz, base)
    energy = ratios[ratios["observable"] == "U/(P d^2)"]
    assert len(energy) >= 3 and (energy["verdict"] == "refuted").all(), energy
    scaled = [
        (s.sweep_runs.query("nu > 0.85")["U"] / s.sweep_runs.query("nu > 0.85")["P"]).median()
        for s in (hertz, spring)
    ]
    assert scaled[0] == pytest.approx(scaled[1], rel=0.2)
    law = lnv_law_test(hertz).set_index("quantity")
    assert law.loc["U", "slope"] < 0 and law.loc["U", "p_line"] > 0.05
    assert law.loc["U", "p_rising"] < 0.01 and law.loc["U", "verdict"] == "refuted"
