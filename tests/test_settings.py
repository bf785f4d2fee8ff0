"""Analysis settings: the library's defaults are the schema's, and analysis stands alone.

:mod:`analysis.core.settings` states the defaults of the analysis library (for
notebooks and re-analyses); the workflow's config schema states them for the
pipeline.  The two must agree.  The analysis package is a library below the
run control: it imports no ``simulation``, no YAML, no JSON schema, no
Snakemake and starts no processes.
"""

from __future__ import annotations

import ast
import dataclasses
import subprocess
import sys
from pathlib import Path

import pytest

from analysis.core import settings
from simulation import config

REPO_ROOT = Path(__file__).resolve().parent.parent
ANALYSIS_DIR = REPO_ROOT / "analysis"
FORBIDDEN_IMPORTS = ("simulation", "subprocess", "yaml", "jsonschema", "snakemake")


def test_defaults_equal_the_schema_defaults():
    schema = config.section_defaults("analysis")
    library = settings.AnalysisSettings().as_dict()
    assert set(library) == set(schema)
    for key, value in schema.items():
        assert library[key] == value, f"analysis.{key}: library {library[key]!r}, schema {value!r}"
        assert type(library[key]) is type(value), f"analysis.{key}: types differ"
    # the field defaults themselves, not only as_dict()
    fields = {f.name: f.default for f in dataclasses.fields(settings.AnalysisSettings)}
    assert fields == schema


def test_config_section_resolves_to_the_same_settings():
    cfg = config.validate({"study": "x"})
    assert config.analysis_settings(cfg) == settings.AnalysisSettings()


def test_partial_dict_fills_the_rest():
    resolved = settings.resolve({"cell_width": 3.0})
    assert isinstance(resolved, settings.AnalysisSettings)
    assert resolved.cell_width == 3.0
    expected = {**config.section_defaults("analysis"), "cell_width": 3.0}
    assert resolved.as_dict() == expected
    assert settings.resolve(None) == settings.resolve({}) == settings.AnalysisSettings()
    assert settings.resolve(resolved) is resolved


def test_unknown_key_is_refused_by_name():
    with pytest.raises(ValueError, match="cell_widht"):
        settings.resolve({"cell_widht": 3.0})


@pytest.mark.parametrize(
    "key, value",
    [
        ("cell_width", 0.0),
        ("x_bins", 0),
        ("window_frames", 0),
        ("transient_fraction", 1.0),
        ("du2", "nonsense"),
        ("tm_form", "nonsense"),
        ("slow_fraction", 0.0),
        ("steady_sigma", -1.0),
    ],
)
def test_out_of_range_value_is_refused_by_name(key, value):
    with pytest.raises(ValueError, match=rf"analysis\.{key}\b"):
        settings.resolve({key: value})


@pytest.mark.slow  # seconds of work, not LAMMPS (the fast tier stays an inner loop)
def test_analysis_imports_no_run_control():
    code = (
        "import sys, analysis.dumps.readers, analysis.frame.energies, analysis.study.thermo, "
        "analysis.core.tables, "
        "analysis.study.aggregate, analysis.figures, analysis.study.reproduction; "
        "print(sorted(m for m in sys.modules "
        "if m.split('.')[0] in ('simulation','jsonschema','yaml','snakemake')))"
    )
    proc = subprocess.run(
        [sys.executable, "-c", code], cwd=REPO_ROOT, capture_output=True, text=True, check=True
    )
    assert proc.stdout.strip() == "[]", proc.stdout + proc.stderr


def _imported_modules(path: Path) -> list[tuple[int, str]]:
    """``(line, top-level module)`` of every absolute import in a Python file."""
    found = []
    for node in ast.walk(ast.parse(path.read_text(), filename=str(path))):
        if isinstance(node, ast.Import):
            found += [(node.lineno, alias.name.split(".")[0]) for alias in node.names]
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            found.append((node.lineno, node.module.split(".")[0]))
    return found


def test_no_analysis_file_imports_run_control():
    files = sorted(ANALYSIS_DIR.rglob("*.py"))
    assert ANALYSIS_DIR / "core" / "settings.py" in files
    offending = [
        f"{path.relative_to(ANALYSIS_DIR)}:{line} imports {module}"
        for path in files
        for line, module in _imported_modules(path)
        if module in FORBIDDEN_IMPORTS
    ]
    assert offending == []


def test_import_scan_sees_nested_imports(tmp_path):
    """The static check also finds imports inside functions (and ignores relative ones)."""
    probe = tmp_path / "probe.py"
    probe.write_text(
        "from . import rundir\n"
        "def f():\n    import subprocess\n    from simulation.config import x\n"
    )
    assert _imported_modules(probe) == [(3, "subprocess"), (4, "simulation")]
