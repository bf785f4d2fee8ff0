"""A study's tables are read once each, and a table the study lacks is an empty frame."""

from __future__ import annotations

import pandas as pd
import pytest

from analysis.core import tables
from analysis.study import claim_tests, claims, reproduction
from analysis.study.studytables import StudyTables


def _runs(protocol: str, nus) -> pd.DataFrame:
    """System rows of a few made-up runs (enough columns for the steady-run claims)."""
    n = len(nus)
    return pd.DataFrame(
        {
            "protocol": protocol,
            "nu": nus,
            "v_wall": 1.0,
            "seed": range(1, n + 1),
            "strain": 4.0,
            "strain_analysed": 3.0,
            "T_k": 2.0,
            "T_e": 1.0,
            "E_e": 3.0,
        }
    )


@pytest.fixture
def study_dir(tmp_path):
    """A study with steady runs only: no sweep, no ramp, and an empty sweep_runs table."""
    (tmp_path / "tables").mkdir()
    # seed averages land on nu to round-off only
    tables.write_table(_runs("steady", [0.86 + 1e-12, 0.8]), tmp_path / "tables/steady_runs.csv")
    tables.write_table(pd.DataFrame(), tmp_path / "tables/sweep_runs.csv")
    return tmp_path


def test_each_table_is_read_once(study_dir, monkeypatch):
    reads = []
    real = tables.read_table
    monkeypatch.setattr(tables, "read_table", lambda path: reads.append(path) or real(path))
    study = StudyTables(study_dir)
    assert study.steady_runs is study.steady_runs
    assert len(study.all_runs) == 2  # the empty sweep_runs table adds no rows
    claims.steady_ratios(study)
    claims.strains(study)
    assert sorted(p.name for p in reads) == ["steady_runs.csv", "sweep_runs.csv"]


def test_missing_tables_are_empty_and_the_report_still_renders(study_dir):
    study = StudyTables(str(study_dir))  # a str is taken as a path
    assert study.results == study_dir and study.name == study_dir.name
    assert study.sweep.empty and study.ramp_profiles.empty and study.ramp_cells.empty
    ratios = claims.steady_ratios(study)
    assert sorted(ratios["nu"]) == [0.8, 0.86]
    text = reproduction.report(study_dir)
    assert "| 0.86 | 1 | 4 | 0.5 | 1.5 |" in text
    assert "## Power-law and ln v fits\n\n(no data)\n" in text


def test_the_power_of_the_stationarity_test_names_the_weak_steady_runs(tmp_path):
    """Steady runs whose test could hide a drift over POWER_LIMIT are counted and named;
    an unsteady run is not "weak" (it failed the test), an untested one (NaN) is."""
    (tmp_path / "tables").mkdir()
    runs = _runs("sweep", [0.8] * 4).assign(
        v_wall=[10.0, 1.0, 0.1, 0.01],
        steady=[True, True, False, True],
        detectable_drift=[0.05, 0.5, 0.9, float("nan")],
    )
    tables.write_table(runs, tmp_path / "tables/sweep_runs.csv")
    (row,) = claims.stationarity_power(StudyTables(tmp_path)).to_dict("records")
    assert row["runs"] == 4 and row["steady runs"] == 3
    assert row[f"steady, detectable drift > {claims.POWER_LIMIT:g}"] == 2
    assert row["weak at v (seed)"] == "1 (2), 0.01 (4)"
    assert row["median detectable drift"] == pytest.approx(0.5)
    assert row["largest"] == pytest.approx(0.9)
    assert claims.stationarity_power in [claim for _, claim in reproduction.SECTIONS]


def test_run_agreement_compares_the_same_runs_in_standard_errors(tmp_path):
    """Run by run: T_k 2.0 +- 0.1 against 1.7 +- 0.2 is a ratio 2/1.7 and z = 0.3/sqrt(0.05);
    a run only one study has is left out."""
    dirs = []
    for name, T_k, err, seeds in (("a", 2.0, 0.1, [1, 2]), ("b", 1.7, 0.2, [1])):
        (tmp_path / name / "tables").mkdir(parents=True)
        runs = _runs("sweep", [0.86] * len(seeds)).assign(seed=seeds, T_k=T_k, T_k_err=err)
        tables.write_table(runs, tmp_path / name / "tables/sweep_runs.csv")
        dirs.append(StudyTables(tmp_path / name))
    (row,) = claim_tests.run_agreement(*dirs, quantities=("T_k",)).to_dict("records")
    assert (row["nu"], row["v_wall"], row["seed"]) == (0.86, 1.0, 1)
    assert row["T_k ratio"] == pytest.approx(2.0 / 1.7)
    assert row["T_k z"] == pytest.approx(0.3 / 0.05**0.5)
