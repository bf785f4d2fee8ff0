"""The generated blocks of docs/reproduction.md match what the shipped tables give, and the
block writer formats, parses and refuses as documented."""

from __future__ import annotations

import math

import pandas as pd
import pytest
from conftest import REPO_ROOT

from analysis.core import tables
from analysis.study import report_blocks

REPORT = REPO_ROOT / "docs" / "reproduction.md"


@pytest.mark.slow  # seconds of work, not LAMMPS (the fast tier stays an inner loop)
def test_the_reports_generated_blocks_match_the_shipped_tables():
    text = REPORT.read_text()
    assert text.count("<!-- generated: ") >= 4
    _, changed = report_blocks.render(text, REPO_ROOT)
    assert changed == [], "regenerate: python -m analysis.study.report_blocks docs/reproduction.md"


@pytest.mark.parametrize(
    "value, error, text",
    [
        (0.18734, 0.04712, "0.187 ± 0.047"),
        (1344.2, 56.9, "1344 ± 57"),
        (5.6, 1.1, "5.6 ± 1.1"),
        (1.515e-4, 3.8e-6, "(1.515 ± 0.038)e-4"),
        (25300.0, 1200.0, "(2.53 ± 0.12)e4"),
        (0.35, math.nan, "0.35"),
        (math.nan, 0.1, "–"),
    ],
)
def test_values_are_rounded_to_two_digits_of_their_error(value, error, text):
    assert report_blocks.format_value(value, error) == text


def _comparison_study(root):
    """A study directory whose temperature_comparison.csv holds one hand-made state."""
    row = {"nu": 0.86, "v_wall": 1.0, "I": 3.1e-3, "n_seeds": 3, "P": 1000.0, "P_err": 50.0}
    for column, _ in report_blocks.TEMPERATURE_MEMBERS:
        row[f"{column}_over_P"], row[f"{column}_over_P_err"] = 0.2, 0.05
    row["T_m_over_P"] = math.nan
    row["gk_resolved"] = False
    (root / "s" / "tables").mkdir(parents=True)
    tables.write_table(pd.DataFrame([row]), root / "s" / "tables" / "temperature_comparison.csv")


def test_a_block_is_written_between_its_markers_and_then_is_up_to_date(tmp_path):
    _comparison_study(tmp_path)
    doc = (
        "before\n<!-- generated: temperatures study=s -->\nold text\n<!-- end generated -->\nafter"
    )
    text, changed = report_blocks.render(doc, tmp_path)
    assert changed == ["<!-- generated: temperatures study=s -->"]
    lines = text.split("\n")
    assert lines[0] == "before" and lines[-1] == "after" and "old text" not in text
    header, _, row = lines[2:5]
    assert header.startswith("| ν | v | I | seeds | P | T_k/(P d²)")
    cells = [c.strip() for c in row.strip("|").split("|")]
    assert cells[:5] == ["0.86", "1", "0.0031", "3", "1000 ± 50"]
    assert cells[7] == "–"  # T_m not measured
    assert cells[11] == "0.200 ± 0.050 (plateau not resolved)"  # T_GK
    assert report_blocks.render(text, tmp_path)[1] == []


def test_a_bad_block_is_refused_naming_its_line(tmp_path):
    with pytest.raises(ValueError, match="line 2: unknown block kind 'nope'"):
        report_blocks.render("x\n<!-- generated: nope a=b -->\n<!-- end generated -->", tmp_path)
    with pytest.raises(ValueError, match="line 1: block 'lnv' has no closing"):
        report_blocks.render("<!-- generated: lnv studies=s -->\ntext", tmp_path)
    with pytest.raises(ValueError, match="line 1: block 'temperatures'"):
        report_blocks.render(
            "<!-- generated: temperatures x=s -->\n<!-- end generated -->", tmp_path
        )


def test_the_command_checks_and_rewrites(tmp_path, capsys):
    _comparison_study(tmp_path)
    doc = tmp_path / "doc.md"
    doc.write_text("<!-- generated: temperatures study=s -->\n<!-- end generated -->\n")
    assert report_blocks.main([str(doc), "--check", "--root", str(tmp_path)]) == 1
    assert "out of date" in capsys.readouterr().out
    assert report_blocks.main([str(doc), "--root", str(tmp_path)]) == 0
    assert report_blocks.main([str(doc), "--check", "--root", str(tmp_path)]) == 0


@pytest.mark.slow  # seconds of work, not LAMMPS (the fast tier stays an inner loop)
def test_a_robustness_block_without_overlap_in_I_has_no_rows_and_one_at_equal_speed_has():
    """At nu = 0.80 mu = 0.1 moves I outside the baseline's range: nothing to compare at equal
    I (no rows, no error), every speed at equal v."""
    args = (REPO_ROOT, "docs/results/robust_viscous_nu080", "docs/results/robust_mu_low")
    assert report_blocks.robustness_block(*args) == "(no rows)\n"
    at_v = report_blocks.robustness_block(*args, at="v").splitlines()
    assert len(at_v) == 2 + 3 and at_v[0].endswith("| I | P | verdict |")
    with pytest.raises(ValueError, match="at must be I or v"):
        report_blocks.robustness_block(*args, at="T")
