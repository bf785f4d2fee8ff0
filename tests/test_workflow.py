"""The Snakemake workflow: dry runs of both configs, a tiny end-to-end study, a no-op rerun."""

from __future__ import annotations

import json

import pandas as pd
import pytest
import yaml
from conftest import REPO_ROOT, TINY_CONFIG
from conftest import run_snakemake as _snakemake

from analysis.figures.study_figures import STUDY_FIGURES
from simulation import study
from simulation.config import load_config

pytestmark = pytest.mark.slow


@pytest.mark.parametrize(
    "configfiles",
    [
        ("config/config.yaml",),
        ("config/paper.yaml",),
        # the paper-scale companions, laid over the paper config
        ("config/paper.yaml", "config/paper_bulk.yaml"),
        ("config/paper.yaml", "config/paper_band.yaml"),
        ("config/paper.yaml", "config/paper_plateau.yaml"),
    ],
    ids=lambda files: "+".join(f.removeprefix("config/") for f in files),
)
def test_dry_run_plans_every_figure(configfiles, tmp_path):
    paths = [REPO_ROOT / f for f in configfiles]
    proc = _snakemake(tmp_path, "-n", "--cores", "2", "--configfile", *map(str, paths))
    cfg = load_config(*paths)
    plan = study.plan(cfg)
    out = proc.stdout + proc.stderr
    n_runs = len(plan.shear_runs) + len(plan.ramps)
    counts = {}
    for line in out.splitlines():
        parts = line.split()
        if len(parts) == 2 and parts[1].isdigit():
            counts[parts[0]] = int(parts[1])
    assert counts.get("prepare") == len(plan.packings())
    assert counts.get("shear", 0) + counts.get("ramp", 0) == n_runs
    assert counts.get("analyze") == n_runs
    assert counts.get("figure") == len(STUDY_FIGURES)


def test_tiny_study_makes_every_output(tiny_study):
    cfg = load_config(TINY_CONFIG)
    results = tiny_study / "results" / cfg["study"]
    for name in STUDY_FIGURES:
        for ext in ("png", "pdf"):
            path = results / "figures" / f"{name}.{ext}"
            assert path.stat().st_size > 1000, path
    for name in study.TABLES:
        assert (results / "tables" / f"{name}.csv").exists(), name
    plan = study.plan(cfg)
    for run in plan.shear_runs + plan.ramps:
        run_dir = results / run.path
        for f in (
            "meta.json",
            "atoms.dump.gz",
            "contacts.dump.gz",
            "log.lammps",
            "cells.csv",
            "system.csv",
        ):
            assert (run_dir / f).exists(), run_dir / f


def test_every_figure_of_the_tiny_study_is_labelled_and_its_legends_draw(tiny_study):
    """Each study figure, drawn again from the tiny study's tables, has a label on every axis
    that shows data and no legend entry without a drawn point (tests/figure_checks.py)."""
    from figure_checks import figure_defects

    from analysis.core import tables as table_io

    cfg = load_config(TINY_CONFIG)
    table_dir = tiny_study / "results" / cfg["study"] / "tables"
    defects = {}
    for name, figure in STUDY_FIGURES.items():
        frames = [table_io.read_table(table_dir / f"{t}.csv") for t in figure.tables]
        found = figure_defects(figure.draw(*frames))
        if found:
            defects[name] = found
    assert defects == {}


def test_tiny_study_tables_are_sane(tiny_study):
    cfg = load_config(TINY_CONFIG)
    tables = tiny_study / "results" / cfg["study"] / "tables"
    steady = pd.read_csv(tables / "steady_runs.csv")
    assert sorted(steady["nu"].round(4)) == sorted(round(nu, 4) for nu in cfg["steady"]["nu"])
    for col in ("T_k", "E_e", "T_g", "U"):
        assert (steady[col] > 0).all(), col
    assert (steady["T_e"] >= 0).all()
    assert ((steady["T_g"] - steady["T_k"] - steady["T_e"]).abs() <= 1e-9 * steady["T_g"]).all()
    # denser packings store more elastic energy at the same wall speed
    ordered = steady.sort_values("nu")
    assert ordered["E_e"].iloc[-1] > ordered["E_e"].iloc[0]
    sweep = pd.read_csv(tables / "sweep.csv")
    assert len(sweep) == sum(len(s["v_wall"]) for s in cfg["sweeps"])
    assert (sweep["T_m"] > 0).all()


def test_every_run_has_the_mechanics_and_heat_columns(tiny_study):
    from analysis.frame import heat
    from analysis.runpass import windows

    results = tiny_study / "results" / load_config(TINY_CONFIG)["study"]
    systems = sorted(results.glob("*/*/*/seed~*/system.csv"))
    assert {p.relative_to(results).parts[0] for p in systems} == {"steady", "sweep", "ramp"}
    for path in systems:
        row = pd.read_csv(path).iloc[0]
        for col in ("P", "mu_eff", "I", "R_E", "P_in", "D_rate", "dE_dt", "energy_closure"):
            assert col in row.index, (path, col)
        assert row["P"] > 0 and row["D_rate"] > 0, path
        cells = pd.read_csv(path.parent / "cells.csv")
        for col in (*windows.MECHANICS_COLUMNS, *heat.FLUX_COLUMNS):
            assert col in cells, (path, col)
    heat_profiles = pd.read_csv(results / "tables" / "heat_profiles.csv")
    assert set(heat_profiles["nu"].round(2)) == set(load_config(TINY_CONFIG)["steady"]["nu"])


def test_rerun_does_nothing(tiny_study):
    proc = _snakemake(tiny_study, "-n", "--cores", "2", "--configfile", str(TINY_CONFIG))
    assert "Nothing to be done" in proc.stdout + proc.stderr


def test_report_has_the_figures(tiny_study):
    report = tiny_study / "report.html"
    _snakemake(tiny_study, "--configfile", str(TINY_CONFIG), "--report", str(report))
    assert report.stat().st_size > 10_000


def test_reproduction_report_from_the_tables(tiny_study):
    from analysis.study import claims, reproduction
    from analysis.study.studytables import StudyTables

    results = tiny_study / "results" / load_config(TINY_CONFIG)["study"]
    text = reproduction.report(results, compare=[results])
    for heading in (
        "Steady runs",
        "Power-law and ln v fits",
        "Which T_m form",
        "Main numbers side by side",
    ):
        assert heading in text
    study = StudyTables(results)
    ratios = claims.steady_ratios(study)
    assert (ratios["T_e/T_k"] > 0).all()
    # T_m/T_g of both forms at both sweep ends
    tr = claims.temperature_ratios(study)
    assert len(tr) == 2 and (tr["T_m/T_g (sqrt_ratio)"] > 0).all()


def test_finished_tables_of_a_finished_study_are_its_sweep_tables(tiny_study, tmp_path):
    """simulation.finished_tables on a study whose every rung has finished gives the tables
    the workflow's aggregate_sweeps wrote, byte for byte."""
    from simulation import finished_tables

    results = tiny_study / "results" / load_config(TINY_CONFIG)["study"]
    finished_tables.main([str(results), str(tmp_path), "--config", str(TINY_CONFIG)])
    for name in ("sweep_runs", "sweep", "sweep_fits"):
        mine = (tmp_path / "tables" / f"{name}.csv").read_bytes()
        assert mine == (results / "tables" / f"{name}.csv").read_bytes(), name
    assert not (tmp_path / "runs").exists()  # every rung had the workflow's system.csv
    # and the config the workflow recorded for the study
    recorded = json.loads((results / "config.json").read_text())
    assert json.loads((tmp_path / "config.json").read_text()) == recorded


def test_configfile_is_used_alone_not_laid_over_the_quick_study(tmp_path):
    """A key a study config leaves out takes the schema's default, not the quick study's value
    (config/config.yaml sets analysis.steady_only: false; the schema default is true)."""
    cfg = yaml.safe_load(TINY_CONFIG.read_text())
    del cfg["analysis"]["steady_only"]
    path = tmp_path / "study.yaml"
    path.write_text(yaml.safe_dump(cfg))
    _snakemake(tmp_path, "results/tiny/config.json", "--cores", "1", "--configfile", str(path))
    used = json.loads((tmp_path / "results" / "tiny" / "config.json").read_text())
    assert used["analysis"]["steady_only"] is True
    assert used["system"]["n_flow"] == cfg["system"]["n_flow"]
    # without --configfile the quick study is the default, and --config overrides single keys
    _snakemake(tmp_path, "results/mine/config.json", "--cores", "1", "--config", "study=mine")
    quick = yaml.safe_load((REPO_ROOT / "config" / "config.yaml").read_text())
    used = json.loads((tmp_path / "results" / "mine" / "config.json").read_text())
    assert used["analysis"]["steady_only"] is quick["analysis"]["steady_only"] is False


def test_a_ramp_at_each_speed_gives_its_crossover_and_the_first_the_profiles(tiny_study):
    from analysis.study import claims
    from analysis.study.studytables import StudyTables

    cfg = load_config(TINY_CONFIG)
    results = tiny_study / "results" / cfg["study"]
    speeds = study.ramp_speeds(cfg)
    assert len(speeds) == 2
    ts = pd.read_csv(results / "tables" / "ramp_timeseries.csv")
    assert list(ts["v_wall"].unique()) == list(speeds)
    # each ramp's nu rises from nu_start to nu_end, the slower one over the longer time
    for v, grp in ts.groupby("v_wall"):
        assert grp["nu"].is_monotonic_increasing and grp["nu"].iloc[-1] > 0.8, v
    assert ts[ts["v_wall"] == speeds[0]]["t_end"].max() == pytest.approx(
        speeds[1] / speeds[0] * ts[ts["v_wall"] == speeds[1]]["t_end"].max(), rel=0.05
    )
    table = claims.crossover_table(StudyTables(results))
    assert list(table["v_wall"]) == list(speeds)
    assert claims.crossover_nu(StudyTables(results)) == table["nu_c"].iloc[0]
    assert 0.70 < table["nu_c"].iloc[0] < 0.86
    profiles = pd.read_csv(results / "tables" / "ramp_profiles.csv")
    assert set(profiles["v_wall"]) == {speeds[0]}
