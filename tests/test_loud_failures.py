"""Command-line tools and readers fail loudly: one line naming the file or key, exit 1."""

from __future__ import annotations

import gzip
import subprocess
import sys

import pytest

from analysis.core import rundir
from analysis.dumps import dumpformat, readers


def run_module(module: str, *args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", module, *args], capture_output=True, text=True, timeout=120
    )


@pytest.mark.slow  # seconds of work, not LAMMPS (the fast tier stays an inner loop)
def test_cost_names_the_bad_file(tmp_path):
    bad = tmp_path / "list.yaml"
    bad.write_text("- 1\n- 2\n")
    proc = run_module("simulation.cost", str(bad))
    assert proc.returncode == 1
    assert (
        proc.stderr.strip()
        == f"simulation.cost: {bad}: a config file must be a mapping of keys, got a list"
    )
    missing = run_module("simulation.cost", str(tmp_path / "none.yaml"))
    assert missing.returncode == 1 and "no such config file" in missing.stderr
    assert "Traceback" not in proc.stderr + missing.stderr


@pytest.mark.slow  # seconds of work, not LAMMPS (the fast tier stays an inner loop)
def test_reproduce_refuses_missing_and_empty_results(tmp_path):
    proc = run_module("simulation.reproduce", str(tmp_path / "none"))
    assert proc.returncode == 1 and "no such results directory" in proc.stderr
    (tmp_path / "empty" / "tables").mkdir(parents=True)
    proc = run_module("simulation.reproduce", str(tmp_path / "empty"))
    assert proc.returncode == 1 and "no tables" in proc.stderr
    assert proc.stdout == ""


@pytest.mark.parametrize(
    ("text", "what"), [("{not json", "not valid JSON"), ("[]", "holds a list")]
)
def test_corrupt_meta_names_its_file(tmp_path, text, what):
    (tmp_path / rundir.META).write_text(text)
    with pytest.raises(rundir.CorruptRun, match=f"{tmp_path / rundir.META}: {what}.*--forcerun"):
        rundir.read_meta(tmp_path)


def test_dump_truncated_in_its_first_frame_says_so(tmp_path):
    path = tmp_path / "atoms.dump.gz"
    with gzip.open(path, "wt") as fh:
        fh.write("ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n5\n")
    with pytest.raises(dumpformat.DumpError, match=f"{path}: (at the first frame|timestep 0)"):
        list(readers.iter_atom_frames(path))
