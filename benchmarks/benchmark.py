#!/usr/bin/env python
"""Benchmark of the workflow on this machine; writes docs/performance.md.

Measures, in one run:

1. LAMMPS throughput (atom-steps/s) of the shear stage as the workflow runs it
   (in.shear.lmp with its dumps, computes and thermo) against the same system
   from a minimal hand-written input with no computes or dumps;
2. serial against 2 MPI ranks on that system;
3. ``snakemake --cores 1`` against ``--cores 2`` on a small sweep;
4. analysis throughput (contacts/s, frames/s), peak memory, and the ratio
   analysis time / simulation time;
5. (with --studies) the wall time of the default study and of the paper config.

Usage (from the project root, in the project's venv)::

    python benchmarks/benchmark.py                       # items 1-4, about 15 minutes
    python benchmarks/benchmark.py --studies config/config.yaml config/paper.yaml
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO))

from analysis import rundir  # noqa: E402
from simulation import config, params, runs  # noqa: E402
from simulation.lammps_runner import resolve_executable  # noqa: E402

LOOP_RE = re.compile(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms")

BARE_INPUT = """\
# minimal hand-written shear input: same system, no computes, no dumps, no thermo output
read_restart   {restart}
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


def loop_throughput(log: Path) -> tuple[float, int]:
    """(atom-steps per second, ranks) of the last run in a LAMMPS log."""
    matches = LOOP_RE.findall(log.read_text())
    seconds, procs, steps, atoms = matches[-1]
    return int(steps) * int(atoms) / float(seconds), int(procs)


def bench_cfg(n_flow: int, wall_length: float, frames: int) -> dict:
    cfg = config.load_config(REPO / "config" / "config.yaml")
    cfg["system"]["n_flow"] = n_flow
    cfg["system"]["wall_length"] = wall_length
    cfg["output"]["frames"] = frames
    cfg["output"]["checkpoints"] = 0
    return cfg


def shear_vs_bare(
    work: Path,
    n_flow: int,
    wall_length: float,
    n_steps_time: float,
    ranks: int = 1,
    lmp_args: tuple[str, ...] = (),
) -> dict:
    """Workflow shear stage against the bare input on the same packing (nu = 0.86).

    ``lmp_args`` are extra LAMMPS command-line flags for both (e.g. the OpenMP suffix).
    """
    cfg = bench_cfg(n_flow, wall_length, frames=100)
    if lmp_args:
        cfg["lammps"]["executable"] = " ".join(["lmp", *lmp_args])
    if ranks > 1:
        cfg["lammps"]["ranks"] = ranks
        cfg["lammps"]["launcher"] = f"{resolve_executable('mpirun')} -np {{ranks}}"
    pack = work / f"pack_{n_flow}"
    if not (pack / rundir.META).exists():
        runs.prepare(cfg, 0.86, 1, pack)
    tag = f"{n_flow}_r{ranks}{'_omp' if lmp_args else ''}"
    run_dir = work / f"shear_{tag}"
    shutil.rmtree(run_dir, ignore_errors=True)
    t0 = time.perf_counter()
    meta = runs.shear(cfg, pack, run_dir, 1.0, strain=1e9, max_time=n_steps_time, protocol="bench")
    wall_shear = time.perf_counter() - t0
    workflow_rate, _ = loop_throughput(run_dir / rundir.LOG)
    contact = params.ContactModel.from_config(cfg["contact"])
    bare_dir = work / f"bare_{tag}"
    bare_dir.mkdir(exist_ok=True)
    (bare_dir / "in.bare.lmp").write_text(
        BARE_INPUT.format(
            restart=(pack / rundir.PACKING_RESTART).resolve(),
            k_n=contact.k_n,
            gamma_n=contact.gamma_n,
            mu=contact.mu,
            skin=cfg["contact"]["skin"],
            dt=contact.dt,
            v_wall=1.0,
            n_steps=meta["n_steps"],
        )
    )
    cmd = [
        resolve_executable("lmp"),
        *lmp_args,
        "-in",
        "in.bare.lmp",
        "-log",
        "log.lammps",
        "-screen",
        "none",
    ]
    if ranks > 1:
        cmd = [resolve_executable("mpirun"), "-np", str(ranks)] + cmd
    subprocess.run(cmd, cwd=bare_dir, check=True, env=dict(os.environ, OMP_NUM_THREADS="1"))
    bare_rate, _ = loop_throughput(bare_dir / "log.lammps")
    bare_seconds = meta["n_steps"] * (meta["n_flow"] + 2 * meta["n_wall"]) / bare_rate
    return {
        "n_flow": n_flow,
        "ranks": ranks,
        "openmp": " ".join(lmp_args) or "-",
        "n_steps": meta["n_steps"],
        "frames": meta["n_frames"],
        "workflow_atom_steps_per_s": workflow_rate,
        "bare_atom_steps_per_s": bare_rate,
        "ratio": workflow_rate / bare_rate,
        "stage_ratio": bare_seconds / wall_shear,
        "shear_wall_s": wall_shear,
        "run_dir": run_dir,
    }


def analysis_cost(run_dir: Path, cfg: dict, sim_seconds: float) -> dict:
    """Analysis of one run: time, contacts/s, frames/s, peak memory (in a child process)."""
    code = (
        "import json, resource, sys, time\n"
        "from analysis import readers, tables\n"
        "cfg = json.loads(sys.argv[2])\n"
        "t0 = time.perf_counter()\n"
        "cells, system = tables.analyze_run(sys.argv[1], cfg['analysis'])\n"
        "dt = time.perf_counter() - t0\n"
        "n_contacts = sum(f.n_contacts for f in"
        " readers.iter_contact_frames(sys.argv[1] + '/contacts.dump.gz'))\n"
        "print(json.dumps({'seconds': dt, 'contacts': n_contacts,"
        " 'peak_rss_mb': resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024}))\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", code, str(run_dir), json.dumps(cfg)],
        capture_output=True,
        text=True,
        check=True,
        cwd=REPO,
    )
    res = json.loads(out.stdout.strip().splitlines()[-1])
    meta = rundir.read_meta(run_dir)
    res.update(
        frames=meta["n_frames"],
        contacts_per_s=res["contacts"] / res["seconds"],
        frames_per_s=meta["n_frames"] / res["seconds"],
        analysis_over_simulation=res["seconds"] / sim_seconds,
    )
    return res


def dump_heavy_run(work: Path, n_flow: int, wall_length: float, frames: int) -> tuple[Path, float]:
    """A run with many frames (one per contact time) for the analysis throughput.

    Returns (run dir, LAMMPS seconds).
    """
    cfg = bench_cfg(n_flow, wall_length, frames=frames)
    cfg["output"]["min_sample_tc"] = 1.0
    contact = params.ContactModel.from_config(cfg["contact"])
    every = -(-contact.t_c // contact.dt)
    pack = work / f"pack_{n_flow}"
    if not (pack / rundir.META).exists():
        runs.prepare(cfg, 0.86, 1, pack)
    run_dir = work / f"dump_heavy_{n_flow}"
    shutil.rmtree(run_dir, ignore_errors=True)
    t0 = time.perf_counter()
    runs.shear(
        cfg, pack, run_dir, 1.0, strain=1e9, max_time=frames * every * contact.dt, protocol="bench"
    )
    return run_dir, time.perf_counter() - t0


def snakemake_cores(work: Path) -> dict:
    """Wall time of a small sweep with --cores 1 and --cores 2."""
    cfg_path = work / "sweep.yaml"
    cfg_path.write_text(
        "study: bench\nsystem: {n_flow: 200, wall_length: 16.0}\n"
        "steady: {nu: [0.80, 0.86], strain: 0.5, max_time: 5.0}\n"
        "sweeps:\n  - {nu: 0.86, v_wall: [0.1, 1.0, 10.0], strain: 0.5, max_time: 5.0}\n"
        "ramp: {time: 5.0}\noutput: {frames: 30}\n"
    )
    times = {}
    env = dict(os.environ, PATH=f"{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}")
    for cores in (1, 2):
        wd = work / f"smk_{cores}"
        shutil.rmtree(wd, ignore_errors=True)
        t0 = time.perf_counter()
        subprocess.run(
            [
                sys.executable,
                "-m",
                "snakemake",
                "--cores",
                str(cores),
                "--quiet",
                "--snakefile",
                str(REPO / "Snakefile"),
                "--directory",
                str(wd),
                "--configfile",
                str(cfg_path),
            ],
            check=True,
            cwd=REPO,
            env=env,
            stdout=subprocess.DEVNULL,
        )
        times[cores] = time.perf_counter() - t0
    return {"cores1_s": times[1], "cores2_s": times[2], "speedup": times[1] / times[2]}


def study_time(configfile: str, work: Path) -> float:
    env = dict(os.environ, PATH=f"{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}")
    wd = work / Path(configfile).stem
    t0 = time.perf_counter()
    subprocess.run(
        [
            sys.executable,
            "-m",
            "snakemake",
            "--cores",
            "2",
            "--quiet",
            "--snakefile",
            str(REPO / "Snakefile"),
            "--directory",
            str(wd),
            "--configfile",
            str(REPO / configfile),
        ],
        check=True,
        cwd=REPO,
        env=env,
        stdout=subprocess.DEVNULL,
    )
    return time.perf_counter() - t0


def machine() -> str:
    cpu = "unknown CPU"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    mem_gb = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES") / 2**30
    return (
        f"{cpu}, {os.cpu_count()} cores, {mem_gb:.0f} GiB, "
        f"{platform.system()} {platform.release()}, Python {platform.python_version()}"
    )


def main() -> None:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument(
        "--studies",
        nargs="*",
        default=[],
        metavar="CONFIG",
        help="also time these studies end to end (e.g. config/config.yaml config/paper.yaml)",
    )
    ap.add_argument("--n-flow", type=int, default=2000, help="disks of the dense benchmark system")
    ap.add_argument(
        "--time", type=float, default=10.0, help="simulated time of each shear benchmark [tau]"
    )
    ap.add_argument(
        "--scaling",
        type=int,
        nargs="+",
        default=[500, 2000, 8000],
        help="disk numbers of the cost-growth measurement",
    )
    ap.add_argument(
        "--heavy-frames",
        type=int,
        default=2500,
        help="frames of the dump-heavy run for the analysis throughput",
    )
    ap.add_argument("--out", default=str(REPO / "docs" / "performance.md"))
    args = ap.parse_args()
    work = Path(tempfile.mkdtemp(prefix="gt-bench-"))
    wall = args.n_flow / 40.0  # keeps the paper's aspect ratio (2000 disks, 50 d_m)
    print(f"working in {work}", flush=True)
    serial = shear_vs_bare(work, args.n_flow, wall, args.time)
    print("serial", serial, flush=True)
    mpi2 = shear_vs_bare(work, args.n_flow, wall, args.time, ranks=2)
    print("mpi2", mpi2, flush=True)
    omp2 = shear_vs_bare(
        work, args.n_flow, wall, args.time, lmp_args=("-sf", "omp", "-pk", "omp", "2")
    )
    print("omp2", omp2, flush=True)
    scaling = []
    for n in args.scaling:
        r = serial if n == args.n_flow else shear_vs_bare(work, n, n / 40.0, args.time / 4)
        scaling.append((n, r["workflow_atom_steps_per_s"], r["bare_atom_steps_per_s"]))
        print("scaling", n, r["workflow_atom_steps_per_s"], r["bare_atom_steps_per_s"], flush=True)
    # the ratio: a production-like run (100 frames); the throughput: >= 1e7 contact records
    cost = analysis_cost(
        serial["run_dir"], bench_cfg(args.n_flow, wall, 100), serial["shear_wall_s"]
    )
    print("analysis", cost, flush=True)
    heavy_dir, heavy_s = dump_heavy_run(work, args.n_flow, wall, args.heavy_frames)
    heavy = analysis_cost(heavy_dir, bench_cfg(args.n_flow, wall, args.heavy_frames), heavy_s)
    print("analysis (dump-heavy)", heavy, flush=True)
    cores = snakemake_cores(work)
    print("cores", cores, flush=True)
    studies = {}
    if args.studies:
        for cf in args.studies:
            studies[cf] = study_time(cf, work)
            print("study", cf, studies[cf], flush=True)
    write_report(Path(args.out), serial, mpi2, omp2, scaling, cost, heavy, cores, studies)
    shutil.rmtree(work, ignore_errors=True)


def write_report(out: Path, serial, mpi2, omp2, scaling, cost, heavy, cores, studies) -> None:
    lines = [
        "# Performance",
        "",
        f"Machine: {machine()}.",
        f"Measured {time.strftime('%Y-%m-%d')} with `python benchmarks/benchmark.py"
        f"{' --studies ' + ' '.join(studies) if studies else ''}` "
        "(LAMMPS from the PyPI `lammps[mpi]` wheel).",
        "",
        "## Shear stage against bare LAMMPS (nu = 0.86)",
        "",
        "`ratio`: LAMMPS loop throughput of the workflow's input over the bare input's. "
        "`stage ratio`:",
        "bare loop time over the whole shear stage's wall time (Python, LAMMPS start-up, "
        "and the gzip",
        "of the dumps after the run included).",
        "",
        "| system | MPI ranks | OpenMP | steps | frames | workflow [atom-steps/s] "
        "| bare input [atom-steps/s] | ratio | stage ratio |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for r in (serial, mpi2, omp2):
        lines.append(
            f"| {r['n_flow']} disks | {r['ranks']} | {r['openmp']} | {r['n_steps']} | "
            f"{r['frames']} | {r['workflow_atom_steps_per_s']:.3g} | "
            f"{r['bare_atom_steps_per_s']:.3g} | {r['ratio']:.3f} | {r['stage_ratio']:.3f} |"
        )
    lines += [
        "",
        f"On 2 cores, against serial (workflow input): 2 MPI ranks speed up "
        f"{mpi2['workflow_atom_steps_per_s'] / serial['workflow_atom_steps_per_s']:.2f}x, "
        "2 OpenMP threads "
        f"{omp2['workflow_atom_steps_per_s'] / serial['workflow_atom_steps_per_s']:.2f}x.",
        "",
        "## Cost growth with N (serial)",
        "",
        "Constant atom-steps/s means cost linear in N. The workflow column includes the dumps",
        "(100 frames per run, so shorter runs sample more densely).",
        "",
        "| disks | bare input [atom-steps/s] | workflow input [atom-steps/s] |",
        "|---|---|---|",
        *[f"| {n} | {bare:.3g} | {rate:.3g} |" for n, rate, bare in scaling],
        "",
        "## Analysis",
        "",
        "| run | frames | contact records | analysis [s] | contacts/s | frames/s "
        "| peak RSS [MB] | analysis / simulation |",
        "|---|---|---|---|---|---|---|---|",
        *[
            f"| {label} | {c['frames']} | {c['contacts']:.3g} | {c['seconds']:.2f} | "
            f"{c['contacts_per_s']:.3g} | {c['frames_per_s']:.3g} | {c['peak_rss_mb']:.0f} | "
            f"{c['analysis_over_simulation']:.3f} |"
            for label, c in (
                ("shear run as the workflow samples it", cost),
                ("dump-heavy run (a frame per contact time)", heavy),
            )
        ],
        "",
        "The first row is the ratio that matters (the workflow's sampling); the second measures",
        "throughput on >= 1e7 contact records, where the simulation itself is dominated by output.",
        "",
        "## Workflow scheduling",
        "",
        f"Small sweep (7 runs of 200 disks): `--cores 1` {cores['cores1_s']:.1f} s, `--cores 2` "
        f"{cores['cores2_s']:.1f} s, speedup {cores['speedup']:.2f}.",
        "",
    ]
    if studies:
        lines += ["## Whole studies (`snakemake --cores 2`)", ""]
        lines += [f"- `{cf}`: {sec / 60:.1f} min" for cf, sec in studies.items()]
        lines.append("")
    out.write_text("\n".join(lines))
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
