"""Progress of LAMMPS runs: step, percent and ETA in the rule log and on the console."""

from __future__ import annotations

import re

import pytest
import yaml
from conftest import TINY_CONFIG, run_snakemake

from simulation.config import section_defaults
from simulation.progress import DEFAULT_INTERVAL, ProgressReporter, format_duration

#: A progress line as simulation.progress writes it.
PROGRESS_RE = re.compile(r"\[run \d+\]: step (\d+) of (\d+) \((\d+) %\), \S+ steps/s, ETA \S+")


class FakeClock:
    """A clock that advances by ``tick`` seconds at each call."""

    def __init__(self, tick: float):
        self.now, self.tick = 0.0, tick

    def __call__(self) -> float:
        self.now += self.tick
        return self.now


def _screen(run_line: str, steps: range) -> list[str]:
    """LAMMPS screen lines of one run: the echoed run command, thermo header and rows, end."""
    rows = [f"  {s}   {s * 1e-4:.4f}   0.5" for s in steps]
    return [
        run_line,
        "Per MPI rank memory allocation (min/avg/max) = 5 | 5 | 5 Mbytes",
        "   Step          Time          KinEng   ",
        *rows,
        f"Loop time of 2.5 on 1 procs for {steps[-1] - steps[0]} steps with 100 atoms",
    ]


def test_reports_percent_and_eta_of_an_upto_run():
    """`run N upto` after a resume: percent of the whole run, ETA from this attempt's rate."""
    messages = []
    rep = ProgressReporter("sweep/v~1", messages.append, interval=0.0, clock=FakeClock(1.0))
    for line in _screen("run            1000 upto", range(400, 1001, 100)):
        rep.feed(line)
    progress = [PROGRESS_RE.search(m) for m in messages[:-1]]
    assert all(progress), messages
    assert [int(m.group(3)) for m in progress] == [50, 60, 70, 80, 90]
    # 100 steps per clock tick of 1 s: at step 500, 500 steps are left
    assert messages[0].endswith("100 steps/s, ETA 5.0 s")
    assert messages[-1].startswith("sweep/v~1 [run 1]: done, 600 steps")


def test_a_plain_run_counts_from_its_first_step_and_run_0_is_silent():
    messages = []
    rep = ProgressReporter("pack", messages.append, interval=0.0, clock=FakeClock(1.0))
    for line in _screen("run            0 post no", range(0, 1)):
        rep.feed(line)
    assert messages == []
    for line in _screen("run            200", range(1000, 1201, 50)):
        rep.feed(line)
    assert [int(PROGRESS_RE.search(m).group(3)) for m in messages[:-1]] == [25, 50, 75]
    assert "[run 1]" in messages[0]


def test_messages_are_spaced_by_the_interval():
    messages = []
    rep = ProgressReporter("x", messages.append, interval=3.0, clock=FakeClock(1.0))
    for line in _screen("run 1000", range(0, 1001, 100)):
        rep.feed(line)
    # rows at t = 1 ... 11 s: reports at t = 4, 7, 10, then the end of the run
    assert len(messages) == 4


def test_default_interval_is_the_schema_default():
    assert section_defaults("lammps")["progress_interval"] == DEFAULT_INTERVAL


def test_format_duration():
    assert format_duration(3.21) == "3.2 s"
    assert format_duration(42) == "42 s"
    assert format_duration(200) == "3 min 20 s"
    assert format_duration(3900) == "1 h 05 min"


@pytest.mark.slow
def test_rule_log_and_console_show_progress(tmp_path):
    """A real Snakemake shear job: its rule log and Snakemake's output carry progress lines."""
    overlay = tmp_path / "progress.yaml"
    overlay.write_text(yaml.safe_dump({"lammps": {"progress_interval": 0}}))
    run = "results/tiny/steady/nu~0.8/v~1/seed~1"
    proc = run_snakemake(
        tmp_path, f"{run}/meta.json", "--cores", "1", "--configfile", str(TINY_CONFIG), str(overlay)
    )
    for name in ("prepare/nu~0.8_seed~1.log", "steady/nu~0.8_v~1_seed~1.log"):
        rule_log = (tmp_path / "results/tiny/logs" / name).read_text()
        assert PROGRESS_RE.search(rule_log), rule_log
        assert re.search(r"\[run \d+\]: done, \d+ steps in", rule_log), rule_log
    shear_log = (tmp_path / "results/tiny/logs/steady/nu~0.8_v~1_seed~1.log").read_text()
    assert f"{run} [run 1]: step" in shear_log
    assert PROGRESS_RE.search(proc.stdout + proc.stderr)
