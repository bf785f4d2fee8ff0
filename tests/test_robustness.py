"""The variant-against-baseline comparison, on hand-made sweep tables with a known answer."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from analysis.core import tables
from analysis.stats import verdicts
from analysis.study import claims, robustness
from analysis.study.studytables import StudyTables


def study(tmp_path, name, factor=1.0, rel_err=0.01, seeds=(1, 2, 3), spread=0.0):
    """Sweep runs at nu = 0.86, v = 0.01 and 0.1: U = 5 factor (1 + spread * (seed - 2)),
    every other quantity fixed, block errors rel_err."""
    rows = []
    for v in (0.01, 0.1):
        for s in seeds:
            u = 5.0 * factor * (1 + spread * (s - 2))
            row = {"protocol": "sweep", "nu": 0.86, "v_wall": v, "seed": s, "steady": True}
            for q, val in {"U": u, "P": 1000.0, "T_g": 2.0, "T_k": 0.01, "E_e": 4.0,
                           "mu_eff": 0.12, "I": 1e-4 * v}.items():  # fmt: skip
                row[q], row[f"{q}_err"] = val, rel_err * val
            rows.append(row)
    out = tmp_path / name
    tables.write_table(pd.DataFrame(rows), out / "tables" / "sweep_runs.csv")
    return StudyTables(out)


def test_point_means_use_the_seed_scatter_with_the_block_floor(tmp_path):
    pm = robustness.point_means(study(tmp_path, "s", spread=0.1)).set_index("v_wall")
    # U = 4.5, 5, 5.5 over P = 1000: mean 5e-3, sd 5e-4, seed error 5e-4/sqrt(3)
    assert pm.loc[0.01, "U/(P d^2)"] == pytest.approx(5e-3)
    assert pm.loc[0.01, "U/(P d^2)_err"] == pytest.approx(5e-4 / math.sqrt(3))
    # no scatter in mu_eff: the block floor sqrt(3 * (1.2e-3)^2) / 3
    assert pm.loc[0.01, "mu_eff_err"] == pytest.approx(1.2e-3 / math.sqrt(3))


@pytest.mark.parametrize(
    ("factor", "rel_err", "verdict"),
    [
        (1.1, 0.01, "reproduced"),
        (3.0, 0.01, "refuted"),
        (1.5, 0.01, "not reproduced"),
        (1.1, 1.0, "not resolved"),
    ],  # fmt: skip
)
def test_detail_verdicts(tmp_path, factor, rel_err, verdict):
    cmp = robustness.compare(
        study(tmp_path, "variant", factor, rel_err), study(tmp_path, "base", 1.0, rel_err)
    )
    u = cmp[(cmp["observable"] == "U/(P d^2)") & (cmp["v_wall"] == 0.01)].iloc[0]
    assert u["ratio"] == pytest.approx(factor)
    assert u["verdict"] == verdict
    unchanged = cmp[cmp["observable"] == "mu_eff"]
    assert (unchanged["ratio"] == 1.0).all() and (unchanged["z"] == 0.0).all()


def test_seed_over_block(tmp_path):
    r = robustness.seed_over_block(study(tmp_path, "s", rel_err=0.01, spread=0.1))
    u = r[(r["quantity"] == "U") & (r["v_wall"] == 0.1)].iloc[0]
    # sd of 4.5, 5, 5.5 is 0.5; mean block error 0.05
    assert u["seed_sd_over_block"] == pytest.approx(10.0)
    assert np.isfinite(r["seed_sd_over_block"]).all()


def test_at_equal_inertial_number_the_baseline_is_interpolated(tmp_path):
    """A variant at the baseline's inertial numbers (the ends of its range): U/(P d^2) of the
    baseline there, 5e-3, and the ratio 1.2 of a 1.2x U; outside the range, no row."""
    variant = study(tmp_path, "v", factor=1.2)
    runs = tables.read_table(variant.path("sweep_runs"))
    tables.write_table(runs, variant.path("sweep_runs"))
    cmp = robustness.compare_at_equal_I(StudyTables(variant.results), study(tmp_path, "b"))
    u = cmp[cmp["observable"] == "U/(P d^2)"]
    assert len(u) == 2 and u["ratio"].to_numpy() == pytest.approx([1.2, 1.2])
    assert u["baseline_at_I"].to_numpy() == pytest.approx([5e-3, 5e-3])
    # a variant outside the baseline's range of I is left out
    runs["I"] = runs["I"] * 100.0
    tables.write_table(runs, variant.path("sweep_runs"))
    assert robustness.compare_at_equal_I(StudyTables(variant.results), study(tmp_path, "b2")).empty


def _ramp_study(tmp_path, name, nu_c_by_run: dict) -> StudyTables:
    """A study whose ramp table holds, per (v_wall, seed), windows at nu = 0.70 ... 0.90
    with log(E_e/T_k) = 50 (nu - nu_c): the crossover of each run is its nu_c exactly."""
    nu = np.linspace(0.70, 0.90, 11)
    rows = [
        pd.DataFrame({"v_wall": v, "seed": s, "window": range(len(nu)), "nu": nu,
                      "E_e": np.exp(50.0 * (nu - c)), "T_k": 1.0})
        for (v, s), c in nu_c_by_run.items()
    ]  # fmt: skip
    out = tmp_path / name
    (out / "tables").mkdir(parents=True)
    pd.concat(rows).to_csv(out / "tables" / "ramp_timeseries.csv", index=False)
    return StudyTables(out)


def test_crossover_of_each_ramp_and_the_shift_by_hand(tmp_path):
    base = _ramp_study(
        tmp_path, "base", {(1.0, 1): 0.800, (1.0, 2): 0.802, (1.0, 3): 0.804, (0.3, 1): 0.79}
    )
    table = claims.crossover_table(base)
    assert list(zip(table["v_wall"], table["seed"])) == [(1.0, 1), (1.0, 2), (1.0, 3), (0.3, 1)]
    np.testing.assert_allclose(table["nu_c"], [0.800, 0.802, 0.804, 0.79], atol=1e-12)
    assert claims.crossover_nu(base) == pytest.approx(0.800)  # the first speed's first seed
    means = robustness.crossover_means(base).set_index("v_wall")
    assert means.loc[1.0, "nu_c"] == pytest.approx(0.802)
    assert means.loc[1.0, "nu_c_err"] == pytest.approx(0.002 / np.sqrt(3))  # std 0.002
    assert np.isnan(means.loc[0.3, "nu_c_err"])  # one seed: no seed error
    # a variant 0.030 higher at v = 1 (seed error 0.001 each): a shift of a whole step, shown
    far = _ramp_study(tmp_path, "far", {(1.0, s): 0.831 + 0.001 * (s - 2) for s in (1, 2, 3)})
    cmp = robustness.compare_crossover(far, base)
    assert len(cmp) == 1  # the variant has no v = 0.3 ramp
    row = cmp.iloc[0]
    assert row["shift"] == pytest.approx(0.029)
    assert row["shift_err"] == pytest.approx(np.hypot(0.001 / np.sqrt(3), 0.002 / np.sqrt(3)))
    assert row["verdict"] == "refuted"
    near = _ramp_study(tmp_path, "near", {(1.0, s): 0.803 + 0.001 * (s - 2) for s in (1, 2, 3)})
    assert robustness.compare_crossover(near, base).iloc[0]["verdict"] == "reproduced"


def test_difference_verdict():
    assert verdicts.difference_verdict(0.001, 0.001, 0.01, 0.02) == "reproduced"
    assert verdicts.difference_verdict(-0.05, 0.002, 0.01, 0.02) == "refuted"
    assert verdicts.difference_verdict(0.015, 0.01, 0.01, 0.02) == "not resolved"
    assert verdicts.difference_verdict(0.0, math.nan, 0.01, 0.02) == "not resolved"
    with pytest.raises(ValueError, match="within"):
        verdicts.difference_verdict(0.0, 0.1, 0.03, 0.02)
