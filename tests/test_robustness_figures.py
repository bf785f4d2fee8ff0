"""The robustness figures, drawn from the shipped tables: what they draw is what the comparison
table holds, and a referee's checks (labelled axes, legend entries that draw) pass."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from conftest import REPO_ROOT
from figure_checks import figure_defects

from analysis.figures import robustness as robustness_figures
from analysis.study import robustness
from analysis.study.studytables import StudyTables

SHIPPED = REPO_ROOT / "docs" / "results"
VARIANTS = ("robust_spring", "robust_soft", "robust_dt_coarse")


def _comparisons() -> pd.DataFrame:
    baseline = StudyTables(SHIPPED / "robust_viscous")
    return pd.concat(
        [robustness.compare_at_equal_I(StudyTables(SHIPPED / v), baseline) for v in VARIANTS],
        ignore_index=True,
    )


@pytest.mark.slow  # seconds of work, not LAMMPS (the fast tier stays an inner loop)
def test_the_ratio_figure_draws_every_comparison_with_its_error():
    comparisons = _comparisons()
    fig = robustness_figures.robustness_ratios(comparisons)
    assert figure_defects(fig) == []
    drawn = sum(
        len(line.get_xdata())
        for ax in fig.axes
        for container in ax.containers
        for line in container.lines[:1]
    )
    assert drawn == int((comparisons["ratio"] > 0).sum())
    labels = [t.get_text() for t in fig.legends[0].get_texts()]
    assert labels == ["spring", "soft", "dt_coarse"]


def test_a_ratio_a_log_axis_cannot_show_is_marked_not_dropped():
    rows = pd.DataFrame(
        {
            "study": "robust_x",
            "observable": "mu_eff",
            "nu": 0.86,
            "I": [1e-4, 1e-3],
            "ratio": [1.1, -0.5],
            "ratio_err": [0.1, 0.2],
        }
    )
    ax = robustness_figures.robustness_ratios(rows).axes[0]
    crosses = [ln for ln in ax.get_lines() if ln.get_marker() == "x"]
    assert len(crosses) == 1 and np.allclose(crosses[0].get_xdata(), [1e-3])


@pytest.mark.slow  # seconds of work, not LAMMPS (the fast tier stays an inner loop)
def test_scaled_energy_against_I_draws_one_series_per_study():
    studies = [StudyTables(SHIPPED / s) for s in ("robust_viscous", *VARIANTS)]
    fig = robustness_figures.scaled_energy_against_I(studies)
    assert figure_defects(fig) == []
    assert [t.get_text() for t in fig.axes[0].get_legend().get_texts()] == [
        "viscous", "spring", "soft", "dt_coarse"
    ]  # fmt: skip
    with pytest.raises(ValueError, match="no study has sweep points at nu = 0.5"):
        robustness_figures.scaled_energy_against_I(studies, nu=0.5)
