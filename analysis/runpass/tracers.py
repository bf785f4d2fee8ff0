"""The Einstein-relation temperature of a colour-field run, measured in the one pass.

:class:`TracerResponse` is the observer of :func:`analysis.runpass.stream.run_pass` for a
response run (``meta.json`` has a ``response`` entry; template
``in.le_response.lmp``): in the analysed windows it feeds every frame's unwrapped
heights ``y + iy L_y`` to a :class:`analysis.stats.displacements.DisplacementAccumulator`, with
each disk's colour (from the dump) and species (light, or heavy where its areal
density is ``heavy_mass_ratio`` times the light disks'), and collects the kinetic
temperatures per species.  Its result is the run's ``einstein.csv``: one row for all
coloured disks and one per species, with ``D_y``, ``mu_y``, ``T_ER = D_y/mu_y`` and
``T_slope`` (:func:`analysis.stats.einstein.einstein_estimate`) beside

- ``T_ky``: ``<m v_y'^2>``, the kinetic temperature along the field direction, and
- ``T_k2``: ``(1/2) <m (u'^2 + v_y'^2)>``, the 2D translational one,

the primes being velocities about the cell-window mean flow (as in ``T_k``) with
each colour's mean drift ``c mu f`` removed too; their errors are block errors over
the windows.

Lags and origins: the longest lag is ``max_lag_strain`` (meta ``response``) of strain,
``max_lag_strain / gamma_dot``, rounded to whole frames; time origins are that far apart
(independent windows), so the analysed span holds about
``strain_analysed / max_lag_strain`` origins, grouped into at most
:data:`analysis.stats.means.DEFAULT_BLOCKS` blocks for the errors.

Fit range: the lags from ``fit_from_strain`` to ``max_lag_strain`` of strain (a strain
range, :func:`analysis.stats.einstein.strain_lag_range`, the same for every selection).  In a
sheared dense packing the displacement is ballistic, then caged or superdiffusive (a
plastic event moves a disk by a fraction of a diameter at once) up to a strain of order 1,
and diffusive beyond; the log-log slope of the pooled MSD over the fit range,
``msd_slope``, says how close to diffusive it is there (1: diffusive), and rows with
``|msd_slope - 1| >`` :data:`DIFFUSIVE_TOLERANCE` are flagged ``not diffusive``.

Units: lengths [d_m], times [tau], ``D`` [d_m^2/tau], ``mu`` [tau/m_d], temperatures
[m_d (d_m/tau)^2].
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from ..core import rundir
from ..core.dimension import require_2d
from ..core.runmeta import RunLayout
from ..dumps import dumpformat
from ..stats import displacements, einstein, kinetic, means
from .stream import Window, WrittenObserver

#: Species labels of a response run.
LIGHT, HEAVY = "light", "heavy"
#: Label of the row of all coloured disks.
ALL = "all"
#: Largest departure of the MSD's log-log slope from 1 over the fit range of a row that is
#: not flagged ``not diffusive``.
DIFFUSIVE_TOLERANCE = 0.2


def species_of(mass: np.ndarray, radius: np.ndarray, heavy_mass_ratio: float) -> np.ndarray:
    """``"light"`` or ``"heavy"`` per disk from its areal density ``m / (pi r^2)``.

    Heavy disks have ``heavy_mass_ratio`` times the density of the light ones; the
    threshold is the geometric mean of the two densities.
    """
    density = mass / (np.pi * radius**2)
    if heavy_mass_ratio <= 1.0:
        return np.full(mass.size, LIGHT, dtype=object)
    threshold = density.min() * math.sqrt(heavy_mass_ratio)
    return np.where(density > threshold, HEAVY, LIGHT).astype(object)


class TracerResponse(WrittenObserver):
    """Observer of the one pass: displacements and kinetic temperatures of a colour-field run.

    Parameters
    ----------
    layout : RunLayout
        A response run (``layout.meta.response`` not None).

    Raises
    ------
    ValueError
        If the run has no colour field.
    """

    name = "einstein"
    files = {"einstein": rundir.EINSTEIN_TABLE}
    protocols = frozenset({"response"})

    def __init__(self, layout: RunLayout):
        meta = layout.meta
        # the estimators, the species (mass over disk area) and the kinetic temperatures
        # per species are written for disks
        require_2d(
            meta.dimension,
            "analysis.stats.einstein",
            "the colour-field response (Einstein relation) is implemented for 2D runs only",
        )
        if meta.response is None:
            raise ValueError(f"{meta.run_dir}: not a response run (no 'response' in meta.json)")
        self.layout = layout
        self.force = meta.response.force
        self.heavy_mass_ratio = meta.response.heavy_mass_ratio
        frame_time = meta.sample_every * meta.dt
        shear_rate = meta.v_wall / meta.H
        self.max_lag = max(1, round(meta.response.max_lag_strain / shear_rate / frame_time))
        t_from, _ = einstein.strain_lag_range(
            meta.response.fit_from_strain, meta.response.max_lag_strain, shear_rate
        )
        # up to the longest lag itself: max_lag frames can be a hair longer than
        # max_lag_strain (2.0003 for 2), and a bound in strain then dropped it from the fit;
        # half a frame more keeps it whatever the round-off of the dumped times
        self.t_range = (t_from, (self.max_lag + 0.5) * frame_time)
        self._acc: displacements.DisplacementAccumulator | None = None
        self._temperatures: list[dict] = []

    def _start(self, atoms: dumpformat.AtomFrame) -> None:
        if atoms.iy is None or atoms.colour is None:
            raise ValueError(
                f"{self.layout.meta.atoms_path}: no {dumpformat.TRACER_COLUMNS} columns: "
                "not a colour-field dump (or read with the MDAnalysis backend, which "
                "does not read them)"
            )
        flow = atoms.type == dumpformat.TYPE_FLOW
        self._flow_ids = atoms.id[flow]
        self._colour = atoms.colour[flow]
        self._species = species_of(atoms.mass[flow], atoms.radius[flow], self.heavy_mass_ratio)
        self._acc = displacements.DisplacementAccumulator(
            self._flow_ids,
            self._colour,
            species=self._species.astype(str),
            mass=atoms.mass[flow],
            lags=displacements.default_lags(self.max_lag),
        )

    def observe(self, window: Window) -> None:
        for f in window.frames:
            atoms = f.atoms
            if self._acc is None:
                self._start(atoms)
            flow = atoms.type == dumpformat.TYPE_FLOW
            y = atoms.y[flow] + atoms.iy[flow] * atoms.L_y
            self._acc.add_frame(f.time, atoms.id[flow], y)
        self._temperatures.append(self._window_temperatures(window))

    def _window_temperatures(self, window: Window) -> dict:
        """``T_ky`` and ``T_k2`` per species in one window (velocities about the cell-window
        mean flow, each colour's drift removed)."""
        u, v, _ = window.comoving
        mass = window.samples["mass"]
        n_frames = len(window.frames)
        colour = np.tile(self._colour, n_frames)
        species = np.tile(self._species.astype(str), n_frames)
        groups = np.unique(np.char.add(species, colour.astype(str)), return_inverse=True)[1]
        v = kinetic.group_fluctuations(v, mass, groups)
        out = {
            f"T_ky_{ALL}": kinetic.kinetic_temperature_y(mass, v),
            f"T_k2_{ALL}": kinetic.translational_temperature(mass, u, v),
        }
        out |= {f"T_ky_{s}": t for s, t in kinetic.kinetic_temperature_y(mass, v, species).items()}
        by_species = kinetic.translational_temperature(mass, u, v, species)
        out |= {f"T_k2_{s}": t for s, t in by_species.items()}
        return out

    def result(self) -> pd.DataFrame:
        """One row per selection (``all``, ``light``, ``heavy``): the estimates of
        :func:`analysis.stats.einstein.einstein_estimate`, ``T_ky``, ``T_k2`` with errors,
        ``n_disks``, ``force``, ``force_per_pressure``, ``max_lag`` [tau]."""
        n_origins = self._acc.n_origins
        if n_origins < 2:
            raise ValueError(
                f"{self.layout.meta.run_dir}: {n_origins} complete time origin(s) of "
                f"{self._acc.max_lag} frames in the analysed windows; a block error needs 2 "
                "or more: raise response.strain or lower response.max_lag_strain"
            )
        blocks = self._acc.results(min(means.DEFAULT_BLOCKS, n_origins))
        # the fit range ends at the longest lag held (the rounding to whole frames)
        t_range = (self.t_range[0], min(self.t_range[1], blocks.lag_time[-1]))
        estimates = einstein.einstein_by_species(blocks, self.force, t_range=t_range)
        pooled = blocks.pooled()
        temps = pd.DataFrame(self._temperatures)
        n_blocks = min(means.DEFAULT_BLOCKS, len(temps))

        def windows_mean(values) -> tuple[float, float]:
            if n_blocks < 2:  # one window: no error from blocks
                return float(np.mean(values)), math.nan
            return means.block_mean(values, n_blocks)

        rows = []
        for key, est in estimates.items():
            name = ALL if key is None else str(key)
            row = {"species": name, **est.as_dict()}
            row["msd_slope"] = msd_slope(pooled, key, t_range)
            if not row["flag"] and abs(row["msd_slope"] - 1.0) > DIFFUSIVE_TOLERANCE:
                row["flag"] = "not diffusive"
            for q in ("T_ky", "T_k2"):
                row[q], row[f"{q}_err"] = windows_mean(temps[f"{q}_{name}"])
            row["n_disks"] = int(
                self._species.size if key is None else np.sum(self._species == name)
            )
            rows.append(row)
        table = pd.DataFrame(rows)
        table.insert(1, "force", self.force)
        table.insert(2, "force_per_pressure", self.layout.meta.response.force_per_pressure)
        table["max_lag"] = self._acc.max_lag * self._acc.frame_interval
        return table


def msd_slope(pooled: displacements.DisplacementBlocks, species, t_range) -> float:
    """Log-log slope of the pooled MSD of ``species`` (None: all) over the lags in
    ``t_range`` [tau]: 1 where the motion is diffusive, > 1 superdiffusive."""
    lag = pooled.lag_time
    sel = (lag >= t_range[0]) & (lag <= t_range[1])
    msd = pooled.msd(species=species)[0][sel]
    if sel.sum() < 2 or not np.all(msd > 0):
        return math.nan
    return float(np.polyfit(np.log(lag[sel]), np.log(msd), 1)[0])
