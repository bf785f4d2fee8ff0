"""The figures module leaves matplotlib's global state alone: no backend, no pyplot."""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pandas as pd
import pytest
from conftest import REPO_ROOT
from matplotlib.figure import Figure

from analysis.core import tables
from analysis.figures import across, common, figure_files, flow, paper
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


def test_an_unsteady_outlier_is_marked_at_the_edge_not_squashing_the_axis(tmp_path):
    """A transient's negative mu_eff lies beyond the steady runs' range: the linear axis
    keeps the steady range, the outlier is an open triangle at its edge, counted."""
    from figure_checks import figure_defects

    runs = tables.read_table(
        _study_runs(tmp_path, "walls", 200, [True, True]) / "tables/sweep_runs.csv"
    )
    outlier = runs.iloc[[0]].assign(mu_eff=-0.5, steady=False, I=3e-3)
    fig = flow.inertial_number_scaling(
        pd.DataFrame(), pd.concat([runs, outlier], ignore_index=True)
    )
    mu_ax = next(ax for ax in fig.axes if ax.get_ylabel() == r"$\mu_{eff}$")
    lo, hi = mu_ax.get_ylim()
    assert lo > 0.15 and hi < 0.35  # the steady 0.2 and 0.3, padded
    (edge,) = [line for line in mu_ax.lines if line.get_marker() == "v"]
    assert list(edge.get_ydata()) == [lo]
    assert any("1 unsteady beyond the axis" in t.get_text() for t in mu_ax.texts)
    assert figure_defects(fig) == []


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
    ax.legend(loc="lower right")
    ax.set_xlabel("x")
    assert figure_defects(fig) == [
        "axes 0: no y label",
        "axes 0: legend entry 'nothing' draws nothing",
        "axes 0: legend key 'nothing' matches nothing drawn",
    ]


def test_the_checker_finds_overprinted_labels_and_covered_data():
    """Matplotlib's own minor labels of a short log axis on a narrow panel overprint; a
    legend and an inset on the data; a key of a colour nothing is drawn in."""
    from figure_checks import figure_defects
    from matplotlib.lines import Line2D

    fig = Figure(figsize=(1.6, 2.0))
    ax = fig.add_subplot()
    ax.loglog([1.5, 4.0], [1.5, 4.0], "o")  # less than a decade: 2x10^0, 3x10^0 ... labelled
    ax.set(xlabel="x", ylabel="y")
    assert any("x tick label" in p and "overprints" in p for p in figure_defects(fig))
    assert not any("tick label" in p for p in figure_defects(common.tidy_log_ticks(fig)))

    fig = Figure(figsize=(4, 3))
    ax = fig.add_subplot()
    x = np.linspace(0.0, 1.0, 21)
    ax.plot(x, np.full_like(x, 0.5), "o", color="tab:blue", label="data")
    ax.set(xlabel="x", ylabel="y")
    ax.legend(handles=[Line2D([], [], color="tab:red", label="red")], loc="center")
    ax.inset_axes([0.0, 0.35, 0.2, 0.3]).plot([0, 1], [0, 1])
    defects = figure_defects(fig)
    assert any(d.startswith("axes 0: the legend covers") for d in defects), defects
    assert any(d.startswith("axes 0: an inset covers") for d in defects), defects
    assert "axes 0: legend key 'red' matches nothing drawn" in defects
    assert "axes 1: no x label" in defects  # the inset's
    assert any("overprints axes 1: y tick label" in d for d in defects)  # parent's on inset's


@pytest.mark.slow  # seconds of work, not LAMMPS (the fast tier stays an inner loop)
def test_every_figure_of_a_shipped_study_passes_the_checker():
    """Every figure the 200-disk temperature study's tables allow (all of the workflow's),
    drawn as the workflow draws it, has no defect the checker knows."""
    from figure_checks import figure_defects

    from analysis.figures import draw

    study = REPO_ROOT / "docs" / "results" / "temperatures_200"
    names = draw.drawable(study)
    assert {"fig3_tg_vs_u", "fig4_temperatures", "velocity_distributions"} <= set(names)
    for name in names:
        figure = STUDY_FIGURES[name]
        fig = figure.draw(
            *(tables.read_table(study / "tables" / f"{t}.csv") for t in figure.tables)
        )
        assert figure_defects(fig) == [], name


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
