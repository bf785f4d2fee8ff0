"""The layers of the analysis package hold: import-linter's contracts (pyproject.toml) are kept,
and every module of the package is in one layer, so that none escapes them."""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest
from conftest import REPO_ROOT

CONFIG = tomllib.loads((REPO_ROOT / "pyproject.toml").read_text())["tool"]["importlinter"]


def _layers() -> list[list[str]]:
    (contract,) = [c for c in CONFIG["contracts"] if c["type"] == "layers"]
    return [re.split(r"\s*[:|]\s*", layer.strip()) for layer in contract["layers"]]


def test_the_import_contracts_are_kept():
    lint = shutil.which("lint-imports") or str(Path(sys.executable).parent / "lint-imports")
    if not Path(lint).exists():
        pytest.skip("import-linter is not installed (pip install -e '.[test]')")
    proc = subprocess.run([lint], cwd=REPO_ROOT, capture_output=True, text=True)
    assert proc.returncode == 0, proc.stdout[-4000:] + proc.stderr[-2000:]
    assert f"Contracts: {len(CONFIG['contracts'])} kept, 0 broken." in proc.stdout


def test_every_analysis_module_is_in_one_layer():
    package = REPO_ROOT / "analysis"
    modules = {f"analysis.{p.stem}" for p in package.glob("*.py") if p.name != "__init__.py"} | {
        f"analysis.{p.parent.name}" for p in package.glob("*/__init__.py")
    }
    placed = [m for layer in _layers() for m in layer]
    assert len(placed) == len(set(placed)), "a module is in two layers"
    assert modules == set(placed)
