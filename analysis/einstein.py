"""Einstein-relation temperature: colour-field response and diffusion along the gradient.

Kondic and Behringer name the Einstein relation as an untried test of their
generalised temperature ("other possible tests of the generalization, as in sheared
foams").  This module turns dumps of a colour-field run into ``T_ER = D_y / mu_y`` and
the kinetic temperatures it is compared with.  Everything is numpy in, numpy out.

Units (LAMMPS lj, mean diameter ``d_m = 1``, mean disk mass ``m_d = 1``, time ``tau``):
lags and times [tau], displacements [d_m], mean-square displacements [d_m^2], the
colour force ``f`` [m_d d_m/tau^2], diffusion coefficients [d_m^2/tau], mobilities
[tau/m_d] (velocity per force), the response ``chi`` [tau^2/m_d] (displacement per
force) and temperatures [m_d (d_m/tau)^2] (an energy, ``k_B = 1``).

Protocol
--------
A periodic (Lees-Edwards) box is sheared along x, with the velocity gradient along y.
A *colour field* pushes half of the chosen disks with ``+f`` along y and the other half
with ``-f`` (no net force, so the shear is left alone).  Every disk carries a colour
``c = +1, -1`` or ``0`` (uncoloured) and a species label (e.g. light and heavy tracers
of 4x the mass).  The dumps give, frame by frame, each disk's id and *unwrapped* y
position (``yu``, or ``y + iy L_y``).  Only y is used: along x the shear flow
dominates the displacement.

Displacements (:class:`DisplacementAccumulator`)
------------------------------------------------
Frames come at a fixed interval ``dt_f``; lags are whole numbers of frames
``1 .. max_lag`` (:func:`default_lags` spaces them about evenly in ``log t``).  A *time
origin* is opened every ``origin_every`` frames.  Its displacements ``dy_i(t0, t) =
y_i(t0 + t) - y_i(t0)`` are taken at every lag, then the origin is closed.

Default ``origin_every = max_lag``: the windows ``[t0, t0 + max_lag]`` of successive
origins do not overlap.  For Markovian dynamics the origins are then independent, so
blocks of origins are too, and the block errors below need no correlation time.
Denser origins (a smaller ``origin_every``) reuse the data and lower the variance at the
long lags by a bounded factor (below 2 for Brownian motion), at proportional cost.  The
errors stay right as long as a block spans many ``max_lag``.  At most
``max_lag/origin_every + 1`` origins are open at any time.  That, times the number of
disks, is all the memory that grows with the lags; nothing grows with the run.

Two drifts are removed, at each origin and lag:

1. **Centre of mass.**  The whole packing may drift in y (a thermostat's noise, the
   round-off of the colour forces).  The mass-weighted mean displacement of *all*
   disks, ``dY(t0, t) = sum_j m_j dy_j / sum_j m_j``, is subtracted from every disk's
   displacement: ``dy'_i = dy_i - dY``.  For N independent equal disks this lowers the
   MSD by the factor ``1 - 1/N``, the finite-size offset of a momentum-conserving
   packing.  ``remove_com=False`` keeps the lab frame.
2. **Colour drift.**  Disks are grouped in *cells* of equal colour and species.  The
   MSD of a cell is the variance of ``dy'`` about the cell's own mean displacement
   ``<dy'>_cell(t)`` at that lag, the mean taken over all disks of the cell and all
   origins of the block: ``<(dy' - <dy'>_cell)^2>``.  For the colour cells
   ``<dy'>_cell = c mu f t``, which is the drift ``c <dy>_c`` removed.  The MSD of a
   group of cells (one species, or all coloured disks) is the pooled within-cell
   variance, ``sum_cells sum (dy' - <dy'>_cell)^2 / sum_cells n_cell``.  No
   ``n/(n-1)`` correction is applied: a cell's mean is taken over ``n`` = (disks) x
   (origins) samples, thousands in practice.

The accumulator stores, per block of origins, cell and lag, the sums
``n, sum dy', sum dy'^2``.  It keeps at most ``max_blocks`` blocks: when they are
full, neighbours are summed pairwise and the block length doubles.
:meth:`DisplacementAccumulator.results` regroups them into the ``B`` blocks of the
error analysis (:class:`DisplacementBlocks`).

Response, diffusion, temperature (:func:`einstein_estimate`)
------------------------------------------------------------
``chi(t) = (<dy>_+(t) - <dy>_-(t)) / (2 f)`` over the colour cells of the selection
(all species or one).  In the steady state ``chi = mu t`` at every lag: the drift is
steady.  ``MSD(t)`` is the drift-free MSD of the coloured disks of the selection.  The
long-time slopes give

``MSD ~ 2 D t + c``, ``chi ~ mu t + c'``, ``T_ER = D / mu``,

from unweighted least-squares lines over the same lags ``t_min <= t <= t_max``.  The
second estimator, ``T_slope``, is the least-squares slope of ``MSD`` against ``2 chi``
over those lags; it equals ``D/mu`` wherever both are straight lines.  The colour
response is the colour conductivity.  Its correlations between distinct disks cancel
to ``O(1/N)`` when the colours are split half and half, so ``mu`` is the
self-mobility that goes with the self-diffusion ``D``.

Fit range (:func:`fit_range`).  The MSD is ballistic (``~ t^2``) at short lags, and
caged (flatter than ``t``) in a dense packing.  Only its diffusive tail is fitted.  The
local log-log slope is ``alpha(t) = d ln MSD / d ln t`` (:func:`local_slope`: a
straight line through ``ln MSD`` against ``ln t`` over a factor 4 in ``t`` around each
lag, on the pooled MSD).  ``t_max`` is the largest lag held, or a value given.  ``t_min`` is the
smallest lag from which on *every* ``alpha`` up to ``t_max`` lies within ``slope_tol``
of 1 (default 0.1).  Asking for "from then on" rather than "first time" skips the point
where a ballistic MSD falls through ``alpha = 1`` on its way into a cage.  At least
``min_points`` lags (default 4) must remain, otherwise no estimate is made.  For an
exponential velocity memory ``alpha - 1 ~ tau_v / t``, so the default starts at about
``10 tau_v``.  The max lag of the accumulator caps ``t_max``.  Choose it as a fraction
of the run that leaves every block several origins: ``max_lag <= run / (B n)`` for
``n`` origins per block at the default spacing.  Alternatively a strain range
``gamma_min .. gamma_max`` of the user gives ``t = gamma / gamma_dot``
(:func:`strain_lag_range`).  The range is chosen once, on the pooled data, and kept for
every block.

Errors.  The origins are split into ``B`` consecutive blocks (default 10).  ``D`` and
``mu`` are the means of the blocks' own estimates.  Their errors are the standard error
of that mean, ``s_B / sqrt(B)``.  ``T_ER`` and ``T_slope`` are ratios, and a ratio of two
noisy block estimates is biased.  They are therefore computed from the block-mean
curves, and their errors come from the delete-one-block jackknife, which gives
``s_B / sqrt(B)`` for the linear ``D`` and ``mu``.  Where the mobility is not resolved,
``|mu| < 3 sigma_mu``, ``T_ER`` and ``T_slope`` are NaN and ``mobility_resolved`` is
False.  Independent seeds are combined by :func:`combine_seeds` (mean over seeds,
standard error ``s / sqrt(n_seeds)``).

Linear response (:func:`linear_response`).  ``T_ER`` is only defined in linear
response, where ``mu`` does not depend on ``f``.  Two independent runs at ``f`` and
``2f`` give ``z = (mu_2 - mu_1) / sqrt(err_1^2 + err_2^2)``.  They agree when
``|z| <= sigma`` (default 2); otherwise a table writes "nonlinear" rather than a
``T_ER``.
The check is on ``mu`` alone.  ``D_y`` along the field can grow with ``f`` while ``mu``
is still linear: collisions between disks driven in opposite directions spread them
along the field.  Compare ``D`` at ``f`` and ``2f`` too before quoting ``T_ER`` at the
percent level.

Kinetic temperatures (:func:`kinetic_temperature_y`, :func:`translational_temperature`)
---------------------------------------------------------------------------------------
Along y, ``T_ER`` compares with ``T_k,s = <m (v_y - <v_y>)^2>`` over species ``s``.
The 2D translational temperature is ``(1/2) <m (u'^2 + v'^2)>``.  Both take fluctuating
velocities, e.g. from :func:`group_fluctuations` (minus the mean of the disk's colour
and species cell, which removes the colour drift ``c mu f``), or, for x in a shear,
from the co-moving velocities of :mod:`analysis.energies`.  For a Langevin bath at
temperature ``T`` both are ``T``.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

#: The two colours of the field: +1 pushed along +y, -1 along -y (0 = uncoloured).
COLOURS = (1, -1)

#: Default tolerance on the local log-log slope of the MSD (:func:`fit_range`).
DEFAULT_SLOPE_TOL = 0.1

#: Default ratio of the longest to the shortest lag of a :func:`local_slope` window.
LOCAL_SPAN = 4.0

#: Default fewest lags in a fit range (:func:`fit_range`).
MIN_FIT_POINTS = 4

#: The mobility counts as resolved when ``|mu| >= RESOLVE_SIGMA * sigma_mu``.
RESOLVE_SIGMA = 3.0

#: Default number of blocks of time origins for the errors.
DEFAULT_BLOCKS = 10

#: Most blocks the accumulator keeps before merging neighbours (even).
MAX_STORED_BLOCKS = 64

#: Default lags per decade of :func:`default_lags`.
LAGS_PER_DECADE = 10

#: Default agreement threshold of :func:`linear_response` [standard errors].
LINEAR_SIGMA = 2.0

#: Relative tolerance on the regularity of the frame times.
_TIME_RTOL = 1e-6


def default_lags(max_lag: int, per_decade: int = LAGS_PER_DECADE) -> np.ndarray:
    """Lags ``1 .. max_lag`` [frames], about ``per_decade`` per decade of ``log t``.

    Parameters
    ----------
    max_lag : int
        Largest lag [frames], >= 1; always included.
    per_decade : int, optional
        Lags per decade before rounding to whole frames (duplicates are dropped, so
        the short lags are all the integers up to about ``per_decade / ln 10``).

    Returns
    -------
    ndarray of int
        Increasing unique lags [frames].
    """
    max_lag = int(max_lag)
    if max_lag < 1:
        raise ValueError(f"max_lag must be >= 1, got {max_lag}")
    n = max(2, int(math.ceil(per_decade * math.log10(max_lag))) + 1)
    lags = np.unique(np.rint(np.logspace(0.0, math.log10(max_lag), n)).astype(np.int64))
    return np.union1d(lags, [max_lag])


def _labels(values, n: int, name: str) -> np.ndarray:
    arr = np.asarray(values)
    if arr.shape != (n,):
        raise ValueError(f"{name} must have one entry per disk ({n}), got shape {arr.shape}")
    return arr


class DisplacementAccumulator:
    """Streaming y displacements of colour and species cells over time origins and lags.

    Feed the frames in time order with :meth:`add_frame`; :meth:`results` may be called
    at any time and gives the blocks of the origins completed so far.  See the module
    docstring for the definitions (origins, drifts removed, blocks).

    Parameters
    ----------
    ids : array_like of int, shape (N,)
        The disks' ids (unique).  Every frame must hold exactly these disks.
    colour : array_like of int, shape (N,)
        Colour of each disk: +1 (force ``+f`` along y), -1 (``-f``) or 0 (none).
    species : array_like, shape (N,), optional
        Species label of each disk (any hashable numpy dtype; default: one species 0).
    mass : array_like, shape (N,), optional
        Masses [m_d] for the centre-of-mass drift (default: all 1).
    lags : array_like of int, optional
        Lags [frames], >= 1 (default ``default_lags(100)``).
    origin_every : int, optional
        Frames between time origins (default: the largest lag, i.e. non-overlapping
        windows).
    remove_com : bool, optional
        Subtract the displacement of the packing's centre of mass (default True).
    max_blocks : int, optional
        Most blocks kept before pairwise merging (even, default 64).
    """

    def __init__(
        self,
        ids,
        colour,
        species=None,
        mass=None,
        lags=None,
        origin_every: int | None = None,
        remove_com: bool = True,
        max_blocks: int = MAX_STORED_BLOCKS,
    ):
        ids = np.asarray(ids, dtype=np.int64)
        if ids.ndim != 1 or np.unique(ids).size != ids.size:
            raise ValueError("ids must be a one-dimensional array of unique ids")
        n = ids.size
        colour = _labels(colour, n, "colour").astype(np.int64)
        if not np.all(np.isin(colour, (*COLOURS, 0))):
            raise ValueError("colour must be +1, -1 or 0")
        species = np.zeros(n, dtype=np.int64) if species is None else _labels(species, n, "species")
        mass = np.ones(n) if mass is None else _labels(mass, n, "mass").astype(float)
        lags = default_lags(100) if lags is None else np.unique(np.asarray(lags, dtype=np.int64))
        if lags.size == 0 or lags[0] < 1:
            raise ValueError("lags must be whole numbers of frames >= 1")
        if max_blocks < 2 or max_blocks % 2:
            raise ValueError(f"max_blocks must be an even number >= 2, got {max_blocks}")
        order = np.argsort(ids)
        self._ids = ids[order]
        self._ids_sorted_input = np.array_equal(order, np.arange(n))
        # cells: unique (colour, species) pairs, each disk's cell index
        species_names, species_code = np.unique(species[order], return_inverse=True)
        pairs, cell = np.unique(
            np.stack([colour[order], species_code]), axis=1, return_inverse=True
        )
        self._cell = cell.ravel()
        self.cell_colour = pairs[0]
        self.cell_species = species_names[pairs[1]]
        self._n_cells = pairs.shape[1]
        self._cell_size = np.bincount(self._cell, minlength=self._n_cells).astype(float)
        self._mass = mass[order]
        self._mass_total = self._mass.sum()
        self.lag_frames = lags
        self._lag_index = {int(lag): k for k, lag in enumerate(lags)}
        self.max_lag = int(lags[-1])
        self.origin_every = self.max_lag if origin_every is None else int(origin_every)
        if self.origin_every < 1:
            raise ValueError(f"origin_every must be >= 1, got {self.origin_every}")
        self.remove_com = bool(remove_com)
        self.max_blocks = int(max_blocks)
        self.origins_per_block = 1
        # sums per stored block, cell, lag: n, sum dy', sum dy'^2
        self._sums = np.zeros((3, self.max_blocks, self._n_cells, lags.size))
        self.n_origins = 0
        self.n_frames = 0
        self._t0 = None
        self._dt = None
        # open origins: [frame index, y at the origin, partial sums (3, cells, lags)]
        self._open: list[list] = []

    @property
    def frame_interval(self) -> float:
        """Time between frames [tau] (NaN before the second frame)."""
        return math.nan if self._dt is None else self._dt

    def _check_time(self, time: float) -> None:
        if self._t0 is None:
            self._t0 = time
            return
        if self._dt is None:
            if not time > self._t0:
                raise ValueError("frame times must increase")
            self._dt = time - self._t0
            return
        expected = self._t0 + self.n_frames * self._dt
        if abs(time - expected) > _TIME_RTOL * self._dt * max(1, self.n_frames):
            raise ValueError(
                f"frames must be evenly spaced: frame {self.n_frames} at t = {time}, "
                f"expected {expected}"
            )

    def _aligned(self, ids, y) -> np.ndarray:
        ids = np.asarray(ids, dtype=np.int64)
        y = np.asarray(y, dtype=float)
        if ids.shape != self._ids.shape or y.shape != ids.shape:
            raise ValueError(f"a frame must hold all {self._ids.size} disks, one y each")
        if np.array_equal(ids, self._ids):
            return y.copy()
        order = np.argsort(ids)
        if not np.array_equal(ids[order], self._ids):
            raise ValueError("a frame's ids differ from the accumulator's disks")
        return y[order]

    def _merge_blocks(self) -> None:
        # sum neighbouring blocks pairwise: memory stays bounded, block length doubles
        half = self.max_blocks // 2
        self._sums[:, :half] = self._sums[:, 0::2] + self._sums[:, 1::2]
        self._sums[:, half:] = 0.0
        self.origins_per_block *= 2

    def add_frame(self, time: float, ids, y_unwrapped) -> None:
        """Take one frame.

        Parameters
        ----------
        time : float
            Time of the frame [tau]; frames must be evenly spaced and in order.
        ids : array_like of int, shape (N,)
            Disk ids, any order.
        y_unwrapped : array_like, shape (N,)
            Unwrapped y position of each disk [d_m], in the order of ``ids``.
        """
        self._check_time(float(time))
        y = self._aligned(ids, y_unwrapped)
        frame = self.n_frames
        self.n_frames += 1
        if frame % self.origin_every == 0:
            self._open.append([frame, y, np.zeros((3, self._n_cells, self.lag_frames.size))])
        still_open = []
        for origin in self._open:
            start, y0, part = origin
            lag = frame - start
            k = self._lag_index.get(lag)
            if k is not None:
                dy = y - y0
                if self.remove_com:
                    dy -= np.dot(self._mass, dy) / self._mass_total
                part[0, :, k] = self._cell_size
                part[1, :, k] = np.bincount(self._cell, dy, minlength=self._n_cells)
                part[2, :, k] = np.bincount(self._cell, dy * dy, minlength=self._n_cells)
            if lag < self.max_lag:
                still_open.append(origin)
                continue
            # complete: every lag of this origin is in; file it under its block
            if self.n_origins // self.origins_per_block >= self.max_blocks:
                self._merge_blocks()
            self._sums[:, self.n_origins // self.origins_per_block] += part
            self.n_origins += 1
        self._open = still_open

    def results(self, n_blocks: int = DEFAULT_BLOCKS) -> DisplacementBlocks:
        """The completed origins regrouped into ``n_blocks`` consecutive blocks.

        Parameters
        ----------
        n_blocks : int, optional
            Blocks of the error analysis (default 10).  Stored blocks are grouped
            consecutively, as evenly as their number allows.

        Returns
        -------
        DisplacementBlocks

        Raises
        ------
        ValueError
            If fewer than ``n_blocks`` stored blocks hold origins (run longer, or
            open origins more often).
        """
        stored = -(-self.n_origins // self.origins_per_block)
        if stored < n_blocks:
            raise ValueError(
                f"{self.n_origins} completed origins fill {stored} blocks, fewer than "
                f"n_blocks = {n_blocks}"
            )
        groups = np.array_split(np.arange(stored), n_blocks)
        sums = np.stack([self._sums[:, g].sum(axis=1) for g in groups], axis=1)
        return DisplacementBlocks(
            lag_time=self.lag_frames * self.frame_interval,
            lag_frames=self.lag_frames.copy(),
            cell_colour=self.cell_colour.copy(),
            cell_species=self.cell_species.copy(),
            count=sums[0],
            sum_dy=sums[1],
            sum_dy2=sums[2],
            run_time=(self.n_frames - 1) * self.frame_interval,
            n_origins=self.n_origins,
        )


@dataclass(frozen=True)
class DisplacementBlocks:
    """Block sums of drift-free y displacements, per block, cell and lag.

    Attributes
    ----------
    lag_time : ndarray, shape (L,)
        Lags [tau].
    lag_frames : ndarray of int, shape (L,)
        Lags [frames].
    cell_colour : ndarray of int, shape (C,)
        Colour of each cell (+1, -1, 0).
    cell_species : ndarray, shape (C,)
        Species of each cell.
    count : ndarray, shape (B, C, L)
        Samples (disks x origins) per block, cell and lag.
    sum_dy : ndarray, shape (B, C, L)
        Sum of the centre-of-mass-free displacements ``dy'`` [d_m].
    sum_dy2 : ndarray, shape (B, C, L)
        Sum of ``dy'^2`` [d_m^2].
    run_time : float
        Time from the first to the last frame [tau].
    n_origins : int
        Completed time origins in all blocks.
    """

    lag_time: np.ndarray
    lag_frames: np.ndarray
    cell_colour: np.ndarray
    cell_species: np.ndarray
    count: np.ndarray
    sum_dy: np.ndarray
    sum_dy2: np.ndarray
    run_time: float
    n_origins: int

    @property
    def n_blocks(self) -> int:
        """Number of blocks ``B``."""
        return self.count.shape[0]

    @property
    def species(self) -> np.ndarray:
        """The species labels present, sorted."""
        return np.unique(self.cell_species)

    def _cells(self, colours, species) -> np.ndarray:
        mask = np.isin(self.cell_colour, colours)
        if species is not None:
            mask &= self.cell_species == species
        if not mask.any():
            raise ValueError(f"no disks of colours {colours} and species {species!r}")
        return mask

    def pooled(self) -> DisplacementBlocks:
        """All blocks summed into one (``B = 1``)."""
        return DisplacementBlocks(
            self.lag_time,
            self.lag_frames,
            self.cell_colour,
            self.cell_species,
            self.count.sum(axis=0, keepdims=True),
            self.sum_dy.sum(axis=0, keepdims=True),
            self.sum_dy2.sum(axis=0, keepdims=True),
            self.run_time,
            self.n_origins,
        )

    def mean_displacement(self, colour, species=None) -> np.ndarray:
        """``<dy'>(t)`` of the disks of one colour (and species) [d_m], shape (B, L)."""
        m = self._cells((colour,), species)
        return self.sum_dy[:, m].sum(axis=1) / self.count[:, m].sum(axis=1)

    def msd(self, colours=COLOURS, species=None) -> np.ndarray:
        """Drift-free MSD ``<(dy' - <dy'>_cell)^2>(t)`` [d_m^2], shape (B, L).

        Pooled over the cells of the given colours (default: both field colours; pass
        ``(0,)`` for the uncoloured disks) and of ``species`` (None: all), each cell about
        its own block mean at that lag.
        """
        m = self._cells(tuple(colours), species)
        n = self.count[:, m]
        within = self.sum_dy2[:, m] - self.sum_dy[:, m] ** 2 / n
        return within.sum(axis=1) / n.sum(axis=1)

    def chi(self, force: float, species=None) -> np.ndarray:
        """Response ``chi(t) = (<dy>_+ - <dy>_-) / (2 f)`` [tau^2/m_d], shape (B, L).

        ``force`` is the magnitude ``f`` of the colour force [m_d d_m/tau^2].
        """
        plus = self.mean_displacement(COLOURS[0], species)
        minus = self.mean_displacement(COLOURS[1], species)
        return (plus - minus) / (2.0 * force)


def local_slope(lag_time, msd, span: float = LOCAL_SPAN) -> np.ndarray:
    """Local log-log slope ``alpha(t) = d ln MSD / d ln t`` (dimensionless).

    At each lag ``t``, the least-squares slope of ``ln MSD`` against ``ln t`` over the
    lags in ``[t / sqrt(span), t sqrt(span)]`` (cut at the ends of the lags).  A window
    of a factor ``span`` rather than neighbouring lags keeps the noise of the long lags,
    where few independent origins remain, well below the tolerance of :func:`fit_range`.

    Parameters
    ----------
    lag_time : array_like, shape (L,)
        Lags [tau], increasing, > 0.
    msd : array_like, shape (L,)
        Mean-square displacement [d_m^2], > 0.
    span : float, optional
        Ratio of the largest to the smallest lag of each window (default 4).

    Returns
    -------
    ndarray, shape (L,)
        2 for ballistic, 1 for diffusive, below 1 for caged motion; NaN where the
        window holds a single lag.
    """
    log_t = np.log(np.asarray(lag_time, dtype=float))
    with np.errstate(divide="ignore", invalid="ignore"):
        log_m = np.log(np.asarray(msd, dtype=float))
    half = 0.5 * math.log(span)
    alpha = np.full(log_t.shape, np.nan)
    for k, centre in enumerate(log_t):
        w = np.abs(log_t - centre) <= half * (1.0 + 1e-12)
        if w.sum() >= 2:
            alpha[k] = _slope(log_t[w], log_m[w])
    return alpha


def fit_range(
    lag_time,
    msd,
    slope_tol: float = DEFAULT_SLOPE_TOL,
    t_max: float | None = None,
    min_points: int = MIN_FIT_POINTS,
    span: float = LOCAL_SPAN,
) -> tuple[float, float]:
    """The diffusive lags of an MSD: the fit range of :func:`einstein_estimate`.

    ``t_min`` is the smallest lag from which on every local slope
    (:func:`local_slope`) up to ``t_max`` lies within ``slope_tol`` of 1.

    Parameters
    ----------
    lag_time : array_like, shape (L,)
        Lags [tau], increasing.
    msd : array_like, shape (L,)
        Mean-square displacement [d_m^2] (the pooled one).
    slope_tol : float, optional
        Tolerance on ``|alpha - 1|`` (default 0.1).
    t_max : float, optional
        Largest lag fitted [tau] (default: the largest lag).
    min_points : int, optional
        Fewest lags a range must hold (default 4).
    span : float, optional
        Window of :func:`local_slope` (default 4).

    Returns
    -------
    (t_min, t_max) : tuple of float
        Lags [tau] bounding the range (both included), or ``(nan, nan)`` if no range
        of ``min_points`` lags qualifies.
    """
    lag_time = np.asarray(lag_time, dtype=float)
    if t_max is None:
        t_max = float(lag_time[-1])
    alpha = local_slope(lag_time, msd, span)
    inside = lag_time <= t_max
    good = np.abs(alpha - 1.0) <= slope_tol  # NaN compares False
    # walk down from t_max while the slope stays within tolerance
    idx = np.flatnonzero(inside)
    start = None
    for k in idx[::-1]:
        if not good[k]:
            break
        start = k
    if start is None or idx[-1] - start + 1 < min_points:
        return math.nan, math.nan
    return float(lag_time[start]), float(lag_time[idx[-1]])


def strain_lag_range(strain_min: float, strain_max: float, shear_rate: float):
    """A fit range given in strain: ``(gamma_min / gamma_dot, gamma_max / gamma_dot)``.

    Parameters
    ----------
    strain_min, strain_max : float
        Strains accumulated over a lag (dimensionless).
    shear_rate : float
        Shear rate ``gamma_dot`` [1/tau], > 0.

    Returns
    -------
    (t_min, t_max) : tuple of float
        Lags [tau], to pass as ``t_range`` to :func:`einstein_estimate`.
    """
    if not shear_rate > 0:
        raise ValueError(f"shear_rate must be > 0, got {shear_rate}")
    return strain_min / shear_rate, strain_max / shear_rate


def _slope(x, y) -> np.ndarray:
    """Least-squares slope of ``y`` against ``x`` along the last axis (broadcasting)."""
    dx = x - x.mean(axis=-1, keepdims=True)
    dy = y - y.mean(axis=-1, keepdims=True)
    return (dx * dy).sum(axis=-1) / (dx * dx).sum(axis=-1)


def _jackknife(stat, *curves) -> tuple[float, float]:
    """``stat`` of the block-mean curves and its delete-one-block jackknife error.

    ``curves`` are arrays of shape (B, L); ``stat`` maps their block means, each of
    shape (L,), to a float.  Returns ``(value, error)``; the error is NaN for ``B < 2``.
    """
    b = curves[0].shape[0]
    value = float(stat(*(c.mean(axis=0) for c in curves)))
    if b < 2:
        return value, math.nan
    totals = [c.sum(axis=0) for c in curves]
    reps = np.array(
        [stat(*((t - c[k]) / (b - 1) for t, c in zip(totals, curves))) for k in range(b)]
    )
    return value, float(math.sqrt((b - 1) / b * np.sum((reps - reps.mean()) ** 2)))


@dataclass(frozen=True)
class EinsteinEstimate:
    """The Einstein-relation estimators of one selection of disks.

    Attributes
    ----------
    D, D_err : float
        Diffusion coefficient along y and its standard error [d_m^2/tau].
    mu, mu_err : float
        Mobility along y and its standard error [tau/m_d].
    T_ER, T_ER_err : float
        ``D / mu`` and its jackknife error [m_d (d_m/tau)^2]; NaN if not resolved.
    T_slope, T_slope_err : float
        Slope of ``MSD`` against ``2 chi`` and its jackknife error [m_d (d_m/tau)^2].
    t_min, t_max : float
        The shortest and the longest lag fitted [tau] (the range bounds when fewer than two
        lags qualified; NaN if no range did).
    n_fit : int
        Lags in the fit range.
    n_blocks : int
        Blocks of the error analysis.
    mobility_resolved : bool
        ``|mu| >= resolve_sigma * mu_err``.
    flag : str
        Empty if all is well, else why ``T_ER`` is NaN ("no fit range", "too few
        blocks", "mobility not resolved").
    """

    D: float
    D_err: float
    mu: float
    mu_err: float
    T_ER: float
    T_ER_err: float
    T_slope: float
    T_slope_err: float
    t_min: float
    t_max: float
    n_fit: int
    n_blocks: int
    mobility_resolved: bool
    flag: str

    def as_dict(self) -> dict:
        """The fields as a plain dict (a table row)."""
        return asdict(self)


def einstein_estimate(
    blocks: DisplacementBlocks,
    force: float,
    species=None,
    *,
    t_range: tuple[float, float] | None = None,
    slope_tol: float = DEFAULT_SLOPE_TOL,
    t_max: float | None = None,
    min_points: int = MIN_FIT_POINTS,
    span: float = LOCAL_SPAN,
    resolve_sigma: float = RESOLVE_SIGMA,
) -> EinsteinEstimate:
    """``D_y``, ``mu_y``, ``T_ER = D_y/mu_y`` and ``T_slope`` with block errors.

    Parameters
    ----------
    blocks : DisplacementBlocks
        From :meth:`DisplacementAccumulator.results`.
    force : float
        Magnitude ``f`` of the colour force [m_d d_m/tau^2]; 0 for a field-free run, whose
        estimate has ``D`` only (``mu`` and the temperatures NaN, flag ``field-free``).
    species : optional
        Restrict to the coloured disks of this species (default: all coloured disks).
    t_range : (float, float), optional
        Fit range [tau] given by hand (e.g. :func:`strain_lag_range`); default: the rule
        of :func:`fit_range` on the pooled MSD.
    slope_tol, t_max, min_points, span
        Parameters of :func:`fit_range`.
    resolve_sigma : float, optional
        ``T_ER`` is NaN unless ``|mu| >= resolve_sigma * mu_err`` (default 3).

    Returns
    -------
    EinsteinEstimate
    """
    lag = blocks.lag_time
    msd = blocks.msd(species=species)
    field_free = force == 0.0  # a continuation without field: D only
    chi = blocks.chi(force if not field_free else 1.0, species=species)
    if t_range is None:
        pooled = blocks.pooled().msd(species=species)[0]
        t_range = fit_range(lag, pooled, slope_tol, t_max, min_points, span)
    t_min, t_hi = (float(t) for t in t_range)
    sel = (lag >= t_min) & (lag <= t_hi)
    n_fit = int(sel.sum())
    nan = math.nan
    if n_fit < 2:
        return EinsteinEstimate(
            *(nan,) * 8, t_min, t_hi, n_fit, blocks.n_blocks, False, "no fit range"
        )
    t = lag[sel]
    D, D_err = _jackknife(lambda m: _slope(t, m[sel]) / 2.0, msd)
    mu, mu_err = _jackknife(lambda c: _slope(t, c[sel]), chi)
    T_ER, T_ER_err = _jackknife(
        lambda m, c: _slope(t, m[sel]) / (2.0 * _slope(t, c[sel])), msd, chi
    )
    T_slope, T_slope_err = _jackknife(lambda m, c: _slope(2.0 * c[sel], m[sel]), msd, chi)
    flag = ""
    if blocks.n_blocks < 2:
        flag = "too few blocks"
    if field_free:  # no field, no mobility: the unperturbed diffusion alone
        mu = mu_err = nan
        flag = flag or "field-free"
    resolved = bool(abs(mu) >= resolve_sigma * mu_err) if not flag else False
    if not flag and not resolved:
        flag = "mobility not resolved"
    if flag:
        T_ER = T_ER_err = T_slope = T_slope_err = nan
    return EinsteinEstimate(
        D, D_err, mu, mu_err, T_ER, T_ER_err, T_slope, T_slope_err,
        float(t[0]), float(t[-1]), n_fit, blocks.n_blocks, resolved, flag,
    )  # fmt: skip


def einstein_by_species(blocks: DisplacementBlocks, force: float, **kwargs) -> dict:
    """:func:`einstein_estimate` for all coloured disks (key None) and for each species.

    Each species gets its own fit range unless ``t_range`` is given in ``kwargs``
    (the keywords of :func:`einstein_estimate`).

    Returns
    -------
    dict
        ``{None: EinsteinEstimate, species: EinsteinEstimate, ...}``.
    """
    out = {None: einstein_estimate(blocks, force, **kwargs)}
    for s in blocks.species:
        colours = set(blocks.cell_colour[blocks.cell_species == s].tolist())
        if set(COLOURS) <= colours:
            out[s.item() if hasattr(s, "item") else s] = einstein_estimate(
                blocks, force, s, **kwargs
            )
    return out


def combine_seeds(values, errors=None) -> tuple[float, float]:
    """Mean over independent seeds and its standard error.

    Parameters
    ----------
    values : array_like, shape (n,)
        One estimate per seed (any units); NaNs (unresolved seeds) are left out.
    errors : array_like, shape (n,), optional
        Their own (block) errors: a single seed's error, and the floor of the error of
        several.

    Returns
    -------
    (mean, error) : tuple of float
        Mean over the seeds and ``s / sqrt(n)`` with the sample standard deviation
        ``s`` (``ddof = 1``), or, where larger, the error the seeds' own errors give the
        mean, ``sqrt(sum err_i^2) / n``: with two or three seeds ``s`` is itself uncertain
        by 50-70 % and can come out far below the scatter each run shows; NaN if no seed
        is finite.
    """
    values = np.asarray(values, dtype=float)
    ok = np.isfinite(values)
    n = int(ok.sum())
    if n == 0:
        return math.nan, math.nan
    mean = float(values[ok].mean())
    own = None if errors is None else np.asarray(errors, dtype=float)[ok]
    if n == 1:
        return mean, math.nan if own is None else float(own[0])
    err = float(values[ok].std(ddof=1) / math.sqrt(n))
    if own is not None and np.all(np.isfinite(own)):
        err = max(err, float(np.sqrt(np.sum(own**2)) / n))
    return mean, err


def linear_response(mu_1, err_1, mu_2, err_2, sigma: float = LINEAR_SIGMA) -> tuple[bool, float]:
    """Do the mobilities at ``f`` and ``2f`` agree (linear response)?

    Parameters
    ----------
    mu_1, err_1 : float
        Mobility at ``f`` and its standard error [tau/m_d].
    mu_2, err_2 : float
        Mobility at ``2f`` and its standard error [tau/m_d] (an independent run).
    sigma : float, optional
        Largest ``|z|`` that still agrees (default 2).

    Returns
    -------
    (agrees, z) : tuple of (bool, float)
        ``z = (mu_2 - mu_1) / sqrt(err_1^2 + err_2^2)``; ``agrees`` is ``|z| <= sigma``
        (False if ``z`` is NaN).
    """
    err = math.hypot(float(err_1), float(err_2))
    z = (float(mu_2) - float(mu_1)) / err if err > 0 else math.nan
    return bool(abs(z) <= sigma), z


def group_fluctuations(velocity, mass, groups) -> np.ndarray:
    """Velocities minus the mass-weighted mean velocity of their group [d_m/tau].

    Parameters
    ----------
    velocity : array_like, shape (n,)
        One velocity component per sample [d_m/tau].
    mass : array_like, shape (n,)
        [m_d].
    groups : array_like, shape (n,)
        Group label per sample, e.g. the (colour, species) cell, so that a colour
        drift is removed; add the frame to remove each frame's own mean.

    Returns
    -------
    ndarray, shape (n,)
    """
    velocity = np.asarray(velocity, dtype=float)
    mass = np.asarray(mass, dtype=float)
    _, g = np.unique(np.asarray(groups), return_inverse=True)
    g = g.ravel()
    mean = np.bincount(g, mass * velocity) / np.bincount(g, mass)
    return velocity - mean[g]


def _per_species(values, species):
    if species is None:
        return float(np.mean(values))
    species = np.asarray(species)
    return {
        (s.item() if hasattr(s, "item") else s): float(np.mean(values[species == s]))
        for s in np.unique(species)
    }


def kinetic_temperature_y(mass, v_prime, species=None):
    """Kinetic temperature along y, ``T_k = <m v'^2>`` [m_d (d_m/tau)^2].

    Parameters
    ----------
    mass : array_like, shape (n,)
        [m_d].
    v_prime : array_like, shape (n,)
        Fluctuating y velocity ``v_y - <v_y>`` [d_m/tau] (:func:`group_fluctuations`).
    species : array_like, shape (n,), optional
        Species label per sample.

    Returns
    -------
    float or dict
        The mean over all samples, or ``{species: T_k,s}``.
    """
    mass = np.asarray(mass, dtype=float)
    v = np.asarray(v_prime, dtype=float)
    return _per_species(mass * v * v, species)


def translational_temperature(mass, u_prime, v_prime, species=None):
    """2D translational temperature ``(1/2) <m (u'^2 + v'^2)>`` [m_d (d_m/tau)^2].

    Parameters
    ----------
    mass : array_like, shape (n,)
        [m_d].
    u_prime, v_prime : array_like, shape (n,)
        Fluctuating x and y velocities [d_m/tau].
    species : array_like, shape (n,), optional
        Species label per sample.

    Returns
    -------
    float or dict
        The mean over all samples, or ``{species: T,s}``.
    """
    mass = np.asarray(mass, dtype=float)
    u = np.asarray(u_prime, dtype=float)
    v = np.asarray(v_prime, dtype=float)
    return _per_species(0.5 * mass * (u * u + v * v), species)


def block_mean(x, n_blocks: int = DEFAULT_BLOCKS) -> tuple[float, float]:
    """Mean of a time series and its error from ``n_blocks`` consecutive blocks.

    Parameters
    ----------
    x : array_like, shape (n,)
        Values in time order (e.g. a per-frame ``T_k``; any units).
    n_blocks : int, optional
        Blocks (default 10); each should be longer than the correlation time.

    Returns
    -------
    (mean, error) : tuple of float
        The mean of the block means and their standard error ``s_B / sqrt(B)``.
    """
    x = np.asarray(x, dtype=float)
    if x.ndim != 1 or x.size < n_blocks or n_blocks < 2:
        raise ValueError(f"need a 1-D series of at least n_blocks >= 2 values, got {x.shape}")
    means = np.array([b.mean() for b in np.array_split(x, n_blocks)])
    return float(means.mean()), float(means.std(ddof=1) / math.sqrt(n_blocks))
