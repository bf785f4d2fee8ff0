"""The cell-window table of a run: one row per cell x window.

:class:`CellTable` is the observer of the one pass (:func:`analysis.runpass.stream.run_pass`)
that turns each window's frames into the rows of ``cells.csv``: the cell-window
energies and temperatures (:mod:`analysis.frame.energies`), the stress, shear rate,
inertial number and dissipation per cell, the window's wall loads and energy
budget (:func:`window_mechanics`), and the heat fluxes (:mod:`analysis.frame.heat`).

Energies are per particle in ``m_d (d_m/tau)^2``, lengths in ``d_m``, times in
``tau``; nothing is scaled by ``v^2`` here (figures do that).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from ..core import rundir
from ..core.dimension import grain_measure
from ..core.runmeta import RunLayout
from ..frame import budget, comoving, energies, heat
from ..frame import stress as stress_
from . import stream
from .stream import Window, WrittenObserver

#: Window-identifying columns of the cells table.
WINDOW_COLUMNS = ("window", "t_start", "t_end", "strain", "nu", "H")


#: Per-cell mechanics columns of the cells table (:func:`window_mechanics`).
MECHANICS_COLUMNS = (
    "vx_mean",
    "sigma_xx",
    "sigma_yy",
    "sigma_xy",
    "sigma_yx",
    "P",
    "mu_eff",
    "gamma_dot",
    "I",
    "Gamma",
)
#: Window-level mechanics of the whole system (the same in each of the window's rows):
#: wall loads, the energy budget's frame means, the system's contact virial (frame mean),
#: the energy at the window's first and last frame, the wall shear rate and grain density.
#: ``W_zz`` is there in 3D runs only (as ``sigma_zz`` among the cell columns).
WINDOW_MECHANICS = (
    *stress_.WALL_LOAD_KEYS,
    *(k for k in budget.BUDGET_KEYS if k != "E_total"),
    "E_total_first",
    "E_total_last",
    *(f"W_{c}" for c in stress_.COMPONENTS_3D),
    "gamma_dot_wall",
    "rho_grain",
)


def window_mechanics(window: Window, v_wall: float) -> dict:
    """Stress, shear rate, inertial number and dissipation per cell, and the window's
    system mechanics (:data:`MECHANICS_COLUMNS`, :data:`WINDOW_MECHANICS`).

    The stress is the time average over the window's frames of each frame's
    cell stress (kinetic part about the cell-window mean flow, contact part
    from the branch pieces in the cell; :mod:`analysis.frame.stress`).  ``Gamma`` is
    the dissipation rate per area [m_d/tau^3], ``gamma_dot`` the derivative of
    the cell-window mean ``vx`` across the strips [1/tau] (NaN with one strip).

    3D runs: the cells' measure is their volume, the stress gains ``sigma_zz`` (and the
    system virial ``W_zz``), ``P`` is a third of the trace and the grain density is mass
    over sphere volume (:mod:`analysis.frame.stress`).
    """
    buf, cat, grid = window.frames, window.samples, window.layout.grid
    dim = window.layout.meta.dimension
    n_t, n_cells = len(buf), grid.n_cells
    area = np.array([f.cell_area for f in buf])
    cell, mass = cat["cell"], cat["mass"]
    flow_args = (cell, mass, cat["radius"], cat["vx"], cat["vy"], cat["omegaz"])
    u, v, _ = window.comoving
    w = None if dim == 2 else window.comoving_3d[0]
    inv_area = 1.0 / area[cat["frame"]]
    kinetic = stress_.kinetic_stress_sums(cell, mass * inv_area, u, v, n_cells, w=w) / n_t
    contact = sum(f.virial_cells / f.cell_area for f in buf) / n_t
    comps = stress_.components(dim)
    sigma = {f"sigma_{c}": kinetic[:, k] + contact[:, k] for k, c in enumerate(comps)}
    m_cell = np.bincount(cell, weights=mass, minlength=n_cells)
    # the mean flow T_k is taken about; NaN (not 0) in a cell without disks
    vx_mean = np.where(m_cell > 0, comoving.cell_mean_flow(*flow_args, n_cells=n_cells)[0], np.nan)
    with np.errstate(invalid="ignore", divide="ignore"):
        grains = grain_measure(cat["radius"], dim)
        rho = m_cell / np.bincount(cell, weights=grains, minlength=n_cells)
    H = window.H
    profile = vx_mean.reshape(grid.n_y, grid.n_x)
    gamma_dot = (
        np.gradient(profile, H / grid.n_y, axis=0).ravel()
        if grid.n_y > 1
        else np.full(n_cells, np.nan)
    )
    P = stress_.pressure(sigma["sigma_xx"], sigma["sigma_yy"], sigma.get("sigma_zz"))
    per_cell = {
        "vx_mean": vx_mean,
        **sigma,
        "P": P,
        "mu_eff": stress_.effective_friction(sigma["sigma_xy"], sigma["sigma_yy"]),
        "gamma_dot": gamma_dot,
        "I": stress_.inertial_number(gamma_dot, P, rho),
        "Gamma": sum(f.dissipation_cells / f.cell_area for f in buf) / n_t,
    }
    frame_keys = [k for k in buf[0].frame_values if k != "E_total"]
    whole = {k: float(np.mean([f.frame_values[k] for f in buf])) for k in frame_keys}
    virial = np.mean([f.virial_system for f in buf], axis=0)
    whole |= {f"W_{c}": float(virial[k]) for k, c in enumerate(comps)}
    whole["E_total_first"] = buf[0].frame_values["E_total"]
    whole["E_total_last"] = buf[-1].frame_values["E_total"]
    whole["gamma_dot_wall"] = v_wall / H
    whole["rho_grain"] = float(mass.sum() / np.sum(grains))
    return per_cell | whole


def window_rows(window: Window, law, beta: float, v_wall: float) -> dict:
    """Cell rows of one window (columns of the cells table of
    :func:`analysis.runpass.per_run.analyze_run`)."""
    buf, cat, grid = window.frames, window.samples, window.layout.grid
    args = [cat[name] for name in (*stream.SAMPLE_ARRAYS, "inst_sample", "inst_x")]
    laws = {"law": law, "inst_pair": cat["inst_pair"]}
    laws |= window.three_d  # the 3D components (none in 2D)
    stats = energies.cell_window_stats(
        *args, n_frames=len(buf), n_cells=grid.n_cells, beta=beta, inst_e_t=cat["inst_e_t"], **laws
    )
    whole = energies.system_window_stats(
        cat["frame"], *args, n_frames=len(buf), n_cells=grid.n_cells, **laws
    )
    H = window.H
    strip, x_bin = grid.strip_and_bin(np.arange(grid.n_cells))
    y_lo, y_hi = grid.y_bounds(H)
    mid = 0.5 * (buf[0].time + buf[-1].time)
    # strain at the window centre, interpolated between the frames around it
    strain_mid = float(np.interp(mid, [f.time for f in buf], [f.strain for f in buf]))
    return {
        "window": np.full(grid.n_cells, window.index),
        "t_start": buf[0].time,
        "t_end": buf[-1].time,
        "strain": strain_mid,
        "nu": float(np.mean([f.nu for f in buf])),
        "H": H,
        "cell": strip,
        "x_bin": x_bin,
        "y_lo": y_lo[strip],
        "y_hi": y_hi[strip],
        **stats,
        **window_mechanics(window, v_wall),
        **heat.window_fluxes(window, law),
        **whole,
    }


class CellTable(WrittenObserver):
    """Observer of the one pass: the run's cell-window table (``cells.csv``).

    Every window is taken, the transient ones too (flagged in the ``transient``
    column), so the approach to the steady state stays visible.

    Parameters
    ----------
    layout : RunLayout
        The run's cells and windows; ``beta`` from its settings.
    """

    name = "cells"
    files = {"cells": rundir.CELLS_TABLE}
    transient = True

    def __init__(self, layout: RunLayout):
        self.layout = layout
        self._rows: list[pd.DataFrame] = []

    def observe(self, window: Window) -> None:
        meta = self.layout.meta
        rows = window_rows(window, meta.contact, self.layout.beta, meta.v_wall)
        self._rows.append(pd.DataFrame(rows))

    def result(self) -> pd.DataFrame:
        """One row per cell x window (:func:`analysis.runpass.per_run.analyze_run`)."""
        meta = self.layout.meta
        cells_df = pd.concat(self._rows, ignore_index=True)
        cells_df.insert(6, "v_wall", meta.v_wall)
        cells_df.insert(7, "transient", cells_df["window"] < self.layout.n_transient)
        return cells_df
