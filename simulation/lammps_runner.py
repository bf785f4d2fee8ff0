"""Run a LAMMPS template with ``-var`` values and report its errors.

The runner never edits templates; it passes every variable on the command
line, runs in the run directory, keeps LAMMPS's log, and turns a failed run
into a :class:`LammpsError` carrying LAMMPS's own ``ERROR`` line.  While LAMMPS runs, its
screen output is copied to ``lammps.stdout`` and read for progress (step, percent done, ETA;
:mod:`simulation.progress`), logged on the ``simulation.lammps_runner`` logger, which the
rule scripts send to the rule log and the console.

LAMMPS reads its input file line by line while it runs, so a template edited
during a long run would be read half old, half new.  The runner therefore
runs a copy: the template and the templates it includes are copied into the
run directory's ``inputs/`` first, which also keeps with every run the exact
input it ran.
"""

from __future__ import annotations

import importlib
import logging
import os
import re
import shlex
import shutil
import subprocess
import sys
from pathlib import Path

from analysis.core.rundir import atomic_write

from .progress import DEFAULT_INTERVAL, ProgressReporter

log = logging.getLogger(__name__)

_VAR_RE = re.compile(r"^\s*variable\s+(\S+)\s+index\s", re.MULTILINE)
_VERSION_RE = re.compile(r"^LAMMPS \((.+?)\)", re.MULTILINE)
# an include of its own line, or one a template runs conditionally (`if ... then "include ..."`)
_INCLUDE_RE = re.compile(r'^[\s"]*include\s+\$\{template_dir\}/([^\s"]+)', re.MULTILINE)
# a variable in an included file's name (contact_law_${contact_law}.lmp)
_VARIABLE_RE = re.compile(r"\$\{(\w+)\}")


class LammpsError(RuntimeError):
    """A LAMMPS run failed; ``str()`` holds LAMMPS's error line and the log path."""


class RunBusy(RuntimeError):
    """Another LAMMPS process is still writing into the run directory."""


#: File of a run directory holding the pid of the LAMMPS process writing into it.
WRITER_FILE = "writer.pid"


def _wheel_binary(executable: str) -> tuple[str, dict] | None:
    """The LAMMPS binary behind the PyPI wheel's ``lmp`` launcher, and the environment the
    launcher would give it (the bundled MPI library path), or None for any other executable.

    The launcher is a Python process that runs the binary as its child: killing the runner
    and the launcher left the binary running, parented to init.  Started directly, the
    binary is the runner's child and dies with it (:func:`_die_with_parent`)."""
    path = shutil.which(executable)
    if path is None:
        return None
    try:
        head = Path(path).read_text(errors="replace")[:400]
    except (OSError, UnicodeDecodeError):
        return None
    if "from lammps.executable import lmp" not in head:
        return None
    saved = dict(os.environ)
    try:  # the module sets LD_LIBRARY_PATH (and plugin paths) in os.environ on import
        import lammps.executable as wheel

        # imported before (a second run in this process): run it again, or it sets nothing
        # and the binary would start without its MPI library
        wheel = importlib.reload(wheel) if os.environ == saved else wheel
        env = {k: v for k, v in os.environ.items() if saved.get(k) != v}
    finally:
        os.environ.clear()
        os.environ.update(saved)
    binary = Path(wheel.ROOT_DIR) / "lmp"
    return (str(binary), env) if binary.is_file() else None


def _die_with_parent() -> None:
    """In the child before exec: get SIGKILL when the runner dies, however it dies (Linux)."""
    try:
        import ctypes
        import signal

        ctypes.CDLL("libc.so.6", use_errno=True).prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG
    except (OSError, AttributeError):
        pass


def _alive_writer(run_dir: Path) -> int | None:
    """The pid recorded in ``run_dir/writer.pid`` if it is a live LAMMPS process, else None."""
    try:
        pid = int((run_dir / WRITER_FILE).read_text().split()[0])
        cmdline = Path(f"/proc/{pid}/cmdline").read_bytes()
    except (OSError, ValueError, IndexError):
        return None
    return pid if b"lmp" in cmdline else None


def included_templates(template: str | Path, choices: dict | None = None) -> list[Path]:
    """Files included as ``include ${template_dir}/<file>``, nested includes too.

    ``template_dir`` is one directory for the whole input, so every name resolves in
    ``template``'s directory.  A name with a variable in it (``contact_law_${contact_law}.lmp``)
    is the file that ``choices`` (variable name to value) names; without a value in
    ``choices`` it stands for every file it can name (``contact_law_*.lmp``, in name order),
    which is what a run stages and what its digest covers: a run's ``inputs/`` hold every
    alternative a variable can choose.  Depth first, in the order LAMMPS reaches them; a file
    included twice is listed once.

    Raises
    ------
    FileNotFoundError
        If a variable file name matches no file.
    """
    template = Path(template)
    choices = choices or {}
    found: list[Path] = []

    def resolve(path: Path, name: str) -> list[Path]:
        name = _VARIABLE_RE.sub(
            lambda m: str(choices[m.group(1)]) if m.group(1) in choices else m.group(0), name
        )
        if "${" not in name:
            return [template.parent / name]
        candidates = sorted(template.parent.glob(_VARIABLE_RE.sub("*", name)))
        if not candidates:
            raise FileNotFoundError(f"{path}: no file matches include {name}")
        return candidates

    def visit(path: Path) -> None:
        for name in _INCLUDE_RE.findall(path.read_text()):
            for included in resolve(path, name):
                if included not in found:
                    found.append(included)
                    visit(included)

    visit(template)
    return found


def stage_inputs(template: str | Path, run_dir: str | Path) -> Path:
    """Copy ``template`` and every file it includes into ``run_dir/inputs``; return the copy."""
    template = Path(template)
    dest = Path(run_dir) / "inputs"
    for src in [template, *included_templates(template)]:
        # keep the path under template_dir, which the include line names
        target = dest / src.relative_to(template.parent)
        target.parent.mkdir(parents=True, exist_ok=True)
        with open(src, "rb") as fin, atomic_write(target, "wb") as fout:
            shutil.copyfileobj(fin, fout)
    return dest / template.name


def template_variables(template: str | Path, choices: dict | None = None) -> list[str]:
    """Names of the ``index`` variables a template declares (its inputs).

    The files it includes as ``include ${template_dir}/<file>`` (nested includes too,
    :func:`included_templates`, with ``choices`` resolving variable file names) contribute
    their variables too.
    """
    names = _VAR_RE.findall(Path(template).read_text())
    for included in included_templates(template, choices):
        names += [n for n in _VAR_RE.findall(included.read_text()) if n not in names]
    return names


def format_value(value) -> str:
    """A ``-var`` value: floats with 17 significant digits, the rest as ``str``."""
    if isinstance(value, bool):
        return str(int(value))
    if isinstance(value, float):
        return repr(value)
    return str(value)


def resolve_executable(name: str) -> str:
    """Find ``name`` on PATH, else next to the running Python (an unactivated venv)."""
    found = shutil.which(name)
    if found:
        return found
    beside = Path(sys.executable).parent / name
    if beside.exists():
        return str(beside)
    raise FileNotFoundError(
        f"lammps.executable/launcher: {name!r} is neither on PATH nor in {beside.parent}"
    )


def launcher_prefix(launcher: str, ranks: int) -> str:
    """The MPI launcher command for ``ranks`` ranks (``lammps.launcher`` with ``{ranks}`` filled).

    The rules hand the same string to Snakemake as the ``mpi`` resource, so the scheduler
    reserves exactly what the runner starts.
    """
    if "{ranks}" not in launcher:
        raise ValueError("lammps.launcher must contain {ranks} for a run with ranks > 1")
    return launcher.format(ranks=ranks)


def _resolve_first(command: str) -> list[str]:
    """``command`` split into arguments, its program resolved with :func:`resolve_executable`."""
    parts = shlex.split(command)
    return [resolve_executable(parts[0]), *parts[1:]] if parts else []


def build_command(
    template: str | Path,
    variables: dict,
    executable: str = "lmp",
    launcher: str = "",
    ranks: int = 1,
    log_file: str = "log.lammps",
) -> list[str]:
    """The argument list of a LAMMPS run.

    Parameters
    ----------
    template : path
        LAMMPS input script.
    variables : dict
        ``-var`` name/value pairs; every name must be declared by the template.
    executable : str
        LAMMPS binary.
    launcher : str
        MPI launcher prefix with ``{ranks}``, used when ``ranks > 1``.
    ranks : int
        Number of MPI ranks.
    log_file : str
        Log file name (relative to the run directory).
    """
    declared = set(template_variables(template))
    unknown = sorted(set(variables) - declared)
    if unknown:
        raise ValueError(f"{template}: variables {unknown} are not declared in the template")
    cmd = []
    if ranks > 1:
        # the launcher's program is found like the executable
        # (mpirun beside an unactivated venv's python)
        cmd += _resolve_first(launcher_prefix(launcher, ranks))
    cmd += _resolve_first(executable)
    cmd += ["-in", str(Path(template).resolve()), "-log", log_file, "-nocite"]
    # progress is read from the screen: echo the substituted input lines there too (each
    # `run N` says how far a run goes) and write each line at once, not per 4 kB buffer
    cmd += ["-echo", "both", "-nonbuf"]
    for name, value in variables.items():
        cmd += ["-var", name, format_value(value)]
    return cmd


def run_lammps(
    template: str | Path,
    variables: dict,
    run_dir: str | Path,
    executable: str = "lmp",
    launcher: str = "",
    ranks: int = 1,
    log_file: str = "log.lammps",
    progress_interval: float = DEFAULT_INTERVAL,
) -> str:
    """Run LAMMPS in ``run_dir`` and return its version string.

    Runs a copy of the template (:func:`stage_inputs`).  Screen output goes to
    ``run_dir/lammps.stdout``; the log to ``log_file``.  Progress (step, percent of the
    current run, ETA) is logged every ``progress_interval`` seconds of wall time and at the
    end of each run (:class:`simulation.progress.ProgressReporter`).

    Raises
    ------
    LammpsError
        If LAMMPS exits non-zero or its output contains an ``ERROR`` line; the
        message quotes that line.
    """
    run_dir = Path(run_dir)
    run_dir.mkdir(parents=True, exist_ok=True)
    writer = _alive_writer(run_dir)
    if writer is not None:
        raise RunBusy(
            f"{run_dir}: LAMMPS process {writer} is still writing here ({WRITER_FILE}); "
            "wait for it or kill it before rerunning"
        )
    staged = stage_inputs(template, run_dir)
    if "template_dir" in template_variables(staged):
        # includes resolve to the staged copies, never to the live templates
        variables = {**variables, "template_dir": str(staged.parent.resolve())}
    cmd = build_command(staged, variables, executable, launcher, ranks, log_file)
    # Drop a PMI connection inherited from an enclosing launcher (e.g. the `srun -n1` step the SLURM
    # plugin runs each job in): its file descriptor is not passed on, so a serial lmp would fail in
    # MPI_Init ("PMIU_write error; fd=..."); without it lmp starts as an MPI singleton, and a
    # launcher given in lammps.launcher sets up its own.
    env = {k: v for k, v in os.environ.items() if not k.startswith(("PMI_", "PMIX_"))}
    # one OpenMP thread per MPI rank unless the user asked for more; for an MPI run the rule's
    # threads (which Snakemake exports as OMP_NUM_THREADS) are the ranks' cores, not extra threads
    if ranks > 1:
        env["OMP_NUM_THREADS"] = "1"
    else:
        env.setdefault("OMP_NUM_THREADS", "1")
    wheel = _wheel_binary(executable)
    if wheel is not None:  # the binary itself, not the Python launcher in front of it
        binary, extra = wheel
        # build_command resolved the executable to its path on PATH: replace that
        launchers = {executable, resolve_executable(executable)}
        cmd = [binary if arg in launchers else arg for arg in cmd]
        env.update(extra)  # LD_LIBRARY_PATH as the launcher sets it (its old value included)
    stdout_path = run_dir / "lammps.stdout"
    reporter = ProgressReporter(_label(run_dir), log.info, progress_interval)
    returncode = _run_watched(cmd, run_dir, env, stdout_path, reporter)
    text = stdout_path.read_text(errors="replace")
    log_path = run_dir / log_file
    log_text = log_path.read_text(errors="replace") if log_path.exists() else ""
    errors = [
        ln.strip()
        for ln in (text + "\n" + log_text).splitlines()
        if ln.lstrip().startswith("ERROR")
    ]
    if returncode != 0 or errors:
        first = errors[0] if errors else f"exit code {returncode}, no ERROR line"
        raise LammpsError(
            f"LAMMPS failed in {run_dir} running {Path(template).name}: {first} (log: {log_path})"
        )
    match = _VERSION_RE.search(log_text) or _VERSION_RE.search(text)
    return match.group(1) if match else "unknown"


def _label(run_dir: Path) -> str:
    """``run_dir`` as progress messages name it: relative to the working directory if inside."""
    try:
        return str(run_dir.resolve().relative_to(Path.cwd().resolve()))
    except ValueError:
        return str(run_dir)


def _run_watched(
    cmd: list[str], run_dir: Path, env: dict, stdout_path: Path, reporter: ProgressReporter
) -> int:
    """Run ``cmd``, copying its output line by line to ``stdout_path`` and ``reporter``.

    Returns the exit code.  If reading is interrupted, LAMMPS is killed rather than left
    running without a reader.
    """
    with (
        open(stdout_path, "w", buffering=1) as out,
        subprocess.Popen(
            cmd,
            cwd=run_dir,
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            env=env,
            text=True,
            errors="replace",
            preexec_fn=_die_with_parent if sys.platform == "linux" else None,
        ) as proc,
    ):
        with atomic_write(run_dir / WRITER_FILE) as fh:
            fh.write(f"{proc.pid}\n")
        try:
            for line in proc.stdout:
                out.write(line)
                reporter.feed(line)
        except BaseException:
            proc.kill()
            raise
        finally:
            proc.wait()
            (run_dir / WRITER_FILE).unlink(missing_ok=True)
    return proc.returncode


def read_summary(path: str | Path) -> dict:
    """Parse a template's ``key value`` summary file into floats (ints where integral)."""
    values = {}
    for line in Path(path).read_text().splitlines():
        if not line.strip():
            continue
        key, value = line.split(None, 1)
        num = float(value)
        values[key] = (
            int(num) if num.is_integer() and "." not in value and "e" not in value else num
        )
    return values
