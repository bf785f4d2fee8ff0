"""The variant-against-baseline comparison, on hand-made sweep tables with a known answer."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from analysis.core import tables
from analysis.study import robustness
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
