"""Parallel runs of the shear stage: decomposition, MPI against OpenMP, strong scaling.

Used by ``benchmarks/benchmark.py`` (its ``parallel`` section).  Every timing is the median
of ``repeats`` runs; LAMMPS's own loop time and its MPI task timing breakdown are read from
the log, so start-up is excluded and the communication share is LAMMPS's ``Comm`` line.

- :func:`decompositions`: 2 ranks on the 2000-disk packing with LAMMPS's default processor
  grid, with the template's grid and with ``balance`` along y;
- :func:`sizes`: 1 rank, 2 ranks and 2 OpenMP threads for the packing replicated along x
  (the periodic direction) to 4 and 16 times its disks, with the template's grid;
- :func:`workflow_speedup`: the workflow's own shear stage (``simulation.runs.shear``) on 1
  and 2 ranks (``lammps.ranks``), loop and whole-stage speedup;
- :func:`strong_scaling`: time per step on P ranks of a node, from the measured cost per
  atom (serial) and per ghost atom (2 ranks).
"""

from __future__ import annotations

import os
import re
import shutil
import statistics
import subprocess
import time
from pathlib import Path

from analysis import rundir
from simulation import params, runs
from simulation.config import REPO_ROOT
from simulation.lammps_runner import resolve_executable

LOOP_RE = re.compile(r"Loop time of (\S+) on (\d+) procs for (\d+) steps with (\d+) atoms")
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
#: How a run is parallelised: (label, ranks, extra lmp flags).
MODES = (
    ("1 rank", 1, ()),
    ("2 MPI ranks", 2, ()),
    ("2 OpenMP threads", 1, ("-sf", "omp", "-pk", "omp", "2")),
)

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


def median_run(repeats: int, run, keys=("loop_s",)) -> dict:
    """``run()`` ``repeats`` times: its result with the medians of ``keys`` (all in ``*_all``)."""
    results = [run() for _ in range(repeats)]
    out = dict(results[0])
    for key in keys:
        out[f"{key}_all"] = [r[key] for r in results]
        out[key] = statistics.median(out[f"{key}_all"])
    # the share and the counts of the run with the median loop time
    middle = sorted(results, key=lambda r: r["loop_s"])[len(results) // 2]
    out.update(comm_pct=middle["comm_pct"], nlocal=middle["nlocal"], nghost=middle["nghost"])
    out["atom_steps_per_s"] = out["steps"] * out["atoms"] / out["loop_s"]
    return out


def lmp_command(ranks: int, flags: tuple[str, ...], input_file: str) -> list[str]:
    """``lmp`` (under ``mpirun -np ranks`` for ranks > 1) on ``input_file``, no screen output."""
    cmd = [resolve_executable("lmp"), *flags, "-in", input_file, "-log", "log.lammps"]
    cmd += ["-screen", "none", "-nocite"]
    if ranks > 1:
        cmd = [resolve_executable("mpirun"), "-np", str(ranks), *cmd]
    return cmd


def bare_run(
    work: Path,
    cfg: dict,
    packing: Path,
    n_steps: int,
    ranks: int = 1,
    flags: tuple[str, ...] = (),
    before: str = "",
    after: str = "",
) -> dict:
    """One bare-input run on ``packing`` (a prepared run directory); :func:`parse_log`'s dict."""
    contact = params.ContactModel.from_config(cfg["contact"])
    work.mkdir(parents=True, exist_ok=True)
    (work / "in.bare.lmp").write_text(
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
    # one thread per rank; the OpenMP runs set their thread count with -pk omp
    env = dict(os.environ, OMP_NUM_THREADS="1")
    subprocess.run(lmp_command(ranks, flags, "in.bare.lmp"), cwd=work, check=True, env=env)
    return parse_log((work / "log.lammps").read_text())


def steps_for(atoms: int, atom_steps: float) -> int:
    """Steps of a run of ``atom_steps`` for ``atoms`` atoms (at least 1000)."""
    return max(1000, int(round(atom_steps / atoms)))


def n_atoms(packing: Path) -> int:
    """Atoms of a prepared packing (flow disks and both walls)."""
    meta = rundir.read_meta(packing)
    return meta["n_flow"] + 2 * meta["n_wall"]


def decompositions(work: Path, cfg: dict, packing: Path, atom_steps: float, repeats: int):
    """Serial and each of :data:`DECOMPOSITIONS` on 2 ranks; list of (label, stats)."""
    n_steps = steps_for(n_atoms(packing), atom_steps)
    rows = [("1 rank", median_run(repeats, lambda: bare_run(work, cfg, packing, n_steps)))]
    for label, before, after in DECOMPOSITIONS:
        stats = median_run(
            repeats, lambda: bare_run(work, cfg, packing, n_steps, 2, (), before, after)
        )
        rows.append((label, stats))
        print("decomposition", label, stats["loop_s"], flush=True)
    return rows


def sizes(work: Path, cfg: dict, packing: Path, factors, atom_steps: float, repeats: int):
    """:data:`MODES` for the packing replicated ``k`` times along x; {k: [(mode, stats)]}."""
    out = {}
    for k in factors:
        n_steps = steps_for(k * n_atoms(packing), atom_steps)
        rows = []
        for label, ranks, flags in MODES:
            stats = median_run(
                repeats,
                lambda: bare_run(
                    work, cfg, packing, n_steps, ranks, flags, TEMPLATE_GRID, f"replicate {k} 1 1"
                ),
            )
            rows.append((label, stats))
            print("size", k, label, stats["loop_s"], stats["comm_pct"], flush=True)
        out[k] = rows
    return out


def workflow_speedup(work: Path, cfg: dict, packing: Path, max_time: float, repeats: int):
    """``simulation.runs.shear`` (the workflow's stage) on 1 and 2 ranks; {ranks: stats}.

    The stats are the log's (:func:`parse_log`) plus ``stage_s``, the whole stage's wall time.
    """
    out = {}
    for ranks in (1, 2):
        c = {**cfg, "lammps": dict(cfg["lammps"], ranks=ranks)}
        if ranks > 1:
            c["lammps"]["launcher"] = f"{resolve_executable('mpirun')} -np {{ranks}}"

        def once(c=c, ranks=ranks):
            run_dir = work / f"workflow_r{ranks}"
            shutil.rmtree(run_dir, ignore_errors=True)
            t0 = time.perf_counter()
            runs.shear(c, packing, run_dir, c["steady"]["v_wall"], 1e9, max_time, "bench")
            stage = time.perf_counter() - t0
            return dict(parse_log((run_dir / rundir.LOG).read_text()), stage_s=stage)

        stats = median_run(repeats, once, keys=("loop_s", "stage_s"))
        out[ranks] = stats
        print("workflow", ranks, stats["loop_s"], stats["stage_s"], flush=True)
    return out


def strong_scaling(serial: dict, mpi2: dict, length: float, ranks=(2, 4, 8, 16, 32, 64, 128)):
    """Estimated speedup on P ranks of a node with x slabs (the template's grid).

    Model: a step costs ``a * N / P`` (the serial cost per atom ``a``) plus ``g * G`` for the
    ``G`` ghost atoms of a rank (``g`` from the 2-rank run's ``Comm`` time over its ghosts, so
    it includes the waiting for the slower rank).  A slab has two neighbours at any P, so ``G``
    is the 2-rank value while a slab is wider than the ghost cutoff; thinner slabs (more ranks
    than ``L_x / cutoff``) are not modelled.  Returns [(P, speedup or None, slab width)].
    """
    a = serial["loop_s"] / (serial["steps"] * serial["atoms"])
    ghosts = mpi2["nghost"]["ave"]
    g = mpi2["loop_s"] * mpi2["comm_pct"] / 100.0 / (mpi2["steps"] * ghosts)
    t1 = a * serial["atoms"]
    out = []
    for p in ranks:
        width = length / p
        if width < mpi2["ghost_cutoff"]:
            out.append((p, None, width))
            continue
        out.append((p, t1 / (t1 / p + g * ghosts), width))
    return out
