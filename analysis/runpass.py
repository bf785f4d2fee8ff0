"""The analysis of a run as the workflow does it: one pass over its dumps, every per-run result.

:func:`analyze` streams a run's dumps once (:func:`analysis.stream.run_pass`)
with the observers of every per-run result the workflow uses, and
:func:`write_results` writes them beside the dumps (names in
:mod:`analysis.rundir`):

- ``cells.csv``: the cell-window table (:class:`analysis.windows.CellTable`);
- ``system.csv``: the system row (:func:`analysis.summary.system_summary`);
- ``energy_histograms.csv``, ``energy_moments.csv``: per-particle energy histograms and
  their moments (:class:`analysis.histograms.EnergyHistograms`);
- ``velocity_profile.csv``: the mean flow per strip (:class:`analysis.profiles.VelocityProfile`);
- ``snapshot_frames.npz``: the frames a snapshot draws
  (:class:`analysis.snapshot_data.SnapshotFrames`);
- ``fluctuation_histograms.csv``, ``fluctuation_moments.csv``: per-block histograms of the
  velocity fluctuations and contact forces, and power sums
  (:class:`analysis.fluctuations.FluctuationHistograms`);
- ``einstein.csv``, of a colour-field (response) run only: the Einstein-relation
  temperature and the kinetic temperatures per species (:class:`analysis.tracers.TracerResponse`).

A new per-run observable is one more observer here; the dumps are still read
once.  :func:`analyze_run` is the same pass with the cell table alone (the two
tables ``cells.csv`` and ``system.csv``), for a notebook or a re-analysis with
other settings.  From the shell: ``python -m analysis.runpass <run_dir> [<run_dir> ...]``
analyses finished runs with the default settings.
"""

from __future__ import annotations

import sys
from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from . import rundir, stream
from .fluctuations import FluctuationHistograms
from .histograms import EnergyHistograms
from .profiles import VelocityProfile
from .runmeta import RunMeta
from .settings import AnalysisSettings
from .snapshot_data import SnapshotFrames, save_snapshots
from .summary import system_summary
from .tables import write_table
from .tracers import TracerResponse
from .windows import CellTable


@dataclass(frozen=True)
class RunResults:
    """Every per-run result of the one pass.

    Attributes
    ----------
    meta : RunMeta
        The run.
    cells, system : DataFrame
        Cell-window table and system row.
    histograms, moments : DataFrame
        Per-particle energy histograms and moments over the analysed windows.
    profile : DataFrame
        Mean flow velocity per strip over the analysed windows.
    snapshots : dict
        The first and last analysed frame, both colour quantities
        (:meth:`analysis.snapshot_data.SnapshotFrames.result`).
    fluctuation_histograms, fluctuation_moments : DataFrame
        Per-block histograms of ``u', v', f_n`` and power sums over the analysed windows.
    einstein : DataFrame or None
        The Einstein-relation estimates of a response run (None for any other run).
    """

    meta: RunMeta
    cells: pd.DataFrame
    system: pd.DataFrame
    histograms: pd.DataFrame
    moments: pd.DataFrame
    profile: pd.DataFrame
    snapshots: dict
    fluctuation_histograms: pd.DataFrame
    fluctuation_moments: pd.DataFrame
    einstein: pd.DataFrame | None = None


def analyze(
    run_dir: str | Path, settings: AnalysisSettings | dict | None = None, backend: str = "numpy"
) -> RunResults:
    """Every per-run result of a finished run, from one pass over its dumps.

    Parameters
    ----------
    run_dir : path
        Run directory with ``meta.json`` and both dumps.
    settings : AnalysisSettings or dict, optional
        The analysis settings (:class:`analysis.settings.AnalysisSettings`).
    backend : {"numpy", "mdanalysis"}
        Per-atom dump parser (identical results).

    Raises
    ------
    analysis.readers.DumpError
        On truncated or inconsistent dumps.
    """
    layout = RunMeta.read(run_dir).layout(settings)
    observers = [
        CellTable(layout),
        EnergyHistograms(layout),
        VelocityProfile(layout),
        SnapshotFrames(layout),
        FluctuationHistograms(layout),
    ]
    if layout.meta.response is not None:
        observers.append(TracerResponse(layout))
    cells, (hist, moments), profile, snaps, fluct, *response = stream.run_pass(
        layout, observers, backend
    )
    system = system_summary(cells, layout.meta, layout.settings)
    einstein = response[0] if response else None
    return RunResults(
        layout.meta, cells, system, hist, moments, profile, snaps, *fluct, einstein=einstein
    )


def analyze_run(
    run_dir: str | Path, settings: AnalysisSettings | dict | None = None, backend: str = "numpy"
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Cell-window table and system row of one finished run (one pass, the cell table only).

    Parameters
    ----------
    run_dir : path
        Run directory with ``meta.json`` and both dumps.
    settings : AnalysisSettings or dict, optional
        Used here: ``cell_width`` [d_m], ``x_bins``, ``window_frames`` (N_t),
        ``transient_fraction`` (leading fraction of frames dropped for
        steady/sweep; a ramp keeps all frames), ``beta``, ``du2``.
    backend : {"numpy", "mdanalysis"}
        Per-atom dump parser (identical results).

    Returns
    -------
    cells_df : DataFrame
        One row per cell x window: ``window, t_start, t_end`` [tau],
        ``strain`` (at the window centre), ``nu``, ``H`` [d_m] (window means),
        ``cell, x_bin``, ``y_lo, y_hi`` [d_m above the bottom wall's inner
        edge, from the window-mean H], ``v_wall``, ``transient``, then
        :data:`analysis.energies.STAT_COLUMNS`, the mechanics
        (:data:`analysis.windows.MECHANICS_COLUMNS`, :data:`analysis.windows.WINDOW_MECHANICS`)
        and the heat fluxes (:data:`analysis.heat.FLUX_COLUMNS`).
    system_df : DataFrame
        One row: see :func:`analysis.summary.system_summary`.

    Raises
    ------
    analysis.readers.DumpError
        On truncated or inconsistent dumps.
    """
    return cells_and_system(RunMeta.read(run_dir), settings, backend)


def cells_and_system(
    meta: RunMeta, settings: AnalysisSettings | dict | None = None, backend: str = "numpy"
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """:func:`analyze_run` of a run described by ``meta`` (read or not from its meta.json:
    a run continued to a power target checks its dumps before its meta.json exists)."""
    layout = meta.layout(settings)
    (cells_df,) = stream.run_pass(layout, [CellTable(layout)], backend)
    return cells_df, system_summary(cells_df, layout.meta, layout.settings)


#: Where :func:`write_results` puts each result, by attribute of :class:`RunResults`.
RESULT_FILES = {
    "cells": rundir.CELLS_TABLE,
    "system": rundir.SYSTEM_TABLE,
    "histograms": rundir.HISTOGRAMS_TABLE,
    "moments": rundir.MOMENTS_TABLE,
    "profile": rundir.PROFILE_TABLE,
    "snapshots": rundir.SNAPSHOT_DATA,
    "fluctuation_histograms": rundir.FLUCTUATION_HISTOGRAMS_TABLE,
    "fluctuation_moments": rundir.FLUCTUATION_MOMENTS_TABLE,
    "einstein": rundir.EINSTEIN_TABLE,
}


def write_results(results: RunResults, out_dir: str | Path | None = None) -> dict[str, Path]:
    """Write every result of :func:`analyze` (atomically, each file whole or not at all).

    Parameters
    ----------
    results : RunResults
    out_dir : path, optional
        Where to write (default: the run directory).

    Returns
    -------
    dict
        The path written for each result (keys of :data:`RESULT_FILES`; ``einstein``
        for a response run only).
    """
    out_dir = Path(results.meta.run_dir if out_dir is None else out_dir)
    paths = {
        key: out_dir / name
        for key, name in RESULT_FILES.items()
        if getattr(results, key) is not None  # einstein.csv: response runs only
    }
    for key, path in paths.items():
        if key == "snapshots":
            save_snapshots(path, results.snapshots)
        else:
            write_table(getattr(results, key), path)
    return paths


def main(argv: list[str]) -> int:
    """``python -m analysis.runpass <run_dir> ...``: analyse runs with the default settings."""
    if not argv:
        print(__doc__.split("\n\n")[0], file=sys.stderr)
        print("usage: python -m analysis.runpass <run_dir> [<run_dir> ...]", file=sys.stderr)
        return 2
    for run_dir in argv:
        results = analyze(run_dir)
        write_results(results)
        row = results.system.iloc[0]
        print(f"{run_dir}: {int(row['n_windows'])} windows, T_k={row['T_k']:.4g} U={row['U']:.4g}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
