"""The analysis notebooks run top to bottom on a real study's tables."""

from __future__ import annotations

import nbformat
import pytest
from conftest import REPO_ROOT
from nbclient import NotebookClient

NOTEBOOKS = sorted((REPO_ROOT / "analysis" / "notebooks").glob("*.ipynb"))


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.name for p in NOTEBOOKS])
def test_notebook_executes(path, tiny_study, monkeypatch):
    results = next((tiny_study / "results").iterdir())
    monkeypatch.setenv("GT_RESULTS", str(results))
    nb = nbformat.read(path, as_version=4)
    NotebookClient(
        nb, timeout=300, kernel_name="python3", resources={"metadata": {"path": str(path.parent)}}
    ).execute()
    errors = [
        o
        for c in nb.cells
        if c.cell_type == "code"
        for o in c.get("outputs", [])
        if o.get("output_type") == "error"
    ]
    assert not errors
    # the comparison table of the T_m forms was produced
    assert any("sqrt_ratio" in str(o) for c in nb.cells for o in c.get("outputs", []))
