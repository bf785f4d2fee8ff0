#!/usr/bin/env python
"""Benchmark of the workflow on this machine; writes its numbers into docs/performance.md.

Sections (``--sections``, all by default):

``parallel``
    2 MPI ranks on the paper's 2000-disk packing with each processor grid; 1 rank, 2 ranks
    and 2 OpenMP threads for 2000, 8000 and 32 000 disks with LAMMPS's communication share;
    the workflow's own shear stage on 1 and 2 ranks; a strong-scaling estimate for a node
    (``benchmarks/parallel.py``).
``shear``
    LAMMPS throughput of the workflow's shear input (dumps, computes, thermo) against a bare
    input on the same system, and the cost growth with N (serial).
``analysis``
    analysis throughput (contacts/s, frames/s), peak memory, analysis time / simulation time.
``scheduling``
    ``snakemake --cores 1`` against ``--cores 2`` on a small sweep.

The parallel timings are the medians of ``--repeats`` (5) interleaved rounds, each round
running every variant once, and a speedup is the median of its per-round ratios
(``benchmarks/parallel.py``).  The 1-minute load average is
recorded before and after; when it is above ``--max-load`` (0.5) before the start, the machine
is busy: the numbers are printed and saved beside the scratch runs, and docs/performance.md
is left as it is.  Each section replaces its own generated block of the page (between
``<!-- begin generated: <section> -->`` and ``<!-- end generated: <section> -->``), which
names the command, the date and the load averages; the notes around the blocks are kept.

Usage (from the project root, in the project's venv, on an otherwise idle machine)::

    python benchmarks/benchmark.py                       # every section, about 25 minutes
    python benchmarks/benchmark.py --sections parallel   # about 8 minutes
    python benchmarks/benchmark.py --studies config/config.yaml   # + whole-study wall times
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import shlex
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO))
sys.path.insert(0, str(Path(__file__).resolve().parent))

import parallel  # noqa: E402

from analysis import rundir  # noqa: E402
from simulation import config, params, runs  # noqa: E402

SECTIONS = ("parallel", "shear", "analysis", "scheduling")
#: Above this 1-minute load average before the start the machine counts as busy.
MAX_LOAD = 0.5


def bench_cfg(n_flow: int, wall_length: float, frames: int) -> dict:
    cfg = config.load_config(REPO / "config" / "config.yaml")
    cfg["system"]["n_flow"] = n_flow
    cfg["system"]["wall_length"] = wall_length
    cfg["output"]["frames"] = frames
    cfg["output"]["checkpoints"] = 0
    return cfg


def shear_vs_bare(work: Path, n_flow: int, wall_length: float, n_steps_time: float) -> dict:
    """Workflow shear stage against the bare input on the same packing (nu = 0.86), serial."""
    cfg = bench_cfg(n_flow, wall_length, frames=100)
    pack = work / f"pack_{n_flow}"
    if not (pack / rundir.META).exists():
        runs.prepare(cfg, 0.86, 1, pack)
    run_dir = work / f"shear_{n_flow}"
    shutil.rmtree(run_dir, ignore_errors=True)
    t0 = time.perf_counter()
    meta = runs.shear(cfg, pack, run_dir, 1.0, strain=1e9, max_time=n_steps_time, protocol="bench")
    wall_shear = time.perf_counter() - t0
    workflow = parallel.parse_log((run_dir / rundir.LOG).read_text())
    bare = parallel.bare_run(
        work / f"bare_{n_flow}", cfg, pack, meta["n_steps"], before=parallel.TEMPLATE_GRID
    )
    return {
        "n_flow": n_flow,
        "n_steps": meta["n_steps"],
        "frames": meta["n_frames"],
        "workflow_atom_steps_per_s": workflow["atom_steps_per_s"],
        "bare_atom_steps_per_s": bare["atom_steps_per_s"],
        "ratio": workflow["atom_steps_per_s"] / bare["atom_steps_per_s"],
        "stage_ratio": bare["loop_s"] / wall_shear,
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
        f"{platform.system()}, Python {platform.python_version()}"
    )


def paper_packing(work: Path, packing: str | None) -> tuple[dict, Path]:
    """The paper's config and its 2000-disk packing at nu = 0.86, seed 1 (made unless given)."""
    cfg = config.load_config(REPO / "config" / "paper.yaml")
    cfg["output"]["checkpoints"] = 0
    if packing:
        return cfg, Path(packing)
    pack = work / "paper_pack"
    if not (pack / rundir.META).exists():
        runs.prepare(cfg, 0.86, 1, pack)
    return cfg, pack


def paper_sampling(cfg: dict, packing: Path, max_time: float) -> dict:
    """``cfg`` with the frames that give a ``max_time`` run the paper's steady-run sampling."""
    contact = params.ContactModel.from_config(cfg["contact"])
    st, out = cfg["steady"], cfg["output"]
    steady = params.run_length(
        contact,
        st["v_wall"],
        rundir.read_meta(packing)["H"],
        st["strain"],
        st["max_time"],
        out["frames"],
        out["min_sample_tc"],
        st["min_time"],
    )
    frames = max(2, int(max_time / contact.dt) // steady.sample_every)
    return {**cfg, "output": dict(out, frames=frames)}


def run_parallel(work: Path, args) -> dict:
    cfg, pack = paper_packing(work, args.packing)
    length = rundir.read_meta(pack)["L_x"]
    decomp = parallel.decompositions(work / "decomp", cfg, pack, args.atom_steps, args.repeats)
    sizes = parallel.sizes(work / "sizes", cfg, pack, args.replicate, args.atom_steps, args.repeats)
    flow = paper_sampling(cfg, pack, args.workflow_time)
    stage = parallel.workflow_speedup(work / "stage", flow, pack, args.workflow_time, args.repeats)
    scaling = {
        k: parallel.strong_scaling(rows[parallel.MPI2], k * length) for k, rows in sizes.items()
    }
    n_flow = rundir.read_meta(pack)["n_flow"]
    return {
        "n_flow": n_flow,
        "decompositions": decomp,
        "sizes": sizes,
        "workflow": stage,
        "workflow_frames": flow["output"]["frames"],
        "strong_scaling": scaling,
        "repeats": args.repeats,
    }


def run_shear(work: Path, args) -> dict:
    wall = args.n_flow / 40.0  # keeps the paper's aspect ratio (2000 disks, 50 d_m)
    serial = shear_vs_bare(work, args.n_flow, wall, args.time)
    print("serial", serial, flush=True)
    scaling = []
    for n in args.scaling:
        r = serial if n == args.n_flow else shear_vs_bare(work, n, n / 40.0, args.time / 4)
        scaling.append((n, r["workflow_atom_steps_per_s"], r["bare_atom_steps_per_s"]))
        print("scaling", n, r["workflow_atom_steps_per_s"], r["bare_atom_steps_per_s"], flush=True)
    return {"serial": serial, "scaling": scaling}


def run_analysis(work: Path, args, shear: dict | None) -> dict:
    wall = args.n_flow / 40.0
    serial = shear["serial"] if shear else shear_vs_bare(work, args.n_flow, wall, args.time)
    # the ratio: a production-like run (100 frames); the throughput: >= 1e7 contact records
    cost = analysis_cost(
        serial["run_dir"], bench_cfg(args.n_flow, wall, 100), serial["shear_wall_s"]
    )
    print("analysis", cost, flush=True)
    heavy_dir, heavy_s = dump_heavy_run(work, args.n_flow, wall, args.heavy_frames)
    heavy = analysis_cost(heavy_dir, bench_cfg(args.n_flow, wall, args.heavy_frames), heavy_s)
    print("analysis (dump-heavy)", heavy, flush=True)
    return {"cost": cost, "heavy": heavy}


def parse_args(argv=None):
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("--sections", nargs="+", choices=SECTIONS, default=list(SECTIONS))
    ap.add_argument(
        "--repeats",
        type=int,
        default=5,
        help="parallel: interleaved rounds of every timing (medians over the rounds)",
    )
    ap.add_argument(
        "--max-load", type=float, default=MAX_LOAD, help="1-min load above which not to publish"
    )
    ap.add_argument(
        "--studies",
        nargs="*",
        default=[],
        metavar="CONFIG",
        help="also time these studies end to end (e.g. config/config.yaml config/paper.yaml)",
    )
    ap.add_argument(
        "--packing",
        help="parallel: a prepared run directory of the paper's nu = 0.86 packing to reuse "
        "(default: prepare it, about 1 min)",
    )
    ap.add_argument(
        "--replicate",
        type=int,
        nargs="+",
        default=[1, 4, 16],
        help="parallel: copies of the 2000-disk packing along x (1, 4, 16: 2000, 8000, 32 000)",
    )
    ap.add_argument(
        "--atom-steps",
        type=float,
        default=6e7,
        help="parallel: atom-steps of each bare timing run (6e7: about 5 s serial)",
    )
    ap.add_argument(
        "--workflow-time",
        type=float,
        default=5.0,
        help="parallel: simulated time of each workflow shear run [tau]",
    )
    ap.add_argument("--n-flow", type=int, default=2000, help="shear: disks of the dense system")
    ap.add_argument(
        "--time", type=float, default=10.0, help="shear: simulated time of each shear run [tau]"
    )
    ap.add_argument(
        "--scaling",
        type=int,
        nargs="+",
        default=[500, 2000, 8000],
        help="shear: disk numbers of the cost-growth measurement",
    )
    ap.add_argument(
        "--heavy-frames",
        type=int,
        default=2500,
        help="analysis: frames of the dump-heavy run for the analysis throughput",
    )
    ap.add_argument("--out", default=str(REPO / "docs" / "performance.md"))
    return ap.parse_args(argv)


def main(argv=None) -> None:
    args = parse_args(argv)
    load_before = os.getloadavg()[0]
    busy = load_before > args.max_load
    if busy:
        print(
            f"WARNING: 1-min load average {load_before:.2f} > {args.max_load}: the machine is "
            "busy; measuring anyway, but the results will not be published",
            flush=True,
        )
    work = Path(tempfile.mkdtemp(prefix="gt-bench-"))
    print(f"working in {work}", flush=True)
    results = {}
    if "parallel" in args.sections:
        results["parallel"] = run_parallel(work, args)
    if "shear" in args.sections:
        results["shear"] = run_shear(work, args)
    if "analysis" in args.sections:
        results["analysis"] = run_analysis(work, args, results.get("shear"))
    if "scheduling" in args.sections:
        results["scheduling"] = snakemake_cores(work)
        print("cores", results["scheduling"], flush=True)
    if args.studies:
        results["studies"] = {cf: study_time(cf, work) for cf in args.studies}
    load_after = os.getloadavg()[0]
    stamp = header(argv, load_before, load_after)
    (work / "results.json").write_text(json.dumps(results, indent=1, default=str))
    if busy:
        print(
            f"WARNING: not published (load {load_before:.2f} before, {load_after:.2f} after); "
            f"results in {work / 'results.json'}. Rerun on an idle machine.",
            flush=True,
        )
        return
    blocks = {name: REPORTS[name](results[name]) for name in results if name in REPORTS}
    publish(Path(args.out), {name: [stamp, "", *lines] for name, lines in blocks.items()})
    shutil.rmtree(work, ignore_errors=True)


def header(argv, load_before: float, load_after: float) -> str:
    """The first line of every generated block: command, date, machine, load averages."""
    argv = sys.argv[1:] if argv is None else argv
    # scratch and output paths name this machine, not the measurement
    argv = ["<path>" if os.path.isabs(a) else a for a in argv]
    command = shlex.join(["python", "benchmarks/benchmark.py", *argv])
    return (
        f"Measured {time.strftime('%Y-%m-%d')} with `{command}` on {machine()}; "
        f"1-min load average {load_before:.2f} before, {load_after:.2f} after (the benchmark's "
        "own runs included)."
    )


def publish(out: Path, blocks: dict[str, list[str]]) -> None:
    """Replace each named generated block of ``out`` with its lines; the rest is kept."""
    text = out.read_text()
    for name, lines in blocks.items():
        begin, end = f"<!-- begin generated: {name} -->", f"<!-- end generated: {name} -->"
        if begin not in text or end not in text:
            raise SystemExit(f"{out}: no `{begin}` ... `{end}` block to write into")
        head, rest = text.split(begin, 1)
        text = head + begin + "\n" + "\n".join(lines) + "\n" + end + rest.split(end, 1)[1]
    out.write_text(text)
    print(f"wrote {', '.join(blocks)} into {out}")


def _table(header: list[str], rows: list[list]) -> list[str]:
    return [
        "| " + " | ".join(header) + " |",
        "|" + "---|" * len(header),
        *["| " + " | ".join(str(c) for c in row) + " |" for row in rows],
    ]


def _speedup(stats: dict, key: str = "loop_s", factor: float = 1.0) -> str:
    """``1.61x (1.52-1.70), best 1.66x``: the median per-round speedup, its range over the
    rounds and the ratio of the fastest runs (:func:`parallel.interleaved`), times ``factor``."""
    ratios = [factor * r for r in stats[f"{key}_speedup_all"]]
    best = factor * stats[f"{key}_best_speedup"]
    return (
        f"{statistics.median(ratios):.2f}x ({min(ratios):.2f}-{max(ratios):.2f}), best {best:.2f}x"
    )


def report_parallel(res: dict) -> list[str]:
    decomp = res["decompositions"]
    serial = decomp["1 rank"]
    lines = [
        f"Every timing below is the median of {res['repeats']} interleaved rounds (each round "
        "runs every variant of its table once); `vs 1 rank` is the median of the per-round "
        "ratios of the 1-rank loop time to the variant's, with their range, and `best` the "
        "ratio of the fastest 1-rank run to the variant's fastest run (the least disturbed "
        "pair: on a shared host the same serial run varies by 20-40 % from one minute to the "
        "next).",
        "",
        f"Processor grids, {res['n_flow']} disks (paper packing, nu = 0.86), bare input, "
        f"{serial['steps']} steps:",
        "",
        *_table(
            ["run", "loop [s]", "vs 1 rank", "Comm", "atoms per rank", "ghosts per rank"],
            [
                [
                    label,
                    f"{s['loop_s']:.2f}",
                    _speedup(s),
                    f"{s['comm_pct']:.0f} %",
                    f"{s['nlocal']['min']:.0f}-{s['nlocal']['max']:.0f}",
                    f"{s['nghost']['ave']:.0f}",
                ]
                for label, s in decomp.items()
            ],
        ),
        "",
        "1 rank, 2 MPI ranks (the template's grid; free, and pinned with `mpirun -bind-to "
        "core`), 2 OpenMP threads and two 1-rank runs side by side, bare input; the larger "
        "systems are the packing replicated along x (same gap, longer walls). For the runs "
        "side by side, `loop` is the mean of the two and `vs 1 rank` is twice the 1-rank loop"
        " time over it: the throughput of both cores on independent work, what a 2-way "
        "split of one run can reach at best (up to the noise).",
        "",
    ]
    rows = []
    for k, modes in res["sizes"].items():
        for label, s in modes.items():
            side = label == parallel.SIDE_BY_SIDE
            rows.append(
                [
                    f"{k * res['n_flow']} disks ({s['atoms']} atoms)",
                    s["steps"],
                    label,
                    f"{s['loop_s']:.2f}",
                    _speedup(s, factor=2.0 if side else 1.0),
                    f"{(2 if side else 1) * s['atom_steps_per_s']:.3g}",
                    "-" if side else f"{s['comm_pct']:.1f} %",
                ]
            )
    lines += _table(
        ["system", "steps", "run", "loop [s]", "vs 1 rank", "atom-steps/s", "Comm"], rows
    )
    wf = res["workflow"]
    one = wf["1 rank"]
    lines += [
        "",
        f"The workflow's shear stage (`simulation.runs.shear`, `lammps.ranks` 1 and 2, "
        f"{one['steps']} steps, {res['workflow_frames']} frames: the sampling interval of "
        "the paper's steady runs), `lammps.launcher` `mpirun -np {ranks}` and `mpirun "
        "-bind-to core -np {ranks}`; `vs 1 rank` for the LAMMPS loop and for the whole stage "
        "(start-up, Python and the gzip of the dumps included):",
        "",
        *_table(
            [
                "run",
                "LAMMPS loop [s]",
                "whole stage [s]",
                "vs 1 rank (loop)",
                "vs 1 rank (stage)",
                "Comm",
            ],
            [
                [
                    label,
                    f"{s['loop_s']:.2f}",
                    f"{s['stage_s']:.2f}",
                    _speedup(s),
                    _speedup(s, "stage_s"),
                    f"{s['comm_pct']:.1f} %",
                ]
                for label, s in wf.items()
            ],
        ),
        "",
        "Strong-scaling estimate for one cluster node (speedup on P ranks; model in "
        "`benchmarks/parallel.py`: the pinned 2-rank run's computation split P ways plus its "
        "`Comm` time, x slabs; `-`: slabs thinner than the ghost cutoff):",
        "",
    ]
    ranks = [p for p, _, _ in next(iter(res["strong_scaling"].values()))]
    lines += _table(
        ["system", *[f"P = {p}" for p in ranks]],
        [
            [f"{k * res['n_flow']} disks"]
            + [f"{s:.1f}x ({100 * s / p:.0f} %)" if s else "-" for p, s, _ in est]
            for k, est in res["strong_scaling"].items()
        ],
    )
    return lines


def report_shear(res: dict) -> list[str]:
    r = res["serial"]
    return [
        "`ratio`: LAMMPS loop throughput of the workflow's input over the bare input's. "
        "`stage ratio`: bare loop time over the whole shear stage's wall time (Python, LAMMPS "
        "start-up, and the gzip of the dumps after the run included).",
        "",
        *_table(
            [
                "system",
                "steps",
                "frames",
                "workflow [atom-steps/s]",
                "bare input [atom-steps/s]",
                "ratio",
                "stage ratio",
            ],
            [
                [
                    f"{r['n_flow']} disks",
                    r["n_steps"],
                    r["frames"],
                    f"{r['workflow_atom_steps_per_s']:.3g}",
                    f"{r['bare_atom_steps_per_s']:.3g}",
                    f"{r['ratio']:.3f}",
                    f"{r['stage_ratio']:.3f}",
                ]
            ],
        ),
        "",
        "Cost growth with N (serial; constant atom-steps/s means cost linear in N):",
        "",
        *_table(
            ["disks", "bare input [atom-steps/s]", "workflow input [atom-steps/s]"],
            [[n, f"{bare:.3g}", f"{rate:.3g}"] for n, rate, bare in res["scaling"]],
        ),
    ]


def report_analysis(res: dict) -> list[str]:
    return _table(
        [
            "run",
            "frames",
            "contact records",
            "analysis [s]",
            "contacts/s",
            "frames/s",
            "peak RSS [MB]",
            "analysis / simulation",
        ],
        [
            [
                label,
                c["frames"],
                f"{c['contacts']:.3g}",
                f"{c['seconds']:.2f}",
                f"{c['contacts_per_s']:.3g}",
                f"{c['frames_per_s']:.3g}",
                f"{c['peak_rss_mb']:.0f}",
                f"{c['analysis_over_simulation']:.3f}",
            ]
            for label, c in (
                ("shear run as the workflow samples it", res["cost"]),
                ("dump-heavy run (a frame per contact time)", res["heavy"]),
            )
        ],
    )


def report_scheduling(res: dict) -> list[str]:
    return [
        f"Small sweep (7 runs of 200 disks): `--cores 1` {res['cores1_s']:.1f} s, `--cores 2` "
        f"{res['cores2_s']:.1f} s, speedup {res['speedup']:.2f}."
    ]


def report_studies(res: dict) -> list[str]:
    return [f"- `{cf}`: {sec / 60:.1f} min" for cf, sec in res.items()]


REPORTS = {
    "parallel": report_parallel,
    "shear": report_shear,
    "analysis": report_analysis,
    "scheduling": report_scheduling,
    "studies": report_studies,
}


if __name__ == "__main__":
    main()
