"""A study's aggregate tables, each read from disk at most once.

:class:`StudyTables` stands for one ``results/<study>`` directory: each table
the workflow's aggregate rules wrote under ``tables/`` is read the first time
it is asked for and kept, so the reproduction numbers
(:mod:`analysis.study.claims`), which use the same few tables over and over, read
each file once per report.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from pathlib import Path

import pandas as pd

from ..core import tables

#: Where a study keeps its ramp runs' cell tables (relative to results/<study>).
RAMP_CELLS_GLOB = "ramp/*/*/seed~*/cells.csv"

#: Decimals a volume fraction is compared with: the packings of different seeds hit the same
#: nu only to round-off, and averages over seeds differ in the last digits.
NU_DECIMALS = 4


def nominal_nu(df: pd.DataFrame) -> pd.Series:
    """The nominal volume fraction of each row of a table.

    Parameters
    ----------
    df : DataFrame
        A table with a column ``nu``.

    Returns
    -------
    Series
        ``nu`` rounded to :data:`NU_DECIMALS`.
    """
    return df["nu"].round(NU_DECIMALS)


@dataclass(frozen=True)
class StudyTables:
    """The tables of one study, read lazily and kept.

    A table the study has not written (or left empty) is an empty DataFrame,
    so a study without sweeps or ramps still gets a report.  The frames are
    shared by every caller: treat them as read-only.

    Parameters
    ----------
    results : Path
        The study's results directory, ``results/<study>``.
    """

    results: Path

    def __post_init__(self) -> None:
        object.__setattr__(self, "results", Path(self.results))

    @property
    def name(self) -> str:
        """The study's name (its directory's)."""
        return self.results.name

    def path(self, name: str) -> Path:
        """The file of the aggregate table ``name`` (``tables/<name>.csv``)."""
        return self.results / "tables" / f"{name}.csv"

    def read(self, name: str) -> pd.DataFrame:
        """The aggregate table ``name`` read from disk (not kept; the properties keep theirs).

        Parameters
        ----------
        name : str
            Basename under ``tables/``, e.g. ``"sweep_runs"``.

        Returns
        -------
        DataFrame
            The table; empty if the file is missing or holds no columns.
        """
        path = self.path(name)
        # an empty file or a lone newline (a table without columns) reads as an empty frame too
        return tables.read_table(path) if path.exists() else pd.DataFrame()

    @cached_property
    def steady_runs(self) -> pd.DataFrame:
        """System row of every steady run (``steady_runs.csv``)."""
        return self.read("steady_runs")

    @cached_property
    def sweep_runs(self) -> pd.DataFrame:
        """System row of every sweep run, one per speed and seed (``sweep_runs.csv``)."""
        return self.read("sweep_runs")

    @cached_property
    def sweep(self) -> pd.DataFrame:
        """Seed-mean sweep values per nu and speed (``sweep.csv``)."""
        return self.read("sweep")

    @cached_property
    def sweep_fits(self) -> pd.DataFrame:
        """The power-law and ln v fits per nu (``sweep_fits.csv``)."""
        return self.read("sweep_fits")

    @cached_property
    def ramp_profiles(self) -> pd.DataFrame:
        """The ramp's cell profiles per nu bin (``ramp_profiles.csv``)."""
        return self.read("ramp_profiles")

    @cached_property
    def all_runs(self) -> pd.DataFrame:
        """System rows of every steady and sweep run (``protocol`` tells them apart)."""
        frames = [f for f in (self.steady_runs, self.sweep_runs) if not f.empty]
        return pd.concat(frames, ignore_index=True) if frames else pd.DataFrame()

    @cached_property
    def ramp_timeseries(self) -> pd.DataFrame:
        """Every ramp run's per-window system values, with its ``v_wall`` and ``seed``
        (``ramp_timeseries.csv``)."""
        return self.read("ramp_timeseries")

    @cached_property
    def ramp_cells(self) -> pd.DataFrame:
        """The cell table of the study's alphabetically first ramp run (empty if it has none):
        the ramp of studies that kept one speed, for :func:`analysis.study.claims.crossover_nu`
        where ``ramp_timeseries.csv`` is missing."""
        paths = sorted(self.results.glob(RAMP_CELLS_GLOB))
        return tables.read_table(paths[0]) if paths else pd.DataFrame()


def finished_study(results: str | Path) -> StudyTables:
    """The tables of a finished study (``results/<study>`` or ``docs/results/<study>``).

    Raises
    ------
    FileNotFoundError
        If the directory has no ``tables/`` (the study has not finished).
    """
    study = StudyTables(Path(results))
    if not (study.results / "tables").is_dir():
        raise FileNotFoundError(f"{study.results}: no tables/ (not a finished study)")
    return study
