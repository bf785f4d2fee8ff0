"""The run-directory contract: file names, ``meta.json``, and the one atomic writer.

A run directory (``results/<study>/<protocol>/nu~<nu>/v~<v>/seed~<seed>/``) is
complete when it holds ``meta.json``: the simulation stages write it last,
so a directory without it is a run that did not finish and is never read.
``meta.json`` holds every parameter of the run (k_n, geometry, sampling,
wall speed, the names of its dumps); the analysis takes every number it needs
from there, never from defaults of its own.

Every file the project writes goes through :func:`atomic_write`: the data go
to a temporary file in the same directory, which is renamed over the target
only once it is complete, so a reader never sees half a file and a killed
writer leaves no half-written result.
"""

from __future__ import annotations

import contextlib
import json
import os
from pathlib import Path

from . import meta_schema

#: Written last by every stage: its presence marks a finished run.
META = "meta.json"
#: Per-atom dump of a shear or ramp run (gzip).
ATOMS_DUMP = "atoms.dump.gz"
#: Per-contact dump of a shear or ramp run (gzip).
CONTACTS_DUMP = "contacts.dump.gz"
#: Restart of a prepared packing.
PACKING_RESTART = "prepared.restart"
#: Per-atom snapshot of a prepared packing (gzip).
PACKING_SNAPSHOT = "prepared.atoms.gz"
#: Restart of the final state of a shear run (the start of the next rung of a ladder).
FINAL_RESTART = "final.restart"
#: LAMMPS log of the latest attempt.
LOG = "log.lammps"
#: Stress series of a response run (gzip text: step and the mean P_xx, P_yy, P_xy over each
#: row's interval, lammps_inputs/stress_series.lmp).
STRESS_SERIES = "stress.txt.gz"
#: Per-run results of the analysis pass (:mod:`analysis.runpass.per_run`): the cell-window table,
#: the system row, the energy histograms and moments, the velocity profile, the frames a
#: snapshot draws.
CELLS_TABLE = "cells.csv"
SYSTEM_TABLE = "system.csv"
HISTOGRAMS_TABLE = "energy_histograms.csv"
MOMENTS_TABLE = "energy_moments.csv"
PROFILE_TABLE = "velocity_profile.csv"
SNAPSHOT_DATA = "snapshot_frames.npz"
#: ... the per-block histograms of the velocity fluctuations and contact forces, and the
#: per-block power sums of those and of the energies (:mod:`analysis.runpass.fluctuations`).
FLUCTUATION_HISTOGRAMS_TABLE = "fluctuation_histograms.csv"
FLUCTUATION_MOMENTS_TABLE = "fluctuation_moments.csv"
#: ... and of a colour-field (response) run, its Einstein-relation estimates.
EINSTEIN_TABLE = "einstein.csv"
#: ... and its Green-Kubo estimate and sub-box number fluctuations
#: (:mod:`analysis.stats.green_kubo`, :mod:`analysis.study.density_fluctuations`).
GREEN_KUBO_TABLE = "green_kubo.csv"
DENSITY_TABLE = "density_fluctuations.csv"


class IncompleteRun(FileNotFoundError):
    """A run directory without ``meta.json``: the run did not finish."""


class CorruptRun(ValueError):
    """A run directory whose ``meta.json`` is not a JSON mapping."""


def read_meta(run_dir: str | Path) -> dict:
    """The ``meta.json`` of a finished run.

    Raises
    ------
    IncompleteRun
        If the run has no ``meta.json`` (it did not finish).
    """
    path = Path(run_dir) / META
    if not path.exists():
        raise IncompleteRun(f"{path}: no meta.json, the run did not finish")
    with open(path) as fh:
        try:
            meta = json.load(fh)
        except json.JSONDecodeError as exc:
            raise CorruptRun(
                f"{path}: not valid JSON ({exc}); rerun the run (snakemake --forcerun on it)"
            ) from None
    if not isinstance(meta, dict):
        raise CorruptRun(
            f"{path}: holds a {type(meta).__name__}, not a mapping of the run's parameters; "
            "rerun the run (snakemake --forcerun on it)"
        )
    return meta


@contextlib.contextmanager
def atomic_write(path: str | Path, mode: str = "w", **open_kwargs):
    """Open a temporary file beside ``path``; rename it to ``path`` when the block ends cleanly.

    The temporary file is created with ``open`` (so it gets the process umask's
    permissions, as any file the user writes, and group members on a shared
    cluster can read results), flushed and fsync'ed before the rename.  On an
    exception it is removed and ``path`` is left as it was.

    Parameters
    ----------
    path : path
        Target file; its directory is created.
    mode : str
        ``"w"`` (text) or ``"wb"`` (binary).
    **open_kwargs
        Passed to :func:`open` (e.g. ``newline=""``).

    Yields
    ------
    file object
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        with open(tmp, mode, **open_kwargs) as fh:
            yield fh
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def write_meta(run_dir: str | Path, meta: dict) -> dict:
    """Write a run's ``meta.json`` atomically, after checking the record the file will hold
    (``meta`` through JSON) against the schema (:func:`analysis.core.meta_schema.check`).

    Returns
    -------
    dict
        The record as written (and as :func:`read_meta` reads it back).

    Raises
    ------
    ValueError
        If the record does not follow the schema; nothing is written then.
    """
    path = Path(run_dir) / META
    record = json.loads(json.dumps(meta))
    meta_schema.check(record, str(path))
    write_json(path, record)
    return record


def write_json(path: str | Path, data) -> None:
    """Write ``data`` as indented, key-sorted JSON atomically."""
    with atomic_write(path) as fh:
        json.dump(data, fh, indent=2, sort_keys=True)
        fh.write("\n")
