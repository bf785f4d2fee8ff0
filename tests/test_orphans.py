"""A killed runner leaves no LAMMPS behind, and a run directory has one writer at a time.

Real runs: the runner (a Python process running ``simulation.runs.shear``) is killed with
SIGKILL while LAMMPS runs; the LAMMPS process it started must be gone within seconds (it is
started as the binary itself, with a parent-death signal), and a second writer must refuse a
directory whose recorded writer is alive.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from conftest import TINY_CONFIG

from simulation import config, runs
from simulation.lammps_runner import WRITER_FILE, RunBusy

pytestmark = pytest.mark.slow

RUNNER = """
import sys
from simulation import config, runs
cfg = config.load_config(sys.argv[1])
runs.shear(cfg, sys.argv[2], sys.argv[3], v_wall=1.0, strain=200.0, max_time=1000.0,
           protocol="steady")
"""


def _alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().split()[2]
    except OSError:
        return False
    return state != "Z"  # a zombie has exited (its reaper has not yet looked)


def _processes_in(run_dir: Path) -> list[int]:
    """Live processes whose command line names ``run_dir`` (LAMMPS runs with its input there)."""
    needle = str(run_dir).encode()
    found = []
    for proc in Path("/proc").iterdir():
        if proc.name.isdigit() and int(proc.name) != os.getpid():
            try:
                if needle in (proc / "cmdline").read_bytes() and _alive(int(proc.name)):
                    found.append(int(proc.name))
            except OSError:
                continue
    return found


def _wait_for(predicate, timeout: float) -> bool:
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if predicate():
            return True
        time.sleep(0.1)
    return predicate()


def test_killing_the_runner_kills_lammps(prepared_packing, tmp_path):
    run_dir = tmp_path / "run"
    runner = subprocess.Popen(
        [sys.executable, "-c", RUNNER, str(TINY_CONFIG), str(prepared_packing), str(run_dir)]
    )
    try:
        assert _wait_for(lambda: (run_dir / WRITER_FILE).exists(), 60), "LAMMPS never started"
        pid = int((run_dir / WRITER_FILE).read_text())
        assert _alive(pid)
        assert b"lmp" in Path(f"/proc/{pid}/cmdline").read_bytes()
        # the binary itself is the runner's child: no launcher process between them (the
        # wheel's launcher is a Python script, whose process image is the interpreter)
        assert "python" not in os.path.basename(os.readlink(f"/proc/{pid}/exe"))
        assert int(Path(f"/proc/{pid}/stat").read_text().split()[3]) == runner.pid
        os.kill(runner.pid, signal.SIGKILL)
        runner.wait(timeout=10)
        assert _wait_for(lambda: not _alive(pid), 10), f"LAMMPS {pid} outlived its runner"
        # and no process of any kind is left running in the run directory
        assert _wait_for(lambda: not _processes_in(run_dir), 10), _processes_in(run_dir)
    finally:
        if runner.poll() is None:
            runner.kill()
    # the dead writer's record does not block a rerun, which resumes or restarts the run
    cfg = config.load_config(TINY_CONFIG)
    meta = runs.shear(cfg, prepared_packing, run_dir, 1.0, 0.3, 2.0, protocol="steady")
    assert meta["n_steps"] > 0 and not (run_dir / WRITER_FILE).exists()


def test_a_second_writer_refuses_while_the_first_lives(prepared_packing, tmp_path):
    run_dir = tmp_path / "busy"
    run_dir.mkdir()
    # a live process whose command line names lmp stands for a running LAMMPS
    fake = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(60)", "lmp"])
    try:
        (run_dir / WRITER_FILE).write_text(f"{fake.pid}\n")
        cfg = config.load_config(TINY_CONFIG)
        with pytest.raises(RunBusy, match=f"LAMMPS process {fake.pid} is still writing here"):
            runs.shear(cfg, prepared_packing, run_dir, 1.0, 0.3, 2.0, protocol="steady")
    finally:
        fake.kill()
        fake.wait()
