"""Run tables: one row per cell x window, one row per run.

:func:`analyze_run` streams a run's dumps once (:mod:`analysis.readers`),
measures the gap from the walls in every frame (:mod:`analysis.cells`),
attributes collisions to flow disks (:mod:`analysis.contacts`) and computes
the cell-window energies (:mod:`analysis.energies`).  Only the current
window's samples are held in memory, so memory does not grow with the run
length.  Everything it needs (k_n, d_wall, L_x, wall speed, dt, sampling)
comes from the run's ``meta.json``.

Energies are per particle in ``m_d (d_m/tau)^2``, lengths in ``d_m``, times
in ``tau``; nothing is scaled by ``v^2`` here (figures do that).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Iterator

import numpy as np
import pandas as pd

from . import (
    budget,
    cells,
    contacts,
    energies,
    estimates,
    heat,
    mechanics,
    readers,
    rundir,
    stationarity,
)
from . import stress as stress_
from .settings import AnalysisSettings, resolve

#: Quantities averaged to system values (particle-weighted over cells) with block errors.
#: ``dU2`` and ``U_cv`` are the fluctuation and its matching energy of the ``du2`` setting.
CELL_QUANTITIES = (
    "T_k",
    "T_e",
    "T_g",
    "E_e",
    "E_e_mean",
    "E_kin",
    "U",
    "n_c",
    "x_mean",
    "E_kin_comoving",
    "U_lab",
    "dU2_lab",
    "U_comoving",
    "dU2_comoving",
)
#: Whole-system values of a window (one per window, the same in each of its cells' rows).
WINDOW_QUANTITIES = energies.SYSTEM_STAT_KEYS
#: Per-area cell quantities: the system value of a window is their mean over cells.
AREA_QUANTITIES = ("sigma_xx", "sigma_yy", "sigma_xy", "sigma_yx", "Gamma")
#: System values derived per window from the system stress (and, for ``R_E``, the wall speed).
DERIVED_QUANTITIES = ("P", "mu_eff", "I", "R_E")
SYSTEM_QUANTITIES = CELL_QUANTITIES + WINDOW_QUANTITIES + ("U_cv", "dU2")
#: Window-identifying columns of the cells table.
WINDOW_COLUMNS = ("window", "t_start", "t_end", "strain", "nu", "H")


@dataclass
class FrameSamples:
    """One frame's flow-disk samples, cell-assigned, with their collisions.

    Attributes
    ----------
    frame : int
        Frame index in the dump (0 = step 0).
    time : float
        ``timestep * dt`` [tau].
    H : float
        Gap between the wall rows' inner edges in this frame [d_m].
    nu : float
        ``A_flow / (L_x H)``.
    strain : float
        Accumulated shear strain ``int v_wall / H dt`` since step 0.
    cell : ndarray of int64
        Flat cell id of each flow disk.
    mass, radius, vx, vy, omegaz : ndarray
        Per flow disk [m_d], [d_m], [d_m/tau], [1/tau].
    inst_owner : ndarray of int64
        Flow-disk index (into the arrays above) of each collision instance.
    inst_x : ndarray
        Compression of each instance [d_m].
    cell_area : float
        Area of every cell in this frame [d_m^2].
    virial_cells : ndarray, shape (n_cells, 4)
        Contact virial of the branch pieces inside each cell,
        :data:`analysis.stress.COMPONENTS` [m_d d_m^2/tau^2].
    virial_system : ndarray, shape (4,)
        The whole system's contact virial (full branches).
    dissipation_cells : ndarray, shape (n_cells,)
        Dissipation rate attributed to each cell [m_d d_m^2/tau^3].
    frame_values : dict
        Wall loads (:data:`analysis.stress.WALL_LOAD_KEYS`) and energy budget
        (:data:`analysis.budget.BUDGET_KEYS`) of the frame.
    atoms : AtomFrame
        The whole frame (walls included), for quantities that need the
        window's mean flow first (the heat flux).
    atom_cell : ndarray of int64
        Cell of every atom (wall disks clipped into the edge strips).
    atom_s : ndarray
        Normalised height ``(y - bottom_inner) / H`` of every atom.
    mech : ContactMechanics
        The frame's contacts.
    pieces : tuple of ndarray
        The branch pieces inside the gap, ``(contact, cell, fraction)``
        (:func:`analysis.stress.branch_pieces`).
    """

    frame: int
    time: float
    H: float
    nu: float
    strain: float
    cell: np.ndarray
    mass: np.ndarray
    radius: np.ndarray
    vx: np.ndarray
    vy: np.ndarray
    omegaz: np.ndarray
    inst_owner: np.ndarray
    inst_x: np.ndarray
    cell_area: float
    virial_cells: np.ndarray
    virial_system: np.ndarray
    dissipation_cells: np.ndarray
    frame_values: dict
    atoms: readers.AtomFrame
    atom_cell: np.ndarray
    atom_s: np.ndarray
    mech: mechanics.ContactMechanics
    pieces: tuple


def cell_grid(meta: dict, settings: AnalysisSettings | dict | None = None) -> cells.CellGrid:
    """The run's cell grid: strips from the smallest gap of the run (meta ``H``, ``H_end``)."""
    cfg = resolve(settings)
    H_min = min(float(meta["H"]), float(meta.get("H_end", meta["H"])))
    return cells.CellGrid(cells.n_strips(H_min, cfg.cell_width), cfg.x_bins, float(meta["L_x"]))


def all_windows(meta: dict, settings: AnalysisSettings | dict | None = None) -> list[range]:
    """Every complete window of ``window_frames`` frames from the first frame of the run."""
    return cells.windows(int(meta["n_frames"]), 0, resolve(settings).window_frames)


def n_transient_windows(meta: dict, settings: AnalysisSettings | dict | None = None) -> int:
    """Leading windows that hold a frame of the transient (none for a ramp).

    The transient is the first ``transient_fraction`` of the frames of a steady or
    sweep run; a window with any frame in it is transient.

    Raises
    ------
    ValueError
        If no complete window is left after the transient.
    """
    cfg = resolve(settings)
    n_frames = int(meta["n_frames"])
    if meta["protocol"] == "ramp":
        return 0
    skip = cells.n_transient(n_frames, cfg.transient_fraction)
    n_skip = -(-skip // cfg.window_frames)
    if n_frames // cfg.window_frames <= n_skip:
        raise ValueError(
            f"{n_frames} frames with {skip} discarded leave no complete window of "
            f"{cfg.window_frames} frames; lower analysis.window_frames or "
            "transient_fraction"
        )
    return n_skip


def analysed_windows(meta: dict, settings: AnalysisSettings | dict | None = None) -> list[range]:
    """Frame windows analysed: the transient windows dropped for steady/sweep, none for a ramp."""
    return all_windows(meta, settings)[n_transient_windows(meta, settings) :]


def iter_samples(
    run_dir: str | Path,
    settings: AnalysisSettings | dict | None = None,
    backend: str = "numpy",
    meta: dict | None = None,
    first_frame: int = 0,
) -> Iterator[FrameSamples]:
    """Stream a run as :class:`FrameSamples`, one per frame from ``first_frame`` on.

    Frames before ``first_frame`` are read (the strain is accumulated over
    them) but not turned into samples.
    """
    meta = rundir.read_meta(run_dir) if meta is None else meta
    grid = cell_grid(meta, settings)
    L_x = float(meta["L_x"])
    v_wall, dt = float(meta["v_wall"]), float(meta["dt"])
    strain, prev = 0.0, None
    for k, (af, cf) in enumerate(readers.iter_run_frames(run_dir, backend, meta)):
        bottom, top = cells.gap_edges(af, meta)
        H = top - bottom
        t = af.timestep * dt
        if prev is not None:  # trapezoid rule: exact for constant H, second order for a ramp
            strain += v_wall * (t - prev[0]) * 0.5 * (1.0 / H + 1.0 / prev[1])
        prev = (t, H)
        if k < first_frame:
            continue
        flow = af.type == readers.TYPE_FLOW
        flow_index = np.cumsum(flow) - 1  # atom row -> flow-disk index
        s = (af.y - bottom) / H
        atom_cell = grid.assign(s, af.x)
        mech, pieces, frame_values = _frame_mechanics(af, cf, s, grid, meta)
        inst = contacts.contact_instances(af, cf)
        yield FrameSamples(
            frame=k,
            time=t,
            H=H,
            nu=cells.flow_area(af) / (L_x * H),
            strain=strain,
            cell=atom_cell[flow],
            mass=af.mass[flow],
            radius=af.radius[flow],
            vx=af.vx[flow],
            vy=af.vy[flow],
            omegaz=af.omegaz[flow],
            inst_owner=flow_index[inst.owner],
            inst_x=inst.x,
            cell_area=L_x * H / grid.n_cells,
            virial_cells=stress_.virial_of_pieces(mech, pieces, grid.n_cells),
            virial_system=stress_.contact_virial(mech),
            dissipation_cells=budget.cell_dissipation(mech, atom_cell, grid.n_cells),
            frame_values=frame_values,
            atoms=af,
            atom_cell=atom_cell,
            atom_s=s,
            mech=mech,
            pieces=pieces,
        )


def _frame_mechanics(af, cf, s, grid, meta) -> tuple[mechanics.ContactMechanics, tuple, dict]:
    """A frame's contacts, their branch pieces in the cells, and its wall loads and budget.

    Walls: plain y, the walls' loads and power.  Lees-Edwards: the Lees-Edwards image in y
    (image velocity ``(v_wall, vy_wall) = (gamma_dot, dL_y/dt / L_y) L_y``), branches across
    the periodic boundary, no wall loads (NaN) and the power of the deformation
    (:func:`analysis.budget.frame_budget_lees_edwards`).
    """
    k_n = float(meta["k_n"])
    if not cells.is_lees_edwards(meta):
        mech = mechanics.contact_mechanics(af, cf, k_n)
        pieces = stress_.branch_pieces(mech, s, af.x, grid)
        return mech, pieces, stress_.wall_loads(af, mech) | budget.frame_budget(af, mech, k_n)
    v_wall, vy_wall = float(meta["v_wall"]), float(meta.get("vy_wall", 0.0))
    images = mechanics.forces_images(af, cf, v_wall, vy_wall, float(meta["dt"]))
    mech = mechanics.contact_mechanics(af, cf, k_n, images)
    pieces = stress_.branch_pieces(mech, s, af.x, grid, lees_edwards=(af.L_y, images.tilt))
    frame_values = stress_.no_wall_loads() | budget.frame_budget_lees_edwards(
        af, mech, k_n, v_wall / af.L_y, vy_wall / af.L_y
    )
    return mech, pieces, frame_values


#: Per-sample arrays of :class:`FrameSamples`, in the argument order of
#: :func:`analysis.energies.cell_window_stats`.
SAMPLE_ARRAYS = ("cell", "mass", "radius", "vx", "vy", "omegaz")


def window_samples(buf: list[FrameSamples]) -> dict[str, np.ndarray]:
    """One window's frames as flat arrays: :data:`SAMPLE_ARRAYS`, ``frame`` (index in the
    window of each sample), ``inst_sample`` (sample of each contact instance), ``inst_x``."""
    sizes = [len(f.cell) for f in buf]
    offsets = np.cumsum([0] + sizes[:-1])
    out = {name: np.concatenate([getattr(f, name) for f in buf]) for name in SAMPLE_ARRAYS}
    out["frame"] = np.repeat(np.arange(len(buf)), sizes)
    out["inst_sample"] = np.concatenate([f.inst_owner + o for f, o in zip(buf, offsets)])
    out["inst_x"] = np.concatenate([f.inst_x for f in buf])
    return out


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
WINDOW_MECHANICS = (
    *stress_.WALL_LOAD_KEYS,
    *(k for k in budget.BUDGET_KEYS if k != "E_total"),
    "E_total_first",
    "E_total_last",
    *(f"W_{c}" for c in stress_.COMPONENTS),
    "gamma_dot_wall",
    "rho_grain",
)


def window_mechanics(
    buf: list[FrameSamples], cat: dict[str, np.ndarray], grid: cells.CellGrid, v_wall: float
) -> dict:
    """Stress, shear rate, inertial number and dissipation per cell, and the window's
    system mechanics (:data:`MECHANICS_COLUMNS`, :data:`WINDOW_MECHANICS`).

    The stress is the time average over the window's frames of each frame's
    cell stress (kinetic part about the cell-window mean flow, contact part
    from the branch pieces in the cell; :mod:`analysis.stress`).  ``Gamma`` is
    the dissipation rate per area [m_d/tau^3], ``gamma_dot`` the derivative of
    the cell-window mean ``vx`` across the strips [1/tau] (NaN with one strip).
    """
    n_t, n_cells = len(buf), grid.n_cells
    area = np.array([f.cell_area for f in buf])
    cell, mass = cat["cell"], cat["mass"]
    flow_args = (cell, mass, cat["radius"], cat["vx"], cat["vy"], cat["omegaz"])
    u, v, _ = energies.comoving_velocities(*flow_args, n_cells=n_cells)
    inv_area = 1.0 / area[cat["frame"]]
    kinetic = stress_.kinetic_stress_sums(cell, mass * inv_area, u, v, n_cells) / n_t
    contact = sum(f.virial_cells / f.cell_area for f in buf) / n_t
    sigma = {f"sigma_{c}": kinetic[:, k] + contact[:, k] for k, c in enumerate(stress_.COMPONENTS)}
    m_cell = np.bincount(cell, weights=mass, minlength=n_cells)
    # the mean flow T_k is taken about; NaN (not 0) in a cell without disks
    vx_mean = np.where(m_cell > 0, energies.cell_mean_flow(*flow_args, n_cells=n_cells)[0], np.nan)
    with np.errstate(invalid="ignore", divide="ignore"):
        rho = m_cell / np.bincount(cell, weights=np.pi * cat["radius"] ** 2, minlength=n_cells)
    H = float(np.mean([f.H for f in buf]))
    profile = vx_mean.reshape(grid.n_y, grid.n_x)
    gamma_dot = (
        np.gradient(profile, H / grid.n_y, axis=0).ravel()
        if grid.n_y > 1
        else np.full(n_cells, np.nan)
    )
    P = stress_.pressure(sigma["sigma_xx"], sigma["sigma_yy"])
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
    whole |= {f"W_{c}": float(virial[k]) for k, c in enumerate(stress_.COMPONENTS)}
    whole["E_total_first"] = buf[0].frame_values["E_total"]
    whole["E_total_last"] = buf[-1].frame_values["E_total"]
    whole["gamma_dot_wall"] = v_wall / H
    whole["rho_grain"] = float(mass.sum() / np.sum(np.pi * cat["radius"] ** 2))
    return per_cell | whole


def _window_rows(
    buf: list[FrameSamples],
    w: int,
    grid: cells.CellGrid,
    k_n: float,
    beta: float,
    v_wall: float,
) -> dict:
    """Cell rows of one window from its buffered frames."""
    cat = window_samples(buf)
    args = [cat[name] for name in (*SAMPLE_ARRAYS, "inst_sample", "inst_x")]
    stats = energies.cell_window_stats(
        *args, n_frames=len(buf), n_cells=grid.n_cells, k_n=k_n, beta=beta
    )
    whole = energies.system_window_stats(
        cat["frame"], *args, n_frames=len(buf), n_cells=grid.n_cells, k_n=k_n
    )
    H = float(np.mean([f.H for f in buf]))
    strip, x_bin = grid.strip_and_bin(np.arange(grid.n_cells))
    y_lo, y_hi = grid.y_bounds(H)
    mid = 0.5 * (buf[0].time + buf[-1].time)
    # strain at the window centre, interpolated between the frames around it
    strain_mid = float(np.interp(mid, [f.time for f in buf], [f.strain for f in buf]))
    return {
        "window": np.full(grid.n_cells, w),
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
        **window_mechanics(buf, cat, grid, v_wall),
        **heat.window_fluxes(buf, cat, grid, k_n),
        **whole,
    }


def iter_windows(
    run_dir: str | Path,
    settings: AnalysisSettings | dict | None = None,
    backend: str = "numpy",
    meta: dict | None = None,
    include_transient: bool = False,
) -> Iterator[tuple[int, list[FrameSamples]]]:
    """Stream the windows of a run: ``(window index, its frames' samples)``.

    Windows are counted from the first frame of the run (index 0); only one
    window's samples are held at a time.  The incomplete trailing window is
    skipped, and so are the transient windows (:func:`n_transient_windows`)
    unless ``include_transient``.
    """
    meta = rundir.read_meta(run_dir) if meta is None else meta
    wins = all_windows(meta, settings)
    first = 0 if include_transient else n_transient_windows(meta, settings)
    frame_to_window = {f: w for w, rng in enumerate(wins) if w >= first for f in rng}
    buf: list[FrameSamples] = []
    for fs in iter_samples(run_dir, settings, backend, meta, first_frame=wins[first].start):
        w = frame_to_window.get(fs.frame)
        if w is None:
            continue  # the incomplete trailing window
        buf.append(fs)
        if len(buf) == len(wins[w]):
            yield w, buf
            buf = []


def analyze_run(
    run_dir: str | Path, settings: AnalysisSettings | dict | None = None, backend: str = "numpy"
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Cell-window table and system row of one finished run.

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
        edge, from the window-mean H], ``v_wall``, then
        :data:`analysis.energies.STAT_COLUMNS`.
    system_df : DataFrame
        One row: see :func:`system_summary`.

    Raises
    ------
    analysis.readers.DumpError
        On truncated or inconsistent dumps.
    """
    meta = rundir.read_meta(run_dir)
    cfg = resolve(settings)
    grid = cell_grid(meta, cfg)
    k_n = float(meta["k_n"])
    n_transient = n_transient_windows(meta, cfg)
    rows = [
        pd.DataFrame(_window_rows(buf, w, grid, k_n, cfg.beta, float(meta["v_wall"])))
        for w, buf in iter_windows(run_dir, cfg, backend, meta, include_transient=True)
    ]
    cells_df = pd.concat(rows, ignore_index=True)
    cells_df.insert(6, "v_wall", float(meta["v_wall"]))
    cells_df.insert(7, "transient", cells_df["window"] < n_transient)
    return cells_df, system_summary(cells_df, meta, cfg)


def _weighted_by_window(cells_df: pd.DataFrame, quantities) -> pd.DataFrame:
    """Per window, particle-weighted mean of each quantity over cells where it is defined."""
    out = {}
    n = cells_df["n_particles"].to_numpy()
    for q in quantities:
        v = cells_df[q].to_numpy()
        ok = np.isfinite(v) & (n > 0)
        wq = pd.DataFrame(
            {
                "window": cells_df["window"],
                "wv": np.where(ok, n * v, 0.0),
                "w": np.where(ok, n, 0.0),
            }
        )
        g = wq.groupby("window").sum()
        out[q] = g["wv"] / g["w"].where(g["w"] > 0)
    return pd.DataFrame(out)


def system_timeseries(cells_df: pd.DataFrame) -> pd.DataFrame:
    """Per-window system values (particle-weighted averages over cells), e.g. for Fig. 2.

    Returns
    -------
    DataFrame
        One row per window: ``window, t_start, t_end, strain, nu, H``,
        ``n_particles`` (total), and :data:`SYSTEM_QUANTITIES`.
    """
    window_cols = [
        c
        for c in (*WINDOW_COLUMNS[1:], "transient", *WINDOW_QUANTITIES, *WINDOW_MECHANICS)
        if c in cells_df
    ]
    first = cells_df.groupby("window")[window_cols].first()
    total = cells_df.groupby("window")["n_particles"].sum()
    weighted = [q for q in CELL_QUANTITIES if q in cells_df]
    # stress and dissipation density are per area: the system value is the plain mean over
    # the (equal-area) cells
    by_area = cells_df.groupby("window")[[q for q in AREA_QUANTITIES if q in cells_df]].mean()
    ts = pd.concat([first, total, _weighted_by_window(cells_df, weighted), by_area], axis=1)
    if "sigma_yy" in ts:
        ts["P"] = stress_.pressure(ts["sigma_xx"], ts["sigma_yy"])
        ts["mu_eff"] = stress_.effective_friction(ts["sigma_xy"], ts["sigma_yy"])
        ts["I"] = stress_.inertial_number(ts["gamma_dot_wall"], ts["P"], ts["rho_grain"])
    return ts.reset_index()


def block_average(values) -> tuple[float, float]:
    """Mean and block-average standard error ``std(ddof=1) / sqrt(n)`` of per-window values.

    The error is NaN for a single window.
    """
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v)]
    if v.size == 0:
        return np.nan, np.nan
    err = float(np.std(v, ddof=1) / np.sqrt(v.size)) if v.size > 1 else np.nan
    return float(np.mean(v)), err


def system_summary(
    cells_df: pd.DataFrame, meta: dict, settings: AnalysisSettings | dict | None = None
) -> pd.DataFrame:
    """The run's system row: window means of the system values with block errors.

    Only the analysed windows (not ``transient``) enter the means.  The
    stationarity test (:func:`analysis.stationarity.stationarity`) is applied to
    their per-window U, T_g, E_e and T_k against strain, and the strain a run
    needed to reach its stationary part is estimated from all its windows
    (:func:`analysis.stationarity.equilibration_strain` on U and T_g, the larger).

    Returns
    -------
    DataFrame
        One row: ``protocol, nu`` (meta, the prepared packing's), ``nu_measured``
        (mean over analysed windows), ``v_wall, v_star, seed, strain`` (whole
        run), ``start`` (``rest`` or ``ladder``), ``strain_before`` (shear the
        packing had seen before this run), ``strain_analysed`` (covered by the
        analysed windows), ``n_windows, window_frames, n_cells``, ``steady``,
        ``drift_Q, drift_Q_err, drift_Q_t`` (Q = U, T_g, E_e, T_k),
        ``strain_to_steady``, then ``Q`` and ``Q_err`` for each of
        :data:`SYSTEM_QUANTITIES`.
    """
    cfg = resolve(settings)
    full = system_timeseries(cells_df)
    # the fluctuation chosen by the du2 setting and the mean of the same energy (for c_v)
    full["dU2"], full["U_cv"] = full[f"dU2_{cfg.du2}"], full[f"U_{cfg.du2}"]
    ts = full[~full["transient"].astype(bool)] if "transient" in full else full
    n_cells = int(cells_df.groupby("window").size().iloc[0])
    t0, t1 = ts["t_start"].iloc[0], ts["t_end"].iloc[-1]
    H_mean = float(ts["H"].mean())
    row = {
        "protocol": meta["protocol"],
        "nu": float(meta["nu"]),
        "nu_measured": float(ts["nu"].mean()),
        "v_wall": float(meta["v_wall"]),
        "v_star": float(meta.get("v_star", np.nan)),
        "seed": int(meta["seed"]),
        "strain": float(meta["strain"]),
        "strain_analysed": float(meta["v_wall"]) * (t1 - t0) / H_mean,
        "start": meta.get("start", "rest"),
        "strain_before": float(meta.get("strain_before", 0.0)),
        "n_windows": len(ts),
        "window_frames": cfg.window_frames,
        "n_cells": n_cells,
        "du2": cfg.du2,
    }
    row.update(
        stationarity.stationarity(ts, sigma=cfg.steady_sigma, tolerance=cfg.steady_tolerance)
    )
    # the later of the two; np.fmax so that one undefined estimate does not hide the other
    row["strain_to_steady"] = float(
        np.fmax(*(stationarity.equilibration_strain(full["strain"], full[q]) for q in ("U", "T_g")))
    )
    if "P" in ts:
        ts = ts.assign(
            R_E=estimates.elastic_kinetic_ratio_linear(
                ts["P"],
                float(meta["k_n"]),
                ts["rho_grain"] * MEAN_DISK_AREA,
                float(meta["v_wall"]),
            )
        )
    mech = [*WINDOW_MECHANICS, *AREA_QUANTITIES, *DERIVED_QUANTITIES]
    for q in (*SYSTEM_QUANTITIES, *mech):
        if q in ts:  # hand-built cell tables (tests, notebooks) may lack the window columns
            row[q], row[q + "_err"] = block_average(ts[q])
    if "P_in" in ts:
        row.update(energy_closure(ts))
    if "q_y" in cells_df:
        profile = heat.strip_profile(cells_df)
        row.update(heat.fourier_test(profile))
        row["heat_balance_closure"] = heat.balance_closure(profile)
    return pd.DataFrame([row])


#: Area of the mean disk (diameter d_m = 1) [d_m^2]: with the grain density it gives the
#: mean disk's mass, the ``m`` of R_E.
MEAN_DISK_AREA = np.pi / 4.0


def energy_closure(ts: pd.DataFrame) -> dict[str, float]:
    """The energy budget over the windows of ``ts`` (consecutive, analysed).

    ``dE_dt`` is the change of the flow's mechanical energy between the first
    frame of the first window and the last frame of the last, over that time;
    ``energy_closure = (P_in - D_rate - dE_dt) / P_in`` with the window means
    of the wall power and the dissipation rate (:mod:`analysis.budget`).

    The change of ``E`` between two frames is exact; the error is in the rates,
    which are means over frames of sums that fluctuate strongly (much of the
    dissipation comes from a few sliding contacts and brief collisions).
    ``energy_closure_err`` measures it from the windows: in each, the mean of
    ``P_in - D_rate`` over its frames against the exact ``dE/dt`` between its
    first and last frame; the block error of that mismatch over ``P_in``.  The
    closure is consistent with zero where it is within a few of these errors.

    Returns
    -------
    dict
        ``dE_dt`` [m_d d_m^2/tau^3], ``energy_closure`` and ``energy_closure_err``
        (NaN without wall power).
    """
    span = float(ts["t_end"].iloc[-1] - ts["t_start"].iloc[0])
    dE_dt = float(ts["E_total_last"].iloc[-1] - ts["E_total_first"].iloc[0]) / span
    p_in, d_rate = float(ts["P_in"].mean()), float(ts["D_rate"].mean())
    if p_in == 0:
        return {"dE_dt": dE_dt, "energy_closure": np.nan, "energy_closure_err": np.nan}
    exact = (ts["E_total_last"] - ts["E_total_first"]) / (ts["t_end"] - ts["t_start"])
    err = block_average(ts["P_in"] - ts["D_rate"] - exact)[1] / abs(p_in)
    return {
        "dE_dt": dE_dt,
        "energy_closure": (p_in - d_rate - dE_dt) / p_in,
        "energy_closure_err": float(err),
    }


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
