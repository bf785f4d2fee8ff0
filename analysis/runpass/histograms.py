"""Histograms and moments of per-particle energies over a run, accumulated in the one pass.

Per flow disk and frame, in the analysed windows (:class:`EnergyHistograms`, an
observer of :func:`analysis.runpass.stream.run_pass`):

``e_kin``
    Fluctuating kinetic energy ``m (u'^2 + v'^2)/2 + (m r^2/2) omega'^2 / 2``,
    primes relative to the cell-window mean (mass-weighted velocity,
    inertia-weighted spin, as in ``T_k``), so the mean shear flow is removed.
``e_el``
    ``(k_n/2) sum_c x_c^2`` over the disk's collisions in that frame
    (disks without contacts give 0 and are counted in ``n_zero``, not in
    the histogram when the bins are logarithmic).

Histograms accumulate into fixed bins (linear or logarithmic) chosen before
streaming; samples outside the bins are counted as under/overflow.  Moments
are accumulated with the pairwise update of Pebay (2008), so they are exact
to rounding whatever the run length.  Non-Gaussianity is reported as the
excess kurtosis (0 for a Gaussian) of the energies and of the velocity
fluctuation components ``u', v'``.  References for a 2D Maxwellian at
temperature T: ``u'`` Gaussian (excess kurtosis 0); translational ``e_kin``
exponential (skewness 2, excess kurtosis 6).
3D runs (spheres): ``e_kin`` is the spheres' co-moving kinetic energy (three translations,
three rotations with ``I = (2/5) m r^2``); the velocity moments are of the x and y
components, as in 2D (the third, ``w'``, is not histogrammed).
Units: energies in ``m_d (d_m/tau)^2``, velocities in ``d_m/tau``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from ..core import rundir
from ..core.runmeta import RunLayout
from ..frame import energies
from .stream import Window, WrittenObserver


@dataclass
class Moments:
    """Running count, mean and central moments M2..M4 of a stream of values."""

    n: int = 0
    mean: float = 0.0
    M2: float = 0.0
    M3: float = 0.0
    M4: float = 0.0

    def add(self, values) -> None:
        """Merge a batch of values (Pebay's pairwise formulas)."""
        v = np.asarray(values, dtype=float).ravel()
        if v.size == 0:
            return
        nb, mb = v.size, float(v.mean())
        d = v - mb
        M2b, M3b, M4b = float(d @ d), float(np.sum(d**3)), float(np.sum(d**4))
        na, n = self.n, self.n + nb
        delta = mb - self.mean
        M4 = (
            self.M4
            + M4b
            + delta**4 * na * nb * (na * na - na * nb + nb * nb) / n**3
            + 6 * delta**2 * (na * na * M2b + nb * nb * self.M2) / n**2
            + 4 * delta * (na * M3b - nb * self.M3) / n
        )
        M3 = (
            self.M3
            + M3b
            + delta**3 * na * nb * (na - nb) / n**2
            + 3 * delta * (na * M2b - nb * self.M2) / n
        )
        self.M2, self.M3, self.M4 = self.M2 + M2b + delta**2 * na * nb / n, M3, M4
        self.mean += delta * nb / n
        self.n = n

    @property
    def variance(self) -> float:
        """Population variance."""
        return self.M2 / self.n if self.n else np.nan

    @property
    def skewness(self) -> float:
        """``m3 / m2^(3/2)``."""
        return (self.M3 / self.n) / self.variance**1.5 if self.n and self.M2 > 0 else np.nan

    @property
    def excess_kurtosis(self) -> float:
        """``m4 / m2^2 - 3`` (0 for a Gaussian)."""
        return (self.M4 / self.n) / self.variance**2 - 3.0 if self.n and self.M2 > 0 else np.nan


def energy_bins(lo: float, hi: float, n_bins: int, log: bool = True) -> np.ndarray:
    """Bin edges from ``lo`` to ``hi``, logarithmic (``lo > 0``) or linear."""
    if log:
        if lo <= 0:
            raise ValueError(f"log bins need lo > 0, got {lo}")
        return np.logspace(np.log10(lo), np.log10(hi), n_bins + 1)
    return np.linspace(lo, hi, n_bins + 1)


@dataclass
class StreamingHistogram:
    """Counts in fixed bins plus under/overflow, zeros and moments of all samples.

    Attributes
    ----------
    edges : ndarray
        Bin edges (increasing).
    counts : ndarray of int64
        Samples per bin.
    underflow, overflow, n_zero : int
        Samples below the first edge, above the last, and exactly zero.
    moments : Moments
        Of every sample, zeros included.
    """

    edges: np.ndarray
    counts: np.ndarray = None
    underflow: int = 0
    overflow: int = 0
    n_zero: int = 0
    moments: Moments = field(default_factory=Moments)

    def __post_init__(self):
        self.edges = np.asarray(self.edges, dtype=float)
        if self.counts is None:
            self.counts = np.zeros(len(self.edges) - 1, dtype=np.int64)

    def add(self, values) -> None:
        """Add a batch of samples."""
        v = np.asarray(values, dtype=float).ravel()
        self.moments.add(v)
        self.n_zero += int(np.sum(v == 0))
        self.underflow += int(np.sum(v < self.edges[0]))
        self.overflow += int(np.sum(v > self.edges[-1]))
        self.counts += np.histogram(v, self.edges)[0]

    def table(self, name: str) -> pd.DataFrame:
        """Bins as a table: ``quantity, bin_lo, bin_hi, count, pdf``.

        The pdf is normalised over all samples.
        """
        width = np.diff(self.edges)
        n = max(self.moments.n, 1)
        return pd.DataFrame(
            {
                "quantity": name,
                "bin_lo": self.edges[:-1],
                "bin_hi": self.edges[1:],
                "count": self.counts,
                "pdf": self.counts / (n * width),
            }
        )


def window_energies(window: Window, law) -> dict[str, np.ndarray]:
    """Per-sample ``e_kin``, ``e_el``, ``u'``, ``v'`` of one window (``law`` the run's contact
    law, :mod:`analysis.core.contact_law`).  In a 3D run ``e_kin`` is the spheres' whole co-moving
    kinetic energy and ``u'``, ``v'`` are still the x and y components."""
    cat = window.samples
    m = cat["mass"]
    du, dv, _ = window.comoving
    return {
        "e_kin": window.comoving_kinetic_energy(),
        "e_el": energies.sample_elastic_energy(
            cat["inst_sample"], cat["inst_x"], len(m), law, cat["inst_pair"]
        ),
        "u": du,
        "v": dv,
    }


#: Default bins: logarithmic, this many per quantity ...
N_BINS = 60
#: ... spanning ``mean * 10**DECADES``, ``mean`` of the first analysed window.
DECADES = (-4.0, 2.0)


class EnergyHistograms(WrittenObserver):
    """Observer of the one pass: histograms and moments of per-particle energies.

    Only the analysed windows are taken.

    Parameters
    ----------
    layout : RunLayout
        The run (``k_n`` from its meta).
    n_bins : int
        Bins per quantity when edges are not given.
    log : bool
        Logarithmic bins (default) or linear.
    kin_edges, el_edges : array_like, optional
        Fixed bin edges [m_d (d_m/tau)^2].  By default the edges span
        ``mean * 10**decades`` (log) or ``[0, 10 mean]`` (linear), ``mean``
        taken from the first analysed window, so one pass suffices.
    decades : (float, float)
        Span of the default log bins around the first window's mean.
    """

    name = "energy_histograms"
    files = {"histograms": rundir.HISTOGRAMS_TABLE, "moments": rundir.MOMENTS_TABLE}

    def __init__(
        self,
        layout: RunLayout,
        n_bins: int = N_BINS,
        log: bool = True,
        kin_edges=None,
        el_edges=None,
        decades: tuple[float, float] = DECADES,
    ):
        self.law = layout.meta.contact
        self.n_bins, self.log, self.decades = n_bins, log, decades
        self.edges = {"e_kin": kin_edges, "e_el": el_edges}
        self.hists: dict[str, StreamingHistogram] = {}
        self.vel = {"u": Moments(), "v": Moments()}

    def observe(self, window: Window) -> None:
        e = window_energies(window, self.law)
        if not self.hists:
            for name, edges in self.edges.items():
                if edges is None:
                    mean = float(np.mean(e[name])) or 1.0
                    lo, hi = self.decades
                    edges = (
                        energy_bins(mean * 10**lo, mean * 10**hi, self.n_bins, True)
                        if self.log
                        else energy_bins(0.0, 10.0 * mean, self.n_bins, False)
                    )
                self.hists[name] = StreamingHistogram(edges)
        for name in self.hists:
            self.hists[name].add(e[name])
        for name in self.vel:
            self.vel[name].add(e[name])

    def result(self) -> tuple[pd.DataFrame, pd.DataFrame]:
        """The histograms and the moments.

        Returns
        -------
        hist : DataFrame
            ``quantity`` (``e_kin`` or ``e_el``), ``bin_lo, bin_hi, count, pdf``.
        moments : DataFrame
            One row per quantity (``e_kin, e_el, u, v``): ``n, mean, variance,
            skewness, excess_kurtosis, n_zero, underflow, overflow``.
        """
        hist = pd.concat([h.table(k) for k, h in self.hists.items()], ignore_index=True)
        rows = []
        for name, mom, h in [(k, h.moments, h) for k, h in self.hists.items()] + [
            (k, m, None) for k, m in self.vel.items()
        ]:
            rows.append(
                {
                    "quantity": name,
                    "n": mom.n,
                    "mean": mom.mean,
                    "variance": mom.variance,
                    "skewness": mom.skewness,
                    "excess_kurtosis": mom.excess_kurtosis,
                    "n_zero": h.n_zero if h else 0,
                    "underflow": h.underflow if h else 0,
                    "overflow": h.overflow if h else 0,
                }
            )
        return hist, pd.DataFrame(rows)
