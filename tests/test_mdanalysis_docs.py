"""docs/visualisation.md against real dumps: its column tables, atom types and recipes.

The column mapping the page documents is the one read here: its tables must list the
columns of a real run's dumps in order, its MDAnalysis recipe must run on that run and
give the numbers of :mod:`analysis.dumps.readers`, and its OVITO recipe must map the contact
columns as they are.
"""

from __future__ import annotations

import ast
import gzip
import re

import numpy as np
import pytest
from conftest import REPO_ROOT

from analysis.core import rundir
from analysis.dumps import dumpformat, readers

DOC = REPO_ROOT / "docs" / "visualisation.md"


def doc_text() -> str:
    return DOC.read_text(encoding="utf-8")


def doc_table(heading: str) -> list[list[str]]:
    """Body rows (cells, stripped) of the first table after the heading containing
    ``heading``."""
    lines = doc_text().splitlines()
    start = next(k for k, line in enumerate(lines) if line.startswith("#") and heading in line)
    rows, seen = [], False
    for line in lines[start + 1 :]:
        if line.startswith("#"):
            break
        if line.startswith("|"):
            seen = True
            rows.append([c.strip() for c in line.strip().strip("|").split("|")])
        elif seen:
            break
    return rows[2:]  # without the header and the |---| line


def python_blocks(containing: str) -> list[str]:
    return [b for b in re.findall(r"```python\n(.*?)```", doc_text(), re.S) if containing in b]


def dump_header(path, item: str) -> list[str]:
    with gzip.open(path, "rt") as fh:
        for line in fh:
            if line.startswith(f"ITEM: {item}"):
                return line.split()[2:]
    raise AssertionError(f"no 'ITEM: {item}' line in {path}")


def names(rows) -> list[str]:
    return [r[0].strip("`") for r in rows]


def test_the_atom_columns_are_those_of_the_dump_in_order(sheared_run):
    meta = rundir.read_meta(sheared_run)
    header = dump_header(sheared_run / meta["files"]["atoms"], "ATOMS")
    assert names(doc_table("`atoms.dump.gz`")) == header
    assert set(dumpformat.ATOM_COLUMNS) <= set(header)


def test_the_contact_columns_are_those_of_the_dump_in_order(sheared_run):
    meta = rundir.read_meta(sheared_run)
    assert names(doc_table("`contacts.dump.gz`")) == list(dumpformat.CONTACT_COLUMNS)
    assert dump_header(sheared_run / meta["files"]["contacts"], "ENTRIES") == list(
        dumpformat.CONTACT_COLUMNS
    )


def test_the_atom_types_are_flow_bottom_and_top_in_every_frame(sheared_run):
    # the rows of the type table: | <type> | <disks> |
    documented = {
        int(m.group(1)): m.group(2) for m in re.finditer(r"^\| (\d) \| (.+?) \|$", doc_text(), re.M)
    }
    assert set(documented) == {dumpformat.TYPE_FLOW, dumpformat.TYPE_BOTTOM, dumpformat.TYPE_TOP}
    assert documented[dumpformat.TYPE_FLOW].startswith("flow")
    assert documented[dumpformat.TYPE_BOTTOM].startswith("bottom wall")
    assert documented[dumpformat.TYPE_TOP].startswith("top wall")
    first_types = None
    for af, _ in readers.iter_run_frames(sheared_run):
        first_types = af.type if first_types is None else first_types
        np.testing.assert_array_equal(af.type, first_types)  # types never change
        mean_y = {t: af.y[af.type == t].mean() for t in documented}
        bottom, flow, top = dumpformat.TYPE_BOTTOM, dumpformat.TYPE_FLOW, dumpformat.TYPE_TOP
        assert mean_y[bottom] < mean_y[flow] < mean_y[top]
        assert np.all(af.vx[af.type == dumpformat.TYPE_BOTTOM] == 0)
        if af.timestep > 0:  # step 0 is written before the drive starts (the start state)
            top = af.type == dumpformat.TYPE_TOP
            assert np.allclose(af.vx[top], rundir.read_meta(sheared_run)["v_wall"])


def test_the_documented_force_convention_holds(sheared_run):
    """fn > 0 pushes id1 away from id2, (fnx, fny) is that force on id1, ft = |(ftx, fty)|."""
    meta = rundir.read_meta(sheared_run)
    L_x = float(meta["L_x"])
    n_checked = 0
    for af, cf in readers.iter_run_frames(sheared_run):
        i, j = readers.contact_atom_index(af, cf)
        dx = af.x[i] - af.x[j]
        dx -= L_x * np.round(dx / L_x)
        dy = af.y[i] - af.y[j]
        dist = np.hypot(dx, dy)
        np.testing.assert_allclose(dist, cf.dist, rtol=1e-9)
        n = np.column_stack([dx, dy]) / dist[:, None]  # from id2 towards id1
        np.testing.assert_allclose(cf.fnx * n[:, 0] + cf.fny * n[:, 1], cf.fn, atol=1e-8)
        np.testing.assert_allclose(np.hypot(cf.ftx, cf.fty), cf.ft, atol=1e-8)
        # the tangential force is perpendicular to the normal
        np.testing.assert_allclose(cf.ftx * n[:, 0] + cf.fty * n[:, 1], 0.0, atol=1e-8)
        n_checked += int(np.sum(cf.fn > 0))
    assert n_checked > 0


def _run_mdanalysis_recipe(run_dir) -> dict:
    (code,) = python_blocks("import MDAnalysis")
    code, n = re.subn(r"^run = .*$", f"run = Path({str(run_dir)!r})", code, flags=re.M)
    assert n == 1, "the recipe names its run directory in one `run = ...` line"
    namespace: dict = {}
    exec(compile(code, str(DOC), "exec"), namespace)
    return namespace


def test_the_mdanalysis_recipe_reads_what_the_readers_read(sheared_run):
    pytest.importorskip("MDAnalysis")
    ns = _run_mdanalysis_recipe(sheared_run)
    meta = rundir.read_meta(sheared_run)
    ours = list(readers.iter_run_frames(sheared_run))
    assert len(ns["frames"]) == len(ours) == meta["n_frames"]
    for frame, (af, _) in zip(ns["frames"], ours):
        flow = af.type == dumpformat.TYPE_FLOW
        assert frame["time"] == pytest.approx(af.timestep * meta["dt"], rel=1e-12)
        for column in ("x", "y", "radius", "omegaz"):
            got = frame[column]
            assert got.dtype == np.float64
            np.testing.assert_array_equal(got, getattr(af, column)[flow])
    # every ts.data column the atoms table names is one the recipe asks MDAnalysis for
    rows = doc_table("`atoms.dump.gz`")
    in_table = {m for r in rows for m in re.findall(r'ts\.data\["(\w+)"\]', r[-1])}
    (code,) = python_blocks("import MDAnalysis")
    asked = ast.literal_eval(re.search(r"additional_columns=(\[.*?\])", code).group(1))
    assert in_table and in_table <= set(asked)


def test_the_ovito_recipe_maps_the_contact_columns_as_they_are():
    (code,) = python_blocks("from ovito")
    columns = ast.literal_eval(re.search(r"columns=(\[.*?\])", code, re.S).group(1))
    assert len(columns) == len(dumpformat.CONTACT_COLUMNS)
    mapping = dict(zip(dumpformat.CONTACT_COLUMNS, columns))
    assert mapping["id1"] == "Particle Identifiers.1"
    assert mapping["id2"] == "Particle Identifiers.2"
    assert columns[2:] == list(dumpformat.CONTACT_COLUMNS[2:])
