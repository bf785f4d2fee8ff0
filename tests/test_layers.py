"""The layers of the analysis package hold: import-linter's contracts (pyproject.toml) are kept,
every module of the package lies in a layer's subpackage, so that none escapes them, and no
two modules import each other, directly or through others."""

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


def _layers() -> list[str]:
    (contract,) = [c for c in CONFIG["contracts"] if c["type"] == "layers"]
    return [name for layer in contract["layers"] for name in re.split(r"\s*[:|]\s*", layer.strip())]


def test_the_import_contracts_are_kept():
    lint = shutil.which("lint-imports") or str(Path(sys.executable).parent / "lint-imports")
    if not Path(lint).exists():
        pytest.skip("import-linter is not installed (pip install -e '.[test]')")
    proc = subprocess.run([lint], cwd=REPO_ROOT, capture_output=True, text=True)
    assert proc.returncode == 0, proc.stdout[-4000:] + proc.stderr[-2000:]
    assert f"Contracts: {len(CONFIG['contracts'])} kept, 0 broken." in proc.stdout


def test_every_analysis_module_is_in_a_layer():
    package = REPO_ROOT / "analysis"
    flat = sorted(p.name for p in package.glob("*.py") if p.name != "__init__.py")
    assert flat == [], f"modules outside every layer's subpackage: {flat}"
    subpackages = {f"analysis.{p.parent.name}" for p in package.glob("*/__init__.py")}
    layers = _layers()
    assert len(layers) == len(set(layers)), "a subpackage is in two layers"
    assert subpackages == set(layers)


def test_the_analysis_package_has_no_import_cycle():
    grimp = pytest.importorskip("grimp")  # import-linter's graph
    graph = grimp.build_graph("analysis")
    modules = sorted(m for m in graph.modules if m.startswith("analysis."))
    cycles = []
    for module in modules:
        for imported in graph.find_modules_directly_imported_by(module):
            # a package's __init__ importing its own modules is not a cycle of modules
            if imported.startswith("analysis.") and not module.startswith(imported + "."):
                chain = graph.find_shortest_chain(importer=imported, imported=module)
                if chain:
                    cycles.append(" -> ".join((module, *chain)))
    assert cycles == []
