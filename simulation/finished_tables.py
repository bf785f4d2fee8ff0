"""Command line: the sweep tables of the finished rungs of a study that is still running.

``python -m simulation.finished_tables results/<study> OUT --config CONFIG [CONFIG ...]``

A long study (a robustness ladder, a slow end) has no aggregate tables until its last rung
ends.  This analyses every finished sweep rung of the configs' plan (a ``meta.json`` and
both dumps; its ``system.csv`` if the workflow has not written one, with the study's
analysis settings) and
writes ``OUT/tables/sweep_runs.csv``, ``sweep.csv`` and ``sweep_fits.csv`` as the workflow's
``aggregate_sweeps`` would from those rungs alone, and ``OUT/config.json`` (the validated
config, every default filled in, as the workflow's ``study_config`` writes it), so that
``python -m simulation.reproduce OUT`` reports on them.  The system rows it computes go to
``OUT/runs/`` (reused when newer than the run's ``meta.json``); the study directory is only
read.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from analysis.core import rundir, tables
from analysis.runpass import per_run
from analysis.study import aggregate

from . import study
from .config import analysis_settings, load_config


def finished_system_rows(results: Path, out: Path, cfg: dict) -> list[Path]:
    """The ``system.csv`` of every finished sweep rung of the config's plan under ``results``
    (the workflow's, or one computed into ``out/runs/``), in the plan's order (the order the
    workflow aggregates them in)."""
    settings = analysis_settings(cfg)
    paths = []
    for planned in study.plan(cfg).sweeps:
        run = results / planned.path
        meta = run / rundir.META
        if not meta.exists():
            continue
        own = run / rundir.SYSTEM_TABLE
        if own.exists() and own.stat().st_mtime >= meta.stat().st_mtime:
            paths.append(own)
            continue
        computed = out / "runs" / planned.path / rundir.SYSTEM_TABLE
        if not computed.exists() or computed.stat().st_mtime < meta.stat().st_mtime:
            tables.write_table(per_run.analyze_run(run, settings)[1], computed)
        paths.append(computed)
    return paths


def main(argv=None) -> None:
    """Parse the command line, analyse the finished rungs, write the three sweep tables."""
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("results", type=Path, help="results/<study> of a running study")
    ap.add_argument("out", type=Path, help="where tables/ (and runs/) are written")
    ap.add_argument("--config", type=Path, nargs="+", required=True, help="the study's configs")
    args = ap.parse_args(argv)
    if not args.results.is_dir():
        raise SystemExit(f"simulation.finished_tables: {args.results}: no such directory")
    cfg = load_config(*args.config)
    systems = finished_system_rows(args.results, args.out, cfg)
    if not systems:
        raise SystemExit(f"simulation.finished_tables: {args.results}: no finished sweep rung")
    rows, sweep, fits = aggregate.sweeps([str(p) for p in systems], analysis_settings(cfg))
    for name, table in (("sweep_runs", rows), ("sweep", sweep), ("sweep_fits", fits)):
        tables.write_table(table, args.out / "tables" / f"{name}.csv")
    rundir.write_json(args.out / "config.json", cfg)
    print(f"{len(systems)} finished rungs: {args.out / 'tables'}")


if __name__ == "__main__":
    main()
