"""The Green-Kubo temperature of a steady sheared run, from its stress series.

In equilibrium the shear viscosity is ``eta = (V / T) int_0^inf <s(t) s(0)> dt`` with
``s = tau - <tau>``, ``tau = -sigma_xy`` the shear stress (positive under a positive shear
rate; the project's sigma is compressive positive), V the area in 2D, k_B = 1.  A driven
steady state defines its Green-Kubo temperature by the same relation with the viscosity it
has, ``eta = <tau> / gamma_dot`` of the same run (Ono et al., PRL 89, 095703, 2002)::

    T_GK = V int_0^inf <s(t) s(0)> dt / eta

Input: the series LAMMPS writes in a response run (``lammps_inputs/stress_series.lmp``):
each row the mean pressure tensor over an interval ``Delta`` (``P_ab`` is the project's
stress ``sigma_ab``: the contact virial plus the kinetic part about the affine flow).  A
mean over contiguous samples keeps the integral of the autocorrelation (the zero-frequency
spectral density), so the rows give it by the trapezoid sum
``Delta (C_0 / 2 + sum_{k>=1} C_k)``.

The plateau rule: the sum runs to the first lag ``k`` at which the autocovariance of the
whole series, averaged over the lags ``k`` to ``1.5 k``, is no longer positive
(:func:`plateau_lag`); past it the estimate only adds noise.  The integral is also
reported at twice that lag (``integral_2x``), so a reader sees whether it has levelled off.
Errors: the series is cut into ``n_blocks`` contiguous blocks, each gives its own
autocovariance (about the mean of the whole series) and stress; the estimate uses their
means, and its error is the jackknife over blocks (:func:`block_jackknife`), the plateau lag
picked again from each leave-one-out set.  The lag must be short
compared with a block (``resolved``: at most a tenth of it), else the blocks cannot hold
the correlation and the estimate is flagged.
"""

from __future__ import annotations

import gzip
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

#: Columns of the stress series after the step (lammps_inputs/stress_series.lmp).
SERIES_COLUMNS = ("P_xx", "P_yy", "P_xy")
#: Width of the window the plateau rule averages the autocovariance over, as a fraction of
#: the lag (:func:`plateau_lag`).
PLATEAU_WINDOW = 0.5
#: Contiguous blocks of the jackknife error.
N_BLOCKS = 10
#: The plateau lag may be at most this fraction of a block for the estimate to count.
MAX_LAG_PER_BLOCK = 0.1


def read_stress_series(path: str | Path) -> pd.DataFrame:
    """The stress series of a run: ``step`` and the row means ``P_xx, P_yy, P_xy``
    [m_d/tau^2 in 2D: force per length].

    Raises
    ------
    ValueError
        If the file has no data row, a row has the wrong number of columns, or the steps do
        not rise by one constant interval (a gap or an overlap where segments were joined).
    """
    path = Path(path)
    opener = gzip.open if path.suffix == ".gz" else open
    rows = []
    with opener(path, "rt") as fh:
        for n, line in enumerate(fh, 1):
            if line.startswith("#") or not line.strip():
                continue
            fields = line.split()
            if len(fields) != 1 + len(SERIES_COLUMNS):
                raise ValueError(
                    f"{path}: line {n} has {len(fields)} columns, expected "
                    f"{1 + len(SERIES_COLUMNS)} (step {' '.join(SERIES_COLUMNS)})"
                )
            rows.append([float(f) for f in fields])
    if not rows:
        raise ValueError(f"{path}: no data rows in the stress series")
    table = pd.DataFrame(rows, columns=("step", *SERIES_COLUMNS))
    table["step"] = table["step"].astype(np.int64)
    steps = np.diff(table["step"].to_numpy())
    if len(steps) and (steps.min() != steps.max() or steps[0] <= 0):
        raise ValueError(
            f"{path}: the rows are not evenly spaced in steps (intervals {steps.min()} to "
            f"{steps.max()}): a gap or overlap in the series"
        )
    return table


def autocovariance(x: np.ndarray, max_lag: int, mean: float | None = None) -> np.ndarray:
    """``C_k = <(x_i - xbar)(x_{i+k} - xbar)>`` for ``k = 0 .. max_lag`` (mean over the
    ``n - k`` pairs of each lag), by FFT; ``xbar`` is ``mean`` if given, else the mean of
    ``x``."""
    x = np.asarray(x, dtype=np.float64)
    n = len(x)
    if not 0 <= max_lag < n:
        raise ValueError(f"max_lag must lie in [0, {n}), got {max_lag}")
    d = x - (x.mean() if mean is None else mean)
    size = 1 << int(np.ceil(np.log2(2 * n)))
    spectrum = np.fft.rfft(d, size)
    full = np.fft.irfft(spectrum * np.conj(spectrum), size)[: max_lag + 1]
    return full / (n - np.arange(max_lag + 1))


def plateau_lag(acov: np.ndarray) -> int:
    """The plateau rule's cut: the first lag ``k >= 1`` at which the mean of the
    autocovariance over the lags ``k .. k + max(1, PLATEAU_WINDOW k)`` is no longer positive
    (the last lag if there is none).  The mean over a window that widens with the lag keeps a
    single noisy crossing from cutting a positive tail."""
    acov = np.asarray(acov, dtype=np.float64)
    sums = np.concatenate([[0.0], np.cumsum(acov)])
    for k in range(1, len(acov) - 1):
        hi = min(len(acov), k + max(1, int(PLATEAU_WINDOW * k)) + 1)
        if sums[hi] - sums[k] <= 0:
            return k
    return len(acov) - 1


def trapezoid_integral(acov: np.ndarray, row_time: float, lag: int) -> float:
    """``row_time (C_0 / 2 + sum_{k=1}^{lag} C_k)``: the integral of the autocovariance of a
    series of interval means of length ``row_time`` up to lag ``lag`` rows."""
    return float(row_time * (0.5 * acov[0] + acov[1 : lag + 1].sum()))


def block_jackknife(estimate, blocks: list) -> tuple[float, float]:
    """Jackknife over blocks: the estimate from all blocks and its standard error.

    ``estimate(parts)`` maps a list of blocks to a number; the error is
    ``sqrt((M - 1)/M sum_j (theta_(j) - theta_(.))^2)`` over the M leave-one-out estimates.
    """
    m = len(blocks)
    if m < 2:
        raise ValueError(f"the jackknife needs at least 2 blocks, got {m}")
    full = float(estimate(blocks))
    loo = np.array([estimate(blocks[:j] + blocks[j + 1 :]) for j in range(m)])
    err = float(np.sqrt((m - 1) / m * np.sum((loo - loo.mean()) ** 2)))
    return full, err


@dataclass(frozen=True)
class GreenKubo:
    """The Green-Kubo estimate of one run.

    Attributes
    ----------
    T_GK, T_GK_err : float
        Green-Kubo temperature and its jackknife error [m_d d_m^2/tau^2].
    eta, eta_err : float
        Viscosity ``<tau>/gamma_dot``, ``tau = -sigma_xy`` [m_d/tau in 2D].
    integral, integral_2x : float
        ``int_0^t* <s(t) s(0)> dt`` at the plateau lag t* and at 2 t* [(m_d/tau^2)^2 tau].
    shear_stress, shear_stress_sd : float
        Mean shear stress ``tau = -sigma_xy`` and the standard deviation of the rows
        [m_d/tau^2].
    plateau_time : float
        t*, the plateau rule's cut (:func:`plateau_lag`) [tau].
    row_time : float
        Interval of one row [tau].
    n_rows, n_blocks : int
        Rows used and blocks of the error.
    resolved : bool
        t* at most :data:`MAX_LAG_PER_BLOCK` of a block.
    """

    T_GK: float
    T_GK_err: float
    eta: float
    eta_err: float
    integral: float
    integral_2x: float
    shear_stress: float
    shear_stress_sd: float
    plateau_time: float
    row_time: float
    n_rows: int
    n_blocks: int
    resolved: bool


def green_kubo(
    shear_stress: np.ndarray,
    row_time: float,
    area: float,
    gamma_dot: float,
    n_blocks: int = N_BLOCKS,
) -> GreenKubo:
    """The Green-Kubo temperature of a series of interval-mean shear stresses.

    Parameters
    ----------
    shear_stress : ndarray
        Shear stress ``tau = -sigma_xy = -P_xy`` of each row, in time order [m_d/tau^2 in 2D].
    row_time : float
        Interval of one row [tau].
    area : float
        Box area (volume in 3D) [d_m^2].
    gamma_dot : float
        Shear rate [1/tau], > 0.
    n_blocks : int
        Contiguous blocks of the jackknife error (at least 2).

    Raises
    ------
    ValueError
        If the series is shorter than ``20 n_blocks`` rows or the rate is not positive.
    """
    s = np.asarray(shear_stress, dtype=np.float64)
    if gamma_dot <= 0:
        raise ValueError(f"gamma_dot must be > 0, got {gamma_dot}")
    if len(s) < 20 * n_blocks:
        raise ValueError(
            f"a Green-Kubo estimate with {n_blocks} blocks needs at least {20 * n_blocks} rows, "
            f"got {len(s)}"
        )
    block_len = len(s) // n_blocks
    blocks = [s[j * block_len : (j + 1) * block_len] for j in range(n_blocks)]
    # the rows' scatter is that of the whole series, the rows past the last block included
    return _pooled_estimate(blocks, row_time, area, gamma_dot, rows_sd=float(s.std()))


def pooled_green_kubo(
    series, row_time: float, area: float, gamma_dot: float, min_rows: int = 20
) -> GreenKubo:
    """The Green-Kubo temperature of one state from several independent runs of it.

    Each run is one block: its autocovariance is taken about the mean of all the runs'
    rows (the runs share the state's mean stress; about each run's own mean the integral
    would be biased low by ``2 t* / T_run``, about the common mean by ``2 t* / sum T_run``,
    as for one run of their total length), the estimate uses the runs' mean autocovariance
    and stress, and its error is the jackknife over runs with the plateau lag picked again
    each time.  ``resolved``: t* at most :data:`MAX_LAG_PER_BLOCK` of the shortest run.

    Parameters
    ----------
    series : sequence of ndarray
        The shear stress ``tau = -sigma_xy`` of each run's rows, in time order (the runs
        may differ in length by a few rows; the lags go to the shortest one's length).
    row_time, area, gamma_dot : float
        As :func:`green_kubo`, the same for every run.
    min_rows : int
        Fewest rows of a run.

    Raises
    ------
    ValueError
        With fewer than two runs, a run shorter than ``min_rows`` rows, or a rate that is not
        positive.
    """
    runs = [np.asarray(x, dtype=np.float64) for x in series]
    if len(runs) < 2:
        raise ValueError(f"a pooled Green-Kubo estimate needs at least 2 runs, got {len(runs)}")
    if gamma_dot <= 0:
        raise ValueError(f"gamma_dot must be > 0, got {gamma_dot}")
    short = min(len(x) for x in runs)
    if short < min_rows:
        raise ValueError(f"a run of {short} rows is too short (at least {min_rows})")
    return _pooled_estimate(runs, row_time, area, gamma_dot)


def _pooled_estimate(
    blocks, row_time: float, area: float, gamma_dot: float, rows_sd: float | None = None
) -> GreenKubo:
    """:class:`GreenKubo` from blocks of rows that share one mean stress: the contiguous
    blocks of one run (:func:`green_kubo`) or independent runs (:func:`pooled_green_kubo`);
    ``rows_sd``: the standard deviation reported for the rows (default: the blocks')."""
    block_len = min(len(b) for b in blocks)
    max_lag = block_len - 1
    # per block: its autocovariance and its mean stress.  The fluctuations are taken about
    # the mean of all the rows: about each block's own mean the autocovariance would be
    # biased low by the variance of a block mean, about 2 I / T_block at every lag, and the
    # integral by the fraction 2 t* / T_block
    rows = np.concatenate(blocks)
    mean = float(rows.mean())
    per_block = [(autocovariance(b, max_lag, mean), float(b.mean())) for b in blocks]

    def pooled(parts) -> tuple[np.ndarray, int, float]:
        """The blocks' mean autocovariance, its plateau lag and the viscosity."""
        acov = np.mean([p[0] for p in parts], axis=0)
        return acov, plateau_lag(acov), float(np.mean([p[1] for p in parts])) / gamma_dot

    def temperature(parts) -> float:
        # the plateau lag is picked again from every leave-one-out set: with it held fixed
        # the jackknife misses the scatter of the lag itself (about a third of the error)
        acov, lag, eta = pooled(parts)
        return area * trapezoid_integral(acov, row_time, lag) / eta

    T, T_err = block_jackknife(temperature, per_block)
    eta, eta_err = block_jackknife(lambda parts: pooled(parts)[2], per_block)
    acov, lag, _ = pooled(per_block)
    lag2 = min(2 * lag, max_lag)
    return GreenKubo(
        T_GK=T,
        T_GK_err=T_err,
        eta=eta,
        eta_err=eta_err,
        integral=trapezoid_integral(acov, row_time, lag),
        integral_2x=trapezoid_integral(acov, row_time, lag2),
        shear_stress=mean,
        shear_stress_sd=float(rows.std()) if rows_sd is None else rows_sd,
        plateau_time=lag * row_time,
        row_time=float(row_time),
        n_rows=len(rows),
        n_blocks=len(blocks),
        resolved=lag <= MAX_LAG_PER_BLOCK * block_len,
    )


def run_green_kubo(meta, n_blocks: int = N_BLOCKS) -> pd.DataFrame:
    """The Green-Kubo row of a response run (one row, the fields of :class:`GreenKubo` and
    the run's ``nu``, ``v_wall``, ``seed``, ``force_per_pressure``).

    ``meta``: the run's :class:`analysis.core.runmeta.RunMeta`; its series is the file its
    ``meta.json`` names (``files.stress``), its rows ``stress_every`` steps apart.

    Raises
    ------
    ValueError
        If the run wrote no stress series.
    """
    if meta.stress_file is None:
        raise ValueError(
            f"{meta.run_dir}: the run wrote no stress series (response.stress_every_tc)"
        )
    series = read_stress_series(meta.run_dir / meta.stress_file)
    every = int(series["step"].iloc[1] - series["step"].iloc[0])
    depth = meta.L_z if meta.dimension == 3 else 1.0
    estimate = green_kubo(
        -series["P_xy"].to_numpy(),
        row_time=every * meta.dt,
        area=meta.L_x * meta.H * depth,
        # the Lees-Edwards box: v_wall = gamma_dot L_y, and H is L_y
        gamma_dot=meta.v_wall / meta.H,
        n_blocks=n_blocks,
    )
    row = {
        "nu": meta.nu,
        "v_wall": meta.v_wall,
        "seed": meta.seed,
        "force_per_pressure": meta.response.force_per_pressure,
        **estimate.__dict__,
    }
    return pd.DataFrame([row])


#: The run sets of a state that :func:`state_green_kubo` pools: every run with a stress series,
#: and the field-free continuations alone (the weak colour fields leave the shear stress alone
#: to first order; the two rows show it).
STATE_RUNS = ("all", "field-free")


def state_green_kubo(metas) -> pd.DataFrame:
    """The pooled Green-Kubo estimate of each state point of a set of response runs.

    Parameters
    ----------
    metas : iterable of analysis.core.runmeta.RunMeta
        Response runs; those without a stress series are left out.

    Returns
    -------
    DataFrame
        Per ``(nu, v_wall)`` and run set of :data:`STATE_RUNS` with at least two runs: ``nu,
        v_wall, runs, n_runs`` and the fields of :class:`GreenKubo`
        (:func:`pooled_green_kubo`; area and shear rate the runs' means, which differ by the
        packings' roundoff only).

    Raises
    ------
    ValueError
        If the runs of one state have different row intervals.
    """
    runs = [m for m in metas if m.stress_file is not None]
    groups: dict[tuple[float, float], list] = {}
    for meta in runs:
        groups.setdefault((round(meta.nu, 6), meta.v_wall), []).append(meta)
    rows = []
    for (nu, v_wall), members in sorted(groups.items()):
        loaded = []
        for meta in members:
            series = read_stress_series(meta.run_dir / meta.stress_file)
            every = int(series["step"].iloc[1] - series["step"].iloc[0])
            depth = meta.L_z if meta.dimension == 3 else 1.0
            loaded.append(
                (meta, -series["P_xy"].to_numpy(), every * meta.dt, meta.L_x * meta.H * depth)
            )
        row_times = np.array([r[2] for r in loaded])
        if not np.allclose(row_times, row_times[0], rtol=1e-9):
            raise ValueError(
                f"state nu={nu:g}, v={v_wall:g}: the runs' stress rows are {sorted(set(row_times))}"
                " tau apart; a pooled estimate needs one interval"
            )
        for name in STATE_RUNS:
            chosen = [r for r in loaded if name == "all" or r[0].response.force_per_pressure == 0]
            if len(chosen) < 2:
                continue
            estimate = pooled_green_kubo(
                [r[1] for r in chosen],
                row_time=float(row_times[0]),
                area=float(np.mean([r[3] for r in chosen])),
                gamma_dot=float(np.mean([r[0].v_wall / r[0].H for r in chosen])),
            )
            rows.append(
                {"nu": nu, "v_wall": v_wall, "runs": name, "n_runs": len(chosen)}
                | estimate.__dict__
            )
    return pd.DataFrame(rows)
