"""The figures module leaves matplotlib's global state alone: no backend, no pyplot."""

from __future__ import annotations

import os
import subprocess
import sys

import pandas as pd
from conftest import REPO_ROOT
from matplotlib.figure import Figure

from analysis import figure_files, figures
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
