"""The figures module leaves matplotlib's global state alone: no backend, no pyplot."""

from __future__ import annotations

import os
import subprocess
import sys

import pandas as pd
import pytest
from conftest import REPO_ROOT
from matplotlib.figure import Figure

from analysis.core import tables
from analysis.figures import across, figure_files, flow, paper
from analysis.figures.study_figures import STUDY_FIGURES


@pytest.mark.slow  # seconds of work, not LAMMPS (the fast tier stays an inner loop)
def test_importing_figures_keeps_the_chosen_backend():
    """A notebook or an application that chose a backend keeps it after importing figures."""
    # a backend that is neither matplotlib's automatic choice nor the Agg the module once forced
    chosen = "svg"
    code = (
        "import sys, matplotlib; "
        f"matplotlib.use({chosen!r}); "
        "import analysis.figures.study_figures; "
        "print('matplotlib.pyplot' in sys.modules, matplotlib.get_backend())"
    )
    env = {k: v for k, v in os.environ.items() if k != "MPLBACKEND"}
    proc = subprocess.run(
        [sys.executable, "-c", code], cwd=REPO_ROOT, env=env, capture_output=True, text=True
    )
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.split() == ["False", chosen], proc.stdout + proc.stderr


@pytest.mark.slow  # seconds of work, not LAMMPS (the fast tier stays an inner loop)
def test_every_workflow_figure_saves_without_pyplot(tmp_path):
    """Each figure the workflow draws is a plain Figure that writes PNG and PDF, here from
    empty tables (the figures say so in the panel)."""
    for name, figure in STUDY_FIGURES.items():
        fig = figure.draw(*(pd.DataFrame() for _ in figure.tables))
        assert isinstance(fig, Figure), name
        png, pdf = tmp_path / f"{name}.png", tmp_path / f"{name}.pdf"
        figure_files.save(fig, png, pdf)
        assert png.read_bytes().startswith(b"\x89PNG"), name
        assert pdf.read_bytes().startswith(b"%PDF"), name


def _study_runs(results, geometry, n_flow, steady):
    """A study directory whose sweep_runs hold two made-up runs of one system."""
    (results / "tables").mkdir(parents=True)
    q = {"I": [1e-3, 1e-2], "P": [10.0, 20.0], "U": [1.0, 4.0], "T_g": [0.5, 1.0]}
    q |= {"T_k": [0.01, 0.1], "E_e": [1.0, 3.0], "mu_eff": [0.2, 0.3]}
    runs = pd.DataFrame(q | {f"{k}_err": [0.0, 0.0] for k in q})
    runs = runs.assign(protocol="sweep", geometry=geometry, n_flow=n_flow, nu=0.86, steady=steady)
    tables.write_table(runs, results / "tables" / "sweep_runs.csv")
    tables.write_table(pd.DataFrame(), results / "tables" / "steady_runs.csv")
    return results


def test_the_inertial_number_scaling_tells_the_studies_systems_apart(tmp_path):
    """Two studies (walls, 200 disks; Lees-Edwards, 2000 disks) in one figure: a legend
    entry per system, the unsteady runs apart, and U/(P d_m^2) drawn as computed."""
    walls = _study_runs(tmp_path / "small", "walls", 200, [True, True])
    bulk = _study_runs(tmp_path / "large", "lees_edwards", 2000, [True, False])
    fig = across.inertial_number_scaling([walls, bulk])
    labels = fig.axes[0].get_legend_handles_labels()[1]
    assert labels == [
        "ν=0.86, Lees-Edwards, 2000 disks",
        "ν=0.86, Lees-Edwards, 2000 disks (not steady)",
        "ν=0.86, walls, 200 disks",
    ]
    points = [bars.lines[0] for bars in fig.axes[0].containers]  # the data line of each errorbar
    drawn = sorted(y for line in points for y in line.get_ydata())
    assert drawn == [0.1, 0.1, 0.2, 0.2]  # U / P of each run, both studies
    # rows of runs analysed before the columns existed are drawn as "this study"
    old = flow.runs_of(pd.DataFrame(), tables.read_table(walls / "tables/sweep_runs.csv"))
    old.loc[0, ["geometry", "n_flow"]] = [None, float("nan")]
    fig = flow.inertial_number_scaling(pd.DataFrame(), old)
    assert "ν=0.86, this study" in fig.axes[0].get_legend_handles_labels()[1]
    with pytest.raises(FileNotFoundError, match="no tables"):
        across.inertial_number_scaling([tmp_path / "missing"])


def _sweep(with_t_m=True):
    v = [0.01, 0.03, 0.1, 0.3, 1.0]
    sweep = pd.DataFrame(
        {
            "nu": 0.86,
            "v_wall": v,
            "U": [3.0, 3.1, 3.6, 5.0, 9.0],
            "T_g": [2.0, 2.05, 2.3, 3.0, 5.0],
            "T_k": [1e-5, 3e-5, 1e-4, 1e-3, 1e-2],
            "T_m": [2.5, 2.6, 2.9, 3.5, 6.0] if with_t_m else [float("nan")] * 5,
            "E_kin": [1e-5, 3e-5, 1e-4, 1e-3, 1e-2],
            "E_e_mean": [3.0, 3.1, 3.6, 5.0, 9.0],
            "steady": [True, True, False, True, True],
        }
    )
    for q in ("U", "T_g", "T_k", "T_m", "E_kin", "E_e_mean"):
        sweep[f"{q}_err"] = 0.05 * sweep[q]
    fits = pd.DataFrame(
        [
            {
                "nu": 0.86,
                "a": 1.5,
                "a_err": 0.1,
                "C": 1.2,
                "A": 5.0,
                "B": 0.5,
                "C_prime": 3.0,
                "D": 0.25,
                "v_slow_max": 0.1,
            }
        ]  # fmt: skip
    )
    return sweep, fits


@pytest.mark.parametrize("with_t_m", [True, False])
def test_sweep_figures_have_labelled_axes_and_drawn_legend_entries(with_t_m):
    from figure_checks import figure_defects

    sweep, fits = _sweep(with_t_m)
    assert figure_defects(paper.fig3_tg_vs_u(sweep, fits)) == []
    assert figure_defects(paper.fig4_temperatures(sweep)) == []


def test_the_checker_finds_an_unlabelled_axis_and_an_empty_legend_entry():
    from figure_checks import figure_defects

    fig = Figure()
    ax = fig.add_subplot()
    ax.plot([1, 2], [1, 2], label="data")
    ax.plot([1, 2], [float("nan")] * 2, label="nothing")
    ax.legend()
    ax.set_xlabel("x")
    assert figure_defects(fig) == [
        "axes 0: no y label",
        "axes 0: legend entry 'nothing' draws nothing",
    ]


def test_a_shipped_study_draws_its_figures_from_its_tables(tmp_path):
    """python -m analysis.figures: every figure the shipped tables allow, none without them,
    and a named figure whose table is missing refused by name."""
    from analysis.figures import draw

    study = REPO_ROOT / "docs" / "results" / "einstein_weak"
    names = set(draw.drawable(study))
    assert {"temperature_comparison", "fig3_tg_vs_u", "fig4_temperatures"} <= names
    assert "fig1_profiles" not in names  # no ramp_profiles table shipped
    (png,) = draw.draw_study(study, tmp_path, ["temperature_comparison"])
    assert png.read_bytes().startswith(b"\x89PNG") and png.with_suffix(".pdf").exists()
    with pytest.raises(FileNotFoundError, match="ramp_profiles.csv"):
        draw.draw_study(study, tmp_path, ["fig1_profiles"])
