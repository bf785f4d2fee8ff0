"""The analysis of a run as the workflow does it: one pass over its dumps, every per-run result.

:func:`analyze` streams a run's dumps once (:func:`analysis.runpass.stream.run_pass`) with the
observers of :data:`OBSERVERS`, and :func:`write_results` writes their outputs beside the
dumps.  Each observer declares its files (:class:`analysis.runpass.stream.WrittenObserver`):

- :class:`analysis.runpass.summary.SystemTable`: ``cells.csv``, the cell-window table, and
  ``system.csv``, the system row (:func:`analysis.runpass.summary.system_summary`);
- :class:`analysis.runpass.histograms.EnergyHistograms`: ``energy_histograms.csv`` and
  ``energy_moments.csv``, per-particle energy histograms and their moments;
- :class:`analysis.runpass.profiles.VelocityProfile`: ``velocity_profile.csv``, the mean flow
  per strip;
- :class:`analysis.runpass.snapshot_data.SnapshotFrames`: ``snapshot_frames.npz``, the frames a
  snapshot draws;
- :class:`analysis.runpass.fluctuations.FluctuationHistograms`: ``fluctuation_histograms.csv`` and
  ``fluctuation_moments.csv``, per-block histograms of the velocity fluctuations and
  contact forces, and power sums;
- :class:`analysis.runpass.tracers.TracerResponse`, of a colour-field (response) run only:
  ``einstein.csv``, the Einstein-relation temperature and the kinetic temperatures per species.

A new per-run observable is its observer's module and one line in :data:`OBSERVERS`; the
analysis rules' outputs (:func:`output_files`) follow, and the dumps are still read once.
:func:`analyze_run` is the same pass with the cell table alone (the two tables
``cells.csv`` and ``system.csv``), for a notebook or a re-analysis with other settings.
From the shell: ``python -m analysis.runpass.per_run <run_dir> [<run_dir> ...]`` analyses finished
runs with the default settings.
"""

from __future__ import annotations

import sys
from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from ..core.runmeta import RunMeta
from ..core.settings import AnalysisSettings
from ..core.tables import write_table
from . import stream
from .fluctuations import FluctuationHistograms
from .histograms import EnergyHistograms
from .profiles import VelocityProfile
from .snapshot_data import SnapshotFrames, save_snapshots
from .summary import SystemTable, system_summary
from .tracers import TracerResponse
from .windows import CellTable

#: The observers of the workflow's per-run pass, in the order they see each window.
OBSERVERS: tuple[type[stream.WrittenObserver], ...] = (
    SystemTable,
    EnergyHistograms,
    VelocityProfile,
    SnapshotFrames,
    FluctuationHistograms,
    TracerResponse,
)


def _write(result, path: Path) -> None:
    """Write one output: snapshot frames as ``.npz``, any other as a CSV table."""
    if path.suffix == ".npz":
        save_snapshots(path, result)
    else:
        write_table(result, path)


def observers_of(protocol: str) -> tuple[type[stream.WrittenObserver], ...]:
    """The observers of :data:`OBSERVERS` that a run of ``protocol`` (``meta.json``) has."""
    return tuple(o for o in OBSERVERS if o.applies_to(protocol))


def output_files(protocol: str) -> dict[str, str]:
    """Output key -> file name of every per-run result of a run of ``protocol``: what
    :func:`write_results` writes and the analysis rules declare."""
    files: dict[str, str] = {}
    for observer in observers_of(protocol):
        clash = set(files) & set(observer.files)
        if clash:
            raise ValueError(f"{observer.__name__} declares output keys {sorted(clash)} twice")
        files.update(observer.files)
    return files


@dataclass(frozen=True)
class RunResults:
    """Every per-run result of the one pass, keyed as :func:`output_files`.

    Attributes
    ----------
    meta : RunMeta
        The run.
    outputs : dict
        Output key -> result: a DataFrame, or for ``snapshots`` the first and last analysed
        frame (:meth:`analysis.runpass.snapshot_data.SnapshotFrames.result`).
        ``results[key]`` reads one.
    files : dict
        Output key -> file name in the run directory.
    """

    meta: RunMeta
    outputs: dict[str, object]
    files: dict[str, str]

    def __getitem__(self, key: str):
        return self.outputs[key]


def analyze(
    run_dir: str | Path, settings: AnalysisSettings | dict | None = None, backend: str = "numpy"
) -> RunResults:
    """Every per-run result of a finished run, from one pass over its dumps.

    Parameters
    ----------
    run_dir : path
        Run directory with ``meta.json`` and both dumps.
    settings : AnalysisSettings or dict, optional
        The analysis settings (:class:`analysis.core.settings.AnalysisSettings`).
    backend : {"numpy", "mdanalysis"}
        Per-atom dump parser (identical results).

    Raises
    ------
    analysis.dumps.dumpformat.DumpError
        On truncated or inconsistent dumps.
    """
    layout = RunMeta.read(run_dir).layout(settings)
    observers = [cls(layout) for cls in observers_of(layout.meta.protocol)]
    results = stream.run_pass(layout, observers, backend)
    outputs: dict[str, object] = {}
    for observer in observers:
        outputs.update(observer.outputs(results[observer.name]))
    return RunResults(layout.meta, outputs, output_files(layout.meta.protocol))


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
        :data:`analysis.frame.energies.STAT_COLUMNS`, the mechanics
        (:data:`analysis.runpass.windows.MECHANICS_COLUMNS`,
        :data:`analysis.runpass.windows.WINDOW_MECHANICS`)
        and the heat fluxes (:data:`analysis.frame.heat.FLUX_COLUMNS`).
    system_df : DataFrame
        One row: see :func:`analysis.runpass.summary.system_summary`.

    Raises
    ------
    analysis.dumps.dumpformat.DumpError
        On truncated or inconsistent dumps.
    """
    return cells_and_system(RunMeta.read(run_dir), settings, backend)


def cells_and_system(
    meta: RunMeta, settings: AnalysisSettings | dict | None = None, backend: str = "numpy"
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """:func:`analyze_run` of a run described by ``meta`` (read or not from its meta.json:
    a run continued to a power target checks its dumps before its meta.json exists)."""
    layout = meta.layout(settings)
    cells_df = stream.run_pass(layout, [CellTable(layout)], backend)[CellTable.name]
    return cells_df, system_summary(cells_df, layout.meta, layout.settings)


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
        The path written for each result (keys of :func:`output_files`).
    """
    out_dir = Path(results.meta.run_dir if out_dir is None else out_dir)
    paths = {key: out_dir / name for key, name in results.files.items()}
    for key, path in paths.items():
        _write(results[key], path)
    return paths


def main(argv: list[str]) -> int:
    """``python -m analysis.runpass.per_run <run_dir> ...``: analyse runs with the default
    settings."""
    if not argv:
        print(__doc__.split("\n\n")[0], file=sys.stderr)
        usage = "usage: python -m analysis.runpass.per_run <run_dir> [<run_dir> ...]"
        print(usage, file=sys.stderr)
        return 2
    for run_dir in argv:
        results = analyze(run_dir)
        write_results(results)
        row = results["system"].iloc[0]
        print(f"{run_dir}: {int(row['n_windows'])} windows, T_k={row['T_k']:.4g} U={row['U']:.4g}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
