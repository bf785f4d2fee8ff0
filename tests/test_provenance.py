"""Which analysis modules each rule's digest covers (read from the imports, nothing run)."""

from __future__ import annotations

from pathlib import Path

import pytest
from conftest import REPO_ROOT

from simulation import provenance

SCRIPTS = REPO_ROOT / "workflow" / "scripts"


def names(script: str) -> set[str]:
    """The analysis modules the rule script uses, as paths inside the package."""
    root = Path(provenance.analysis.__file__).parent
    return {
        p.relative_to(root).as_posix()
        for p in provenance.analysis_modules(SCRIPTS / f"{script}.py")
    }


#: The modules of the figure families.
FIGURE_MODULES = {f"figures/{m}.py" for m in ("paper", "distributions", "flow", "temperatures")}


def test_the_analysis_pass_covers_its_observers_and_not_the_drawing():
    used = names("analyze")
    runpass = {f"runpass/{m}.py" for m in ("per_run", "stream", "windows", "summary", "histograms")}
    assert runpass <= used
    assert {"runpass/snapshot_data.py", "runpass/profiles.py", "dumps/readers.py"} <= used
    assert {"__init__.py", "runpass/__init__.py"} <= used
    drawing = {"figures/__init__.py", "figures/snapshot.py", "study/distributions.py"}
    assert (drawing | {"study/claims.py"}).isdisjoint(used)
    assert FIGURE_MODULES.isdisjoint(used)


def test_figures_and_snapshots_do_not_depend_on_each_other():
    assert "figures/snapshot.py" not in names("figure")
    assert FIGURE_MODULES.isdisjoint(names("snapshot"))
    assert FIGURE_MODULES <= names("figure") and "figures/snapshot.py" in names("snapshot")


def test_the_distribution_table_does_not_depend_on_the_pass():
    used = names("energy_distributions")
    assert "study/distributions.py" in used
    assert {f"runpass/{m}.py" for m in ("stream", "histograms", "windows")}.isdisjoint(used)


@pytest.mark.parametrize(
    "source",
    [
        "from analysis import sub\n",
        "from analysis.sub import helper\n",
        "import analysis.sub.helper\n",
    ],
)
def test_a_subpackage_is_followed(tmp_path, monkeypatch, source):
    """A module in a subpackage of ``analysis`` is part of the digest of a script using it."""
    package = tmp_path / "analysis"
    (package / "sub").mkdir(parents=True)
    (package / "__init__.py").write_text("")
    (package / "sub" / "__init__.py").write_text("from . import helper\n")
    (package / "sub" / "helper.py").write_text("from .. import base\n")
    (package / "base.py").write_text("X = 1\n")
    (package / "unused.py").write_text("Y = 2\n")
    script = tmp_path / "script.py"
    script.write_text(source)
    monkeypatch.setattr(provenance.analysis, "__file__", str(package / "__init__.py"))
    found = {str(p.relative_to(package)) for p in provenance.analysis_modules(script)}
    assert found == {"__init__.py", "sub/__init__.py", str(Path("sub/helper.py")), "base.py"}
    before = provenance.analysis_code_digest(script)
    (package / "unused.py").write_text("Y = 4\n")
    assert provenance.analysis_code_digest(script) == before
    (package / "base.py").write_text("X = 3\n")
    assert provenance.analysis_code_digest(script) != before


def test_adding_a_ramp_speed_leaves_the_other_ramps_inputs_unchanged(tiny_config):
    ramp = {**tiny_config["ramp"], "time": 2.0}
    one = {**tiny_config, "ramp": {**ramp, "v_wall": [1.0]}}
    two = {**tiny_config, "ramp": {**ramp, "v_wall": [1.0, 0.3]}}
    assert provenance.ramp_inputs(one, 1.0) == provenance.ramp_inputs(two, 1.0)
    assert provenance.ramp_inputs(two, 0.3) != provenance.ramp_inputs(two, 1.0)
    # one speed written as a number: the section as written (the digest of older studies)
    scalar = {**tiny_config, "ramp": {**ramp, "v_wall": 1.0}}
    assert provenance.ramp_inputs(scalar) == provenance.ramp_inputs(scalar, 1.0)
    with pytest.raises(ValueError, match="needs the ramp's own v_wall"):
        provenance.ramp_inputs(two)
