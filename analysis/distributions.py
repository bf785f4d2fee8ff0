"""Distributions of per-particle energies across a study's runs.

Each run's histograms and moments are accumulated in its one pass
(:class:`analysis.histograms.EnergyHistograms`) and written beside its other
tables (:data:`analysis.rundir.HISTOGRAMS_TABLE`, :data:`analysis.rundir.MOMENTS_TABLE`);
this module gathers them into the study's tables, each row labelled with its
run's ``nu``, ``v_wall`` and ``seed``.  Nothing here reads a dump.
"""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from . import rundir
from .runmeta import RunMeta
from .tables import read_table

#: Names of the two per-particle energies in the distribution table.
ENERGY_KINDS = {"e_kin": "kinetic", "e_el": "elastic"}


def _labels(meta: RunMeta) -> dict:
    return {"nu": meta.nu, "v_wall": meta.v_wall, "seed": meta.seed}


def energy_distribution_table(run_dirs) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Histograms and moments of per-particle energies of each run, labelled by its parameters.

    Parameters
    ----------
    run_dirs : sequence of path
        Analysed runs (their ``meta.json`` and per-run histogram and moment tables).

    Returns
    -------
    hist : DataFrame
        The runs' histograms (``quantity, bin_lo, bin_hi, count, pdf``) with ``kind``
        (``kinetic`` or ``elastic``), ``nu, v_wall, seed``.
    moments : DataFrame
        The runs' moments (:meth:`analysis.histograms.EnergyHistograms.result`) with
        ``nu, v_wall, seed``.
    """
    hists, moments = [], []
    for run_dir in map(Path, run_dirs):
        labels = _labels(RunMeta.read(run_dir))
        hist = read_table(run_dir / rundir.HISTOGRAMS_TABLE)
        hists.append(hist.assign(kind=hist["quantity"].map(ENERGY_KINDS), **labels))
        moments.append(read_table(run_dir / rundir.MOMENTS_TABLE).assign(**labels))
    if not hists:
        return pd.DataFrame(), pd.DataFrame()
    return pd.concat(hists, ignore_index=True), pd.concat(moments, ignore_index=True)
