"""Which temperature is a temperature: the Einstein-relation T_E against T_k, T_g and T_m.

From the response runs' per-run tables (``einstein.csv`` and ``system.csv``, written by
the one pass, :mod:`analysis.tracers`) and the study's sweep table (``T_m``):

:func:`response_runs`
    One row per response run and selection of disks (``all``, ``light``, ``heavy``): the
    estimates with the run's parameters (``nu``, ``v_wall``, ``seed``,
    ``force_per_pressure``) and its system values (``P``, ``I``, ``T_k``, ``T_g``,
    ``E_e``), with the run's heat-flux Fourier shares.
:func:`effective_temperatures`
    One row per ``nu``, ``v_wall`` and selection: the seed means (errors ``s/sqrt(n)``
    over seeds; a single seed keeps its block error) at the reference amplitude (the
    smallest whose mobility is resolved),
    the linear-response check against each larger amplitude (``mu`` and ``D`` at ``f``
    and at the larger one agree within :data:`analysis.einstein.LINEAR_SIGMA` standard
    errors: a field that drives the disks apart raises ``D`` along it before it bends
    ``mu``; otherwise ``status`` is ``nonlinear`` and ``T_E_reported`` is NaN;
    ``unchecked`` where no other amplitude resolves the mobility, ``unresolved`` where none
    does), the sweep's ``T_m`` at that ``nu`` and ``v_wall`` where the study has one, and
    the ratios of ``T_E`` to each candidate temperature and to the pressure scale
    ``P d_m^2``.

Units: temperatures [m_d (d_m/tau)^2], ``P`` [m_d/tau^2], ``d_m = 1``.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from . import einstein, rundir
from .runmeta import RunMeta
from .tables import read_table

#: System values of the response run copied beside its estimates.
SYSTEM_COLUMNS = (
    "P",
    "I",
    "mu_eff",
    "T_k",
    "T_g",
    "T_e",
    "E_e",
    "U",
    "fourier_share_T_g",
    "fourier_share_T_k",
)
#: Estimates averaged over seeds in :func:`effective_temperatures`.
SEED_MEANS = ("D", "mu", "T_E", "T_slope", "T_ky", "T_k2", *SYSTEM_COLUMNS)
#: Candidate temperatures T_E is compared with (ratio columns ``T_E_over_<name>``).
CANDIDATES = ("T_k2", "T_ky", "T_k", "T_g", "T_m")


def response_runs(run_dirs) -> pd.DataFrame:
    """The per-run Einstein estimates of the response runs, labelled with their parameters.

    Parameters
    ----------
    run_dirs : sequence of path
        Analysed response runs (their ``meta.json``, ``einstein.csv`` and ``system.csv``).
    """
    rows = []
    for run_dir in map(Path, run_dirs):
        meta = RunMeta.read(run_dir)
        est = read_table(run_dir / rundir.EINSTEIN_TABLE)
        system = read_table(run_dir / rundir.SYSTEM_TABLE).iloc[0]
        labels = {"nu": meta.nu, "v_wall": meta.v_wall, "seed": meta.seed}
        for q in SYSTEM_COLUMNS:
            labels[q] = float(system[q]) if q in system else np.nan
        labels["strain_analysed"] = float(system["strain_analysed"])
        rows.append(est.assign(**labels))
    return pd.concat(rows, ignore_index=True) if rows else pd.DataFrame()


def _seed_mean(grp: pd.DataFrame, q: str) -> tuple[float, float]:
    errors = grp[f"{q}_err"] if f"{q}_err" in grp else None
    return einstein.combine_seeds(grp[q], errors)


def effective_temperatures(runs: pd.DataFrame, sweep: pd.DataFrame) -> pd.DataFrame:
    """Seed means of the estimates at the smallest force, the linear-response verdict and
    the comparison with the candidate temperatures (module docstring).

    Parameters
    ----------
    runs : DataFrame
        :func:`response_runs`.
    sweep : DataFrame
        The study's sweep table (``nu, v_wall, T_m, T_m_err``); may be empty.
    """
    if runs.empty:
        return pd.DataFrame()
    out = []
    keys = [runs["nu"].round(6), runs["v_wall"], runs["species"]]
    for (nu, v, species), grp in runs.groupby(keys, sort=True):
        forces = sorted(grp["force_per_pressure"].unique())
        at = {f: grp[grp["force_per_pressure"] == f] for f in forces}
        # the reference: the smallest amplitude whose mobility is resolved (else the smallest)
        resolved = [f for f in forces if np.isfinite(_seed_mean(at[f], "T_E")[0])]
        reference = resolved[0] if resolved else forces[0]
        ref = at[reference]
        row = {"nu": nu, "v_wall": v, "species": species, "n_seeds": int(ref["seed"].nunique())}
        row["force_per_pressure"] = reference
        for q in SEED_MEANS:
            row[q], row[f"{q}_err"] = _seed_mean(ref, q)
        row["status"] = "unchecked" if resolved else "unresolved"
        for f in forces:
            if f == reference:
                continue
            mu_f, mu_f_err = _seed_mean(at[f], "mu")
            checked = abs(mu_f) >= einstein.RESOLVE_SIGMA * mu_f_err  # a resolved comparison
            for q in ("mu", "D"):
                value, err = _seed_mean(at[f], q)
                agrees, z = einstein.linear_response(row[q], row[f"{q}_err"], value, err)
                row[f"{q}_at_{f:g}"], row[f"{q}_at_{f:g}_err"] = value, err
                row[f"z_{q}_at_{f:g}"] = z
                if resolved and checked:
                    if not agrees:
                        row["status"] = "nonlinear"
                    elif row["status"] == "unchecked":
                        row["status"] = "ok"
        row["T_m"] = row["T_m_err"] = np.nan
        if not sweep.empty and "T_m" in sweep:
            at = sweep[np.isclose(sweep["nu"], nu) & np.isclose(sweep["v_wall"], v)]
            if len(at):
                row["T_m"], row["T_m_err"] = float(at["T_m"].iloc[0]), float(at["T_m_err"].iloc[0])
        T_E = row["T_E"] if row["status"] == "ok" else np.nan
        row["T_E_reported"] = T_E
        for name in CANDIDATES:
            row[f"T_E_over_{name}"] = T_E / row[name] if row[name] else np.nan
        row["T_E_over_P"] = T_E / row["P"] if row["P"] else np.nan
        out.append(row)
    return pd.DataFrame(out)
