"""The CSV format of every table the project writes: :func:`write_table`, :func:`read_table`.

The tables themselves are made elsewhere: per run by the one pass
(:mod:`analysis.runpass.per_run`), across runs by :mod:`analysis.study.aggregate` and
:mod:`analysis.study.distributions`.
"""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from . import rundir


def write_table(df: pd.DataFrame, path: str | Path) -> None:
    """Write a table as CSV atomically (temporary file in the same directory, then rename).

    Floats are written as their shortest round-trip repr (pandas' default) and
    pandas >= 3 parses them exactly, so a table read back is the table written
    (tested).
    """
    with rundir.atomic_write(path, newline="") as fh:
        df.to_csv(fh, index=False)


def read_table(path: str | Path) -> pd.DataFrame:
    """Read a table written by :func:`write_table` (an empty table, e.g. of a study with no
    steady runs, reads back as an empty frame)."""
    try:
        return pd.read_csv(path)
    except pd.errors.EmptyDataError:
        return pd.DataFrame()


def concat_tables(paths) -> pd.DataFrame:
    """The tables at ``paths`` (:func:`read_table`) one after the other, in the order given
    (an empty frame for none)."""
    frames = [read_table(p) for p in paths]
    frames = [f for f in frames if not f.empty]
    return pd.concat(frames, ignore_index=True) if frames else pd.DataFrame()
