"""Rendering the benchmark's results: the generated blocks of docs/performance.md.

Each section of ``benchmarks/benchmark.py`` has a report here (:data:`REPORTS`) that turns
its results (``benchmarks/measure.py``) into the lines of its generated block, and
:func:`publish` replaces each block of the page, between ``<!-- begin generated: <section>
-->`` and ``<!-- end generated: <section> -->``, keeping the text around the blocks.  The
first line of every block (:func:`header`) names the command, the date, the machine and the
1-minute load averages.
"""

from __future__ import annotations

import os
import platform
import shlex
import statistics
import sys
import time
from pathlib import Path

import parallel


def machine() -> str:
    """CPU model, cores, memory, operating system and Python version of this machine."""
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


def header(argv, load_before: float, load_after: float, busy_above: float) -> str:
    """The first line of every generated block: command, date, machine, load averages.

    Parameters
    ----------
    argv : list of str or None
        The benchmark's arguments (None: ``sys.argv[1:]``); absolute paths are shown as
        ``<path>``.
    load_before, load_after : float
        1-minute load average before the first measurement and after the last.
    busy_above : float
        The load above which the machine counts as busy: a block measured on a busy machine
        (published with a raised ``--max-load``) says so.
    """
    argv = sys.argv[1:] if argv is None else argv
    # scratch and output paths name this machine, not the measurement
    argv = ["<path>" if os.path.isabs(a) else a for a in argv]
    command = shlex.join(["python", "benchmarks/benchmark.py", *argv])
    busy = (
        f" The machine was busy (1-min load average above {busy_above} before the start): "
        "other work shared its cores, so the times are longer and noisier than on an idle "
        "machine."
        if load_before > busy_above
        else ""
    )
    return (
        f"Measured {time.strftime('%Y-%m-%d')} with `{command}` on {machine()}; "
        f"1-min load average {load_before:.2f} before, {load_after:.2f} after (the benchmark's "
        f"own runs included).{busy}"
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


def _passes(res: dict) -> str:
    """Passes over the dumps of one analysis: one number when both dumps were read alike."""
    atoms, contacts = res["atom_passes"], res["contact_passes"]
    return str(atoms) if atoms == contacts else f"atoms {atoms}, contacts {contacts}"


def report_workflow(res: dict) -> list[str]:
    """The workflow's analysis of given runs, this code against the baseline revision."""
    rows = res["workflow"]
    before = "before" in rows[0]
    lines = [
        "The workflow's analysis of one run, timed in a child process from its imports done "
        "to its last file written: "
        + (f"at revision `{res['after']}`" if res.get("after") else "now")
        + " (`after`) the rules analyze (`per_run.analyze`, "
        "`per_run.write_results`) and snapshot (`snapshot.saved_snapshot`, "
        "`figure_files.save`)"
        + (
            f"; at revision `{res['baseline']}` (`before`) the rules analyze "
            "(`tables.analyze_run`), energy_distributions (`distributions.energy_distributions`"
            " of this run) and snapshot (`snapshot.run_snapshot`, `figures.save`), run from "
            "that revision's files. "
            if before
            else ". "
        )
        + f"Seconds: median of {res['repeats']} interleaved rounds"
        + (", with the median of the per-round ratios" if before else "")
        + ". `dump passes`: reads of the atoms and contacts dumps (`readers.iter_atom_frames`,"
        " `readers.iter_contact_frames`), with the frames read. `analysis / simulation`: "
        "analysis seconds over the run's LAMMPS loop seconds (`Loop time of` in its "
        "`log.lammps`).",
        "",
    ]
    revs = ["before", "after"] if before else ["after"]
    header = ["run", "frames", "LAMMPS loop [s]"]
    header += [f"{rev} [s]" for rev in revs] + (["before / after"] if before else [])
    header += [f"dump passes ({rev})" for rev in revs]
    header += [f"analysis / simulation ({rev})" for rev in revs]
    table = []
    for r in rows:
        label = (
            f"`config/{r['config']}` {r['protocol']}, {r['n_flow']} disks, nu = {r['nu']:.3g}, "
            f"v = {r['v_wall']:g}, seed {r['seed']}"
        )
        row = [label, r["frames"], f"{r['loop_s']:.1f}"]
        row += [f"{r[rev]['seconds']:.2f}" for rev in revs]
        if before:
            ratios = r["speedup_all"]
            row.append(f"{r['speedup']:.2f}x ({min(ratios):.2f}-{max(ratios):.2f})")
        row += [f"{_passes(r[rev])} ({r[rev]['frames_read']} frames)" for rev in revs]
        row += [f"{100 * r[rev]['share']:.1f} %" for rev in revs]
        table.append(row)
    lines += _table(header, table)
    steps = [
        f"{rev}: " + ", ".join(f"{name} {sec:.2f} s" for name, sec in r[rev]["steps"].items())
        for r in rows[:1]
        for rev in revs
    ]
    return lines + ["", f"By rule, first run, last round: {'; '.join(steps)}."]


def report_analysis(res: dict) -> list[str]:
    """The ``analysis`` section: the workflow's analysis of given runs (``--run``), then the
    throughput on the section's own runs."""
    lines = [*report_workflow(res), ""] if "workflow" in res else []
    return lines + [
        "Throughput of `per_run.analyze` and `per_run.write_results` (a child process"
        + (f", revision `{res['after']}`" if res.get("after") else "")
        + ") on the "
        "section's own runs; `analysis / simulation` over the run's LAMMPS loop seconds:",
        "",
        *_table(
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
        ),
    ]


def report_scheduling(res: dict) -> list[str]:
    return [
        f"Small sweep (7 runs of 200 disks): `--cores 1` {res['cores1_s']:.1f} s, `--cores 2` "
        f"{res['cores2_s']:.1f} s, speedup {res['speedup']:.2f}."
    ]


def report_studies(res: dict) -> list[str]:
    return [f"- `{cf}`: {sec / 60:.1f} min" for cf, sec in res.items()]


def report_laws(res: dict) -> list[str]:
    return [
        "Serial shear runs between walls at v = 1 (the workflow's input), about 1000 particles "
        "at the jammed end of each dimension; `relative`: throughput over the 2D linear "
        "springs' (the cost model's `RELATIVE_RATE`, `simulation/cost.py`).",
        "",
        *_table(
            ["contact law", "particles", "ν", "dt [τ]", "steps", "atom-steps/s", "relative"],
            [
                [
                    r["law"],
                    f"{r['n_flow']} {'disks' if r['dimension'] == 2 else 'spheres'}",
                    r["nu"],
                    f"{r['dt']:.3g}",
                    r["steps"],
                    f"{r['atom_steps_per_s']:.3g}",
                    f"{r['relative']:.2f}",
                ]
                for r in res["systems"]
            ],
        ),
    ]


REPORTS = {
    "parallel": report_parallel,
    "shear": report_shear,
    "analysis": report_analysis,
    "scheduling": report_scheduling,
    "laws": report_laws,
    "studies": report_studies,
}
