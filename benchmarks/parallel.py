"""Parallel runs of the shear stage: decomposition, MPI against OpenMP, strong scaling.

Used by ``benchmarks/benchmark.py`` (its ``parallel`` section).  The runs compared with each
other are interleaved (:func:`interleaved`): each round runs every variant once, and a
speedup is the median over the rounds of the serial loop time over the variant's loop time
*of the same round*, so that the slow drifts of a shared host's speed (here the same serial
run takes anywhere from 4.3 to 6.2 s) fall on both sides of a ratio.  LAMMPS's own loop
time and its MPI task timing breakdown are read from the log, so start-up is excluded and
the communication share is LAMMPS's ``Comm`` line.

- :func:`decompositions`: 2 ranks on the 2000-disk packing with LAMMPS's default processor
  grid, with the template's grid and with ``balance`` along y;
- :func:`sizes`: 1 rank, 2 ranks (free and pinned to a core each), 2 OpenMP threads and
  two 1-rank copies side by side for the packing replicated along x (the periodic
  direction) to 4 and 16 times its disks, with the template's grid.  The copies side by
  side measure what the two cores deliver together for independent work, what a 2-way
  split of one run can reach at best;
- :func:`workflow_speedup`: the workflow's own shear stage (``simulation.runs.shear``) on 1
  and 2 ranks (``lammps.ranks``; ``mpirun`` with and without ``-bind-to core`` in
  ``lammps.launcher``), loop and whole-stage speedup;
- :func:`strong_scaling`: time per step on P ranks of a node, from the 2-rank run's
  computation and communication times.
"""

from __future__ import annotations

import os
import re
import shutil
import statistics
import subprocess
import time
from collections.abc import Callable
from pathlib import Path

from analysis.core import rundir
from simulation import config, runs
from simulation.config import REPO_ROOT
from simulation.lammps_runner import resolve_executable
from simulation.progress import LOOP_RE

COMM_RE = re.compile(r"^Comm\s*\|.*\|\s*(\S+)\s*$", re.MULTILINE)
COUNT_RE = r"^{}:\s+(\S+) ave\s+(\S+) max\s+(\S+) min"
GHOST_CUTOFF_RE = re.compile(r"ghost atom cutoff = (\S+)")
#: The processor grid of the shear template (one line, read rather than retyped).
TEMPLATE_GRID = re.search(
    r"^processors\s.*$", (REPO_ROOT / "lammps_inputs" / "in.shear.lmp").read_text(), re.MULTILINE
).group(0)
#: Ways to decompose the wall geometry over 2 ranks: (label, before read_restart, after it).
DECOMPOSITIONS = (
    ("LAMMPS default grid", "", ""),
    (f"`{' '.join(TEMPLATE_GRID.split())}` (the template)", TEMPLATE_GRID, ""),
    ("default grid + `balance 1.0 shift y 20 1.0`", "", "balance 1.0 shift y 20 1.0"),
)
#: mpirun (MPICH's hydra) flags that pin each rank to a core of its own.
BIND = ("-bind-to", "core")
#: The 2-rank mode the strong-scaling estimate starts from (a cluster's srun pins ranks too).
MPI2 = "2 MPI ranks, `-bind-to core`"
#: How a run is parallelised: (label, ranks, extra lmp flags, extra mpirun flags).
MODES = (
    ("1 rank", 1, (), ()),
    ("2 MPI ranks", 2, (), ()),
    (MPI2, 2, (), BIND),
    ("2 OpenMP threads", 1, ("-sf", "omp", "-pk", "omp", "2"), ()),
)
#: The label of two 1-rank copies run at the same time (see :func:`side_by_side`).
SIDE_BY_SIDE = "two 1-rank runs side by side"

BARE_INPUT = """\
# minimal shear input: the workflow's system and contact model, no computes, dumps or thermo
{before}
read_restart   {restart}
{after}
comm_modify    vel yes
group          flow type 1
group          bottom type 2
group          top type 3
group          walls union bottom top
pair_style     gran/hooke {k_n!r} NULL {gamma_n!r} NULL {mu!r} 1
pair_coeff     * *
neighbor       {skin!r} bin
neigh_modify   delay 0 every 1 check yes exclude type 2 2 exclude type 3 3 exclude type 2 3
timestep       {dt!r}
fix            freeze walls freeze
fix            integrate flow nve/sphere disc
fix            twod all enforce2d
fix            drive top move linear {v_wall!r} 0.0 0.0 units box
thermo         {n_steps}
run            {n_steps}
"""


def parse_log(text: str) -> dict:
    """Loop time, size, ``Comm`` share and atom counts of the last run in a LAMMPS log."""
    seconds, procs, steps, atoms = LOOP_RE.findall(text)[-1]
    tail = text[text.rfind("Loop time of") :]
    out = {
        "loop_s": float(seconds),
        "procs": int(procs),
        "steps": int(steps),
        "atoms": int(atoms),
        "comm_pct": float(COMM_RE.findall(tail)[-1]),
        "ghost_cutoff": float(GHOST_CUTOFF_RE.findall(text)[-1]),
    }
    for name in ("Nlocal", "Nghost"):
        ave, mx, mn = re.findall(COUNT_RE.format(name), tail, re.MULTILINE)[-1]
        out[name.lower()] = {"ave": float(ave), "max": float(mx), "min": float(mn)}
    out["atom_steps_per_s"] = out["steps"] * out["atoms"] / out["loop_s"]
    return out


def interleaved(
    repeats: int, variants: dict[str, Callable[[], dict]], keys=("loop_s",)
) -> dict[str, dict]:
    """Run every variant once per round, ``repeats`` rounds; {label: stats}.

    The first variant is the reference.  A variant's stats are those of its run with the
    median loop time, with the medians of ``keys`` (all values in ``<key>_all``) and, for each
    key, ``<key>_speedup``: the median over the rounds of the reference's value over the
    variant's in the same round (``<key>_speedup_all``), and ``<key>_best_speedup``: the
    reference's smallest value over the variant's smallest, the two least disturbed runs.
    The order within a round rotates by one each round, so no variant always runs first or
    last.
    """
    labels = list(variants)
    rounds = []
    for r in range(repeats):
        order = labels[r % len(labels) :] + labels[: r % len(labels)]
        rounds.append({label: variants[label]() for label in order})
    out = {}
    for label in labels:
        results = [rnd[label] for rnd in rounds]
        middle = sorted(results, key=lambda res: res["loop_s"])[len(results) // 2]
        stats = dict(middle)
        for key in keys:
            stats[f"{key}_all"] = [res[key] for res in results]
            stats[key] = statistics.median(stats[f"{key}_all"])
            ratios = [rnd[labels[0]][key] / rnd[label][key] for rnd in rounds]
            stats[f"{key}_speedup_all"] = ratios
            stats[f"{key}_speedup"] = statistics.median(ratios)
            best = min(rnd[labels[0]][key] for rnd in rounds) / min(stats[f"{key}_all"])
            stats[f"{key}_best_speedup"] = best
        stats["atom_steps_per_s"] = stats["steps"] * stats["atoms"] / stats["loop_s"]
        out[label] = stats
    return out


def lmp_command(
    ranks: int, flags: tuple[str, ...], input_file: str, mpi_flags: tuple[str, ...] = ()
) -> list[str]:
    """``lmp`` (under ``mpirun [mpi_flags] -np ranks`` for ranks > 1) on ``input_file``, no
    screen output."""
    cmd = [resolve_executable("lmp"), *flags, "-in", input_file, "-log", "log.lammps"]
    cmd += ["-screen", "none", "-nocite"]
    if ranks > 1:
        cmd = [resolve_executable("mpirun"), *mpi_flags, "-np", str(ranks), *cmd]
    return cmd


def write_bare(
    work: Path, cfg: dict, packing: Path, n_steps: int, before: str = "", after: str = ""
) -> Path:
    """The bare input on ``packing`` (a prepared run directory) in ``work``; its path."""
    contact = config.contact_model(cfg)
    work.mkdir(parents=True, exist_ok=True)
    path = work / "in.bare.lmp"
    path.write_text(
        BARE_INPUT.format(
            before=before,
            after=after,
            restart=(packing / rundir.PACKING_RESTART).resolve(),
            k_n=contact.k_n,
            gamma_n=contact.gamma_n,
            mu=contact.mu,
            skin=cfg["contact"]["skin"],
            dt=contact.dt,
            v_wall=cfg["steady"]["v_wall"],
            n_steps=n_steps,
        )
    )
    return path


#: One thread per rank; the OpenMP runs set their thread count with -pk omp.
ENV = dict(os.environ, OMP_NUM_THREADS="1")


def bare_run(
    work: Path,
    cfg: dict,
    packing: Path,
    n_steps: int,
    ranks: int = 1,
    flags: tuple[str, ...] = (),
    before: str = "",
    after: str = "",
    mpi_flags: tuple[str, ...] = (),
) -> dict:
    """One bare-input run on ``packing`` (a prepared run directory); :func:`parse_log`'s dict."""
    inp = write_bare(work, cfg, packing, n_steps, before, after)
    cmd = lmp_command(ranks, flags, inp.name, mpi_flags)
    subprocess.run(cmd, cwd=work, check=True, env=ENV)
    return parse_log((work / "log.lammps").read_text())


def side_by_side(
    work: Path, cfg: dict, packing: Path, n_steps: int, before: str = "", after: str = ""
) -> dict:
    """Two 1-rank bare runs started together (in ``work/a`` and ``work/b``).

    Returns the first copy's :func:`parse_log` dict with ``loop_s`` the mean loop time of the
    two; a 1-rank loop time over it, doubled, is what the two cores deliver together.
    """
    procs = []
    for name in ("a", "b"):
        inp = write_bare(work / name, cfg, packing, n_steps, before, after)
        cmd = lmp_command(1, (), inp.name)
        procs.append((work / name, subprocess.Popen(cmd, cwd=work / name, env=ENV)))
    codes = [proc.wait() for _, proc in procs]  # both finish before either is judged
    for code, (_, proc) in zip(codes, procs):
        if code != 0:
            raise subprocess.CalledProcessError(code, proc.args)
    logs = [parse_log((run_dir / "log.lammps").read_text()) for run_dir, _ in procs]
    return dict(logs[0], loop_s=statistics.mean(log["loop_s"] for log in logs))


def steps_for(atoms: int, atom_steps: float) -> int:
    """Steps of a run of ``atom_steps`` for ``atoms`` atoms (at least 1000)."""
    return max(1000, int(round(atom_steps / atoms)))


def n_atoms(packing: Path) -> int:
    """Atoms of a prepared packing (flow disks and both walls)."""
    meta = rundir.read_meta(packing)
    return meta["n_flow"] + 2 * meta["n_wall"]


def decompositions(work: Path, cfg: dict, packing: Path, atom_steps: float, repeats: int):
    """Serial and each of :data:`DECOMPOSITIONS` on 2 ranks, interleaved; {label: stats}."""
    n_steps = steps_for(n_atoms(packing), atom_steps)
    variants = {"1 rank": lambda: bare_run(work, cfg, packing, n_steps)}
    for label, before, after in DECOMPOSITIONS:
        variants[label] = lambda b=before, a=after: bare_run(
            work, cfg, packing, n_steps, 2, (), b, a
        )
    out = interleaved(repeats, variants)
    for label, stats in out.items():
        print("decomposition", label, stats["loop_s"], stats["loop_s_speedup"], flush=True)
    return out


def sizes(work: Path, cfg: dict, packing: Path, factors, atom_steps: float, repeats: int):
    """:data:`MODES` and :func:`side_by_side` for the packing replicated ``k`` times along x.

    Returns {k: {label: stats}}, the modes interleaved (:func:`interleaved`).
    """
    out = {}
    for k in factors:
        n_steps = steps_for(k * n_atoms(packing), atom_steps)
        after = f"replicate {k} 1 1"
        variants = {
            label: lambda r=ranks, f=flags, m=mpi: bare_run(
                work, cfg, packing, n_steps, r, f, TEMPLATE_GRID, after, m
            )
            for label, ranks, flags, mpi in MODES
        }
        variants[SIDE_BY_SIDE] = lambda: side_by_side(
            work / "pair", cfg, packing, n_steps, TEMPLATE_GRID, after
        )
        out[k] = interleaved(repeats, variants)
        for label, stats in out[k].items():
            print("size", k, label, stats["loop_s"], stats["loop_s_speedup"], flush=True)
    return out


#: The workflow runs timed: (label, ranks, mpirun flags in ``lammps.launcher``).
WORKFLOW_RUNS = (("1 rank", 1, ()), ("2 ranks", 2, ()), ("2 ranks, `-bind-to core`", 2, BIND))


def workflow_speedup(work: Path, cfg: dict, packing: Path, max_time: float, repeats: int):
    """``simulation.runs.shear`` (the workflow's stage) for :data:`WORKFLOW_RUNS`, interleaved.

    Returns {label: stats}, the stats :func:`parse_log`'s plus ``stage_s``, the whole stage's
    wall time, with their speedups (:func:`interleaved`).
    """
    variants = {}
    for k, (label, ranks, mpi_flags) in enumerate(WORKFLOW_RUNS):
        c = {**cfg, "lammps": dict(cfg["lammps"], ranks=ranks)}
        if ranks > 1:
            mpirun = " ".join([resolve_executable("mpirun"), *mpi_flags])
            c["lammps"]["launcher"] = f"{mpirun} -np {{ranks}}"

        def once(c=c, k=k):
            run_dir = work / f"workflow_{k}"
            shutil.rmtree(run_dir, ignore_errors=True)
            t0 = time.perf_counter()
            runs.shear(c, packing, run_dir, c["steady"]["v_wall"], 1e9, max_time, "bench")
            stage = time.perf_counter() - t0
            return dict(parse_log((run_dir / rundir.LOG).read_text()), stage_s=stage)

        variants[label] = once
    out = interleaved(repeats, variants, keys=("loop_s", "stage_s"))
    for label, stats in out.items():
        print("workflow", label, stats["loop_s"], stats["loop_s_speedup"], flush=True)
    return out


def strong_scaling(mpi2: dict, length: float, ranks=(2, 4, 8, 16, 32, 64, 128)):
    """Estimated speedup on P ranks of a node with x slabs (the template's grid).

    Model: a rank's step costs its share of the computation plus its communication, in the
    proportions of the 2-rank run (its ``comm_pct``).  The computation falls as 2/P from
    its 2-rank value, which already carries what two busy cores lose against one (shared
    caches, memory bandwidth, the host).  The communication (the waiting for the slower rank
    included) stays as it is: a slab has two neighbours at any P, so its ghost atoms are
    those of the 2-rank run while a slab is wider than the ghost cutoff.  Thinner slabs (more
    ranks than ``L_x / cutoff``) are not modelled.  At P = 2 the model gives the measured
    2-rank speedup ``loop_s_speedup``.  Returns [(P, speedup or None, slab width)].
    """
    comm = mpi2["comm_pct"] / 100.0
    out = []
    for p in ranks:
        width = length / p
        if width < mpi2["ghost_cutoff"]:
            out.append((p, None, width))
            continue
        out.append((p, mpi2["loop_s_speedup"] / ((1.0 - comm) * 2 / p + comm), width))
    return out
