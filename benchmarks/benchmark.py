#!/usr/bin/env python
"""Benchmark of the workflow on this machine; writes its numbers into docs/performance.md.

Sections (``--sections``; all but ``backends`` by default):

``parallel``
    2 MPI ranks on the paper's 2000-disk packing with each processor grid; 1 rank, 2 ranks
    and 2 OpenMP threads for 2000, 8000 and 32 000 disks with LAMMPS's communication share;
    the workflow's own shear stage on 1 and 2 ranks; a strong-scaling estimate for a node
    (``benchmarks/parallel.py``).
``shear``
    LAMMPS throughput of the workflow's shear input (dumps, computes, thermo) against a bare
    input on the same system, and the cost growth with N (serial).
``analysis``
    with ``--run``: the workflow's analysis of those finished runs (seconds, passes over the
    dumps, share of the run's LAMMPS loop), and with ``--baseline`` the same against the
    rules of that revision, interleaved; then the analysis throughput (contacts/s,
    frames/s), peak memory and analysis time / simulation time on the section's own runs.
``scheduling``
    ``snakemake --cores 1`` against ``--cores 2`` on a small sweep.
``laws``
    the serial shear throughput of linear springs and Hertz-Mindlin contacts, disks and
    spheres, each at the jammed end of its dimension (about 1000 particles), relative to 2D
    linear springs: the cost model's per-law and per-dimension factors.
``backends``
    the analysis of a 300-disk run per ``--frames`` with the numpy and MDAnalysis per-atom
    parsers: the atoms dump read alone, the analysis, the tracemalloc peak (memory does not
    grow with frames), the peak RSS and analysis / LAMMPS time; printed as JSON lines and
    kept in the results, not published (``docs/analysis.md`` discusses them).

The parallel timings are the medians of ``--repeats`` (5) interleaved rounds, each round
running every variant once, and a speedup is the median of its per-round ratios
(``benchmarks/parallel.py``).  The 1-minute load average is
recorded before and after; when it is above ``--max-load`` (0.5) before the start, the machine
is busy: the numbers are printed and saved beside the scratch runs, and docs/performance.md
is left as it is.  Each section replaces its own generated block of the page (between
``<!-- begin generated: <section> -->`` and ``<!-- end generated: <section> -->``,
``benchmarks/publish.py``), which names the command, the date and the load averages; the
notes around the blocks are kept.  The measurements are in ``benchmarks/measure.py``.

Usage (from the project root, in the project's venv, on an otherwise idle machine)::

    python benchmarks/benchmark.py                       # every section, about 25 minutes
    python benchmarks/benchmark.py --sections parallel   # about 8 minutes
    python benchmarks/benchmark.py --studies config/config.yaml   # + whole-study wall times
    # a finished run's analysis, now and at another revision
    python benchmarks/benchmark.py --sections analysis --run <run_dir> --baseline <revision>
    python benchmarks/benchmark.py --sections backends --frames 100 500
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import sys
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO))
sys.path.insert(0, str(Path(__file__).resolve().parent))

import measure  # noqa: E402
import publish  # noqa: E402

#: The sections run by default, in this order; :data:`EXTRA_SECTIONS` only when named.
SECTIONS = ("parallel", "shear", "analysis", "scheduling", "laws")
EXTRA_SECTIONS = ("backends",)
#: Above this 1-minute load average before the start the machine counts as busy.
MAX_LOAD = 0.5


def parse_args(argv=None):
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument(
        "--sections", nargs="+", choices=SECTIONS + EXTRA_SECTIONS, default=list(SECTIONS)
    )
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
        "--laws-time",
        type=float,
        default=3.0,
        help="laws: simulated time of each shear run [tau]",
    )
    ap.add_argument(
        "--heavy-frames",
        type=int,
        default=2500,
        help="analysis: frames of the dump-heavy run for the analysis throughput",
    )
    ap.add_argument(
        "--run",
        nargs="+",
        default=[],
        metavar="RUN_DIR",
        help="analysis: finished workflow runs whose analysis to time (copied to scratch first; "
        "their study's config is found by its `study` name)",
    )
    ap.add_argument(
        "--baseline",
        metavar="REVISION",
        help="analysis: time the --run analysis also with this git revision's rules",
    )
    ap.add_argument(
        "--after",
        metavar="REVISION",
        help="analysis: time the --run analysis with this git revision's files instead of the "
        "working tree's (a tree others are editing)",
    )
    ap.add_argument(
        "--analysis-repeats",
        type=int,
        default=5,
        help="analysis: interleaved rounds of each --run timing (medians over the rounds)",
    )
    ap.add_argument(
        "--frames",
        type=int,
        nargs="+",
        default=[100, 500],
        help="backends: frame counts of the 300-disk runs",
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
        results["parallel"] = measure.run_parallel(work, args)
    if "shear" in args.sections:
        results["shear"] = measure.run_shear(work, args)
    if "analysis" in args.sections:
        results["analysis"] = measure.run_analysis(work, args, results.get("shear"))
    if "scheduling" in args.sections:
        results["scheduling"] = measure.snakemake_cores(work)
        print("cores", results["scheduling"], flush=True)
    if "laws" in args.sections:
        results["laws"] = measure.run_laws(work, args)
    if "backends" in args.sections:
        results["backends"] = measure.run_backends(work, args)
    if args.studies:
        results["studies"] = {cf: measure.study_time(cf, work) for cf in args.studies}
    load_after = os.getloadavg()[0]
    stamp = publish.header(argv, load_before, load_after, MAX_LOAD)
    (work / "results.json").write_text(json.dumps(results, indent=1, default=str))
    if busy:
        print(
            f"WARNING: not published (load {load_before:.2f} before, {load_after:.2f} after); "
            f"results in {work / 'results.json'}. Rerun on an idle machine.",
            flush=True,
        )
        return
    reports = publish.REPORTS
    blocks = {name: reports[name](results[name]) for name in results if name in reports}
    if blocks:
        publish.publish(Path(args.out), {name: [stamp, "", *ls] for name, ls in blocks.items()})
    shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
