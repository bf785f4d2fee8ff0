"""Progress of a running LAMMPS job from its screen output: step, percent done, ETA.

LAMMPS prints, with ``-echo screen`` (or ``both``), every input line after variable
substitution, so each ``run N`` (or ``run N upto``) says how far the next run goes; its thermo
rows (a header starting with ``Step``, then one row per ``thermo`` interval) say where it is;
``Loop time of ...`` ends it.  :class:`ProgressReporter` reads these lines one by one and
hands a progress message to a callback at most every ``interval`` seconds of wall time, and
one when a run ends, so a user watching a long run (its rule log, or the console) sees it
move without any edit of the templates.
"""

from __future__ import annotations

import re
import time
from collections.abc import Callable

#: Seconds of wall time between two progress messages of a run: the schema's default of
#: ``lammps.progress_interval`` (``tests/test_progress.py`` checks that they agree).
DEFAULT_INTERVAL = 30.0

_RUN_RE = re.compile(r"^\s*run\s+(\d+)(\s+upto)?\b")
#: The line that ends a LAMMPS run: loop seconds, ranks, steps, atoms (also read by
#: ``simulation.cost`` and the benchmarks).
LOOP_RE = re.compile(
    r"^Loop time of (\S+) on (\d+) procs for (\d+) steps with (\d+) atoms", re.MULTILINE
)


def format_duration(seconds: float) -> str:
    """``seconds`` as ``1 h 05 min``, ``3 min 20 s``, ``42 s`` or ``0.4 s``."""
    if seconds < 10:
        return f"{max(0.0, seconds):.1f} s"
    s = int(round(seconds))
    if s >= 3600:
        return f"{s // 3600} h {s % 3600 // 60:02d} min"
    if s >= 60:
        return f"{s // 60} min {s % 60:02d} s"
    return f"{s} s"


class ProgressReporter:
    """Turn LAMMPS screen lines into progress messages.

    Parameters
    ----------
    label : str
        Names the run in every message (e.g. its directory).
    emit : callable
        Receives each message (e.g. a logger's ``info``).
    interval : float
        Least wall time between two progress messages of a run [s]; 0 reports every
        thermo row.  The end of every run of non-zero length is always reported.
    clock : callable
        Monotonic time source [s] (for tests).
    """

    def __init__(
        self,
        label: str,
        emit: Callable[[str], None],
        interval: float = DEFAULT_INTERVAL,
        clock: Callable[[], float] = time.monotonic,
    ):
        self.label = label
        self.emit = emit
        self.interval = float(interval)
        self.clock = clock
        self._pending: tuple[int, bool] | None = None  # (N, upto) of the next run command
        self._columns: list[str] | None = None  # thermo header of the current run
        self._target: int | None = None  # last step of the current run
        self._start: tuple[int, float] | None = None  # (step, time) of its first thermo row
        self._base = 0  # step counted as 0 % (0 for `run N upto`, else the run's first step)
        self._last_report = 0.0
        self.runs = 0  # runs of non-zero length seen so far

    def feed(self, line: str) -> None:
        """Read one line of LAMMPS screen output."""
        if match := _RUN_RE.match(line):
            self._pending = (int(match.group(1)), bool(match.group(2)))
            self._columns = None
            return
        words = line.split()
        if words[:1] == ["Step"]:
            self._columns = words
            return
        if match := LOOP_RE.match(line):
            self._end(float(match.group(1)), int(match.group(3)))
            return
        if self._columns and len(words) == len(self._columns) and words[0].isdigit():
            self._row(int(words[0]))

    def _row(self, step: int) -> None:
        now = self.clock()
        if self._start is None:
            n, upto = self._pending or (0, True)
            self._pending = None
            self._target = n if upto else step + n
            self._base = 0 if upto else step
            self._start = (step, now)
            self._last_report = now
            if self._target > step:
                self.runs += 1
            return
        if self._target is None or self._target <= self._start[0]:
            return
        if now - self._last_report >= self.interval and step < self._target:
            self._last_report = now
            self.emit(self.message(step, now))

    def message(self, step: int, now: float) -> str:
        """The progress line at ``step`` (``now`` on :attr:`clock`)."""
        first_step, t0 = self._start
        done = (step - first_step) / (now - t0) if now > t0 else 0.0
        eta = format_duration((self._target - step) / done) if done > 0 else "unknown"
        return (
            f"{self.label} [run {self.runs}]: step {step} of {self._target} "
            f"({100.0 * (step - self._base) / (self._target - self._base):.0f} %), "
            f"{done:.3g} steps/s, ETA {eta}"
        )

    def _end(self, seconds: float, steps: int) -> None:
        if steps > 0:
            self.emit(
                f"{self.label} [run {self.runs}]: done, {steps} steps in "
                f"{format_duration(seconds)} ({steps / seconds if seconds else 0:.3g} steps/s)"
            )
        self._columns = self._target = self._start = None
