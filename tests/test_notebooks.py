"""The analysis notebooks run top to bottom on a real study's tables."""

from __future__ import annotations

import nbformat
import pytest
from conftest import REPO_ROOT
from nbclient import NotebookClient

pytestmark = pytest.mark.slow

NOTEBOOKS = sorted((REPO_ROOT / "analysis" / "notebooks").glob("*.ipynb"))
#: What each notebook must show, as (output type, text in it): a notebook added without an
#: entry here fails its test.
EXPECTED = {
    # the comparison table of the T_m forms
    "explore_sweep.ipynb": [("text/html", "sqrt_ratio")],
    # a picture (the snapshots, the profiles) and the table of the re-analysis
    "explore_run.ipynb": [("image/png", ""), ("text/html", "n_strips")],
}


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
    assert not errors, errors
    data = [o.get("data", {}) for c in nb.cells for o in c.get("outputs", [])]
    for kind, text in EXPECTED[path.name]:
        assert any(text in str(d.get(kind, "")) for d in data if kind in d), (kind, text)
