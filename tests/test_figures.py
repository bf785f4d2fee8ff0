"""The figures module leaves matplotlib's global state alone: no backend, no pyplot."""

from __future__ import annotations

import os
import subprocess
import sys

import pandas as pd
import pytest
from conftest import REPO_ROOT
from matplotlib.figure import Figure

from analysis import across, figure_files, figures, tables
from simulation import study


def test_importing_figures_keeps_the_chosen_backend():
    """A notebook or an application that chose a backend keeps it after importing figures."""
    # a backend that is neither matplotlib's automatic choice nor the Agg the module once forced
    chosen = "svg"
    code = (
        "import sys, matplotlib; "
        f"matplotlib.use({chosen!r}); "
        "import analysis.figures; "
        "print('matplotlib.pyplot' in sys.modules, matplotlib.get_backend())"
    )
    env = {k: v for k, v in os.environ.items() if k != "MPLBACKEND"}
    proc = subprocess.run(
        [sys.executable, "-c", code], cwd=REPO_ROOT, env=env, capture_output=True, text=True
    )
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.split() == ["False", chosen], proc.stdout + proc.stderr


def test_every_workflow_figure_saves_without_pyplot(tmp_path):
    """Each figure the workflow draws is a plain Figure that writes PNG and PDF, here from
    empty tables (the figures say so in the panel)."""
    for name, inputs in study.FIGURE_INPUTS.items():
        fig = getattr(figures, name)(*(pd.DataFrame() for _ in inputs))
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
    old = figures.runs_of(pd.DataFrame(), tables.read_table(walls / "tables/sweep_runs.csv"))
    old.loc[0, ["geometry", "n_flow"]] = [None, float("nan")]
    fig = figures.inertial_number_scaling(pd.DataFrame(), old)
    assert "ν=0.86, this study" in fig.axes[0].get_legend_handles_labels()[1]
    with pytest.raises(FileNotFoundError, match="no tables"):
        across.inertial_number_scaling([tmp_path / "missing"])
