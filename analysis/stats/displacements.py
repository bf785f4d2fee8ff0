"""Displacements of the tracers of a colour-field run, by block of time origins.

The colour-field runs of the Einstein relation (:mod:`analysis.stats.einstein`) push half of the
chosen disks along +y and half along -y; this module accumulates their displacements
along y into the sums the estimators need, with memory that does not grow with the run.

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
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .means import DEFAULT_BLOCKS

#: The two colours of the field: +1 pushed along +y, -1 along -y (0 = uncoloured).
COLOURS = (1, -1)

#: Most blocks the accumulator keeps before merging neighbours (even).
MAX_STORED_BLOCKS = 64

#: Default lags per decade of :func:`default_lags`.
LAGS_PER_DECADE = 10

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
