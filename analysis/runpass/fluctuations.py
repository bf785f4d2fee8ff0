"""Histograms of the velocity fluctuations and of the contact forces, per block of windows.

:class:`FluctuationHistograms` is an observer of the one pass
(:func:`analysis.runpass.stream.run_pass`).  Over the analysed windows it accumulates

``u``, ``v``
    The velocity fluctuations ``u', v'`` about each cell's window mean flow (as in
    ``T_k``, :attr:`analysis.runpass.stream.Window.comoving`) [d_m/tau], in linear bins spanning
    ``+-`` :data:`VELOCITY_SPAN` rms of the first analysed window (an even number of
    bins, symmetric about 0, so the histogram folds into one of ``|u'|``);
``f_n``
    The normal force of every repulsive contact (``fn > 0``) of a flow disk, with another
    flow disk or with a wall disk, in every frame [m_d d_m/tau^2], in linear bins from 0 to
    :data:`FORCE_SPAN` times the mean of the first window with contacts;

and the power sums ``n, sum x, ..., sum x^4`` (:func:`analysis.stats.shapes.power_sums`) of
``u, v, f_n`` and of the per-particle energies ``e_kin, e_el``
(:func:`analysis.runpass.histograms.window_energies`), all kept per *block*: the analysed windows
cut into at most :data:`N_BLOCKS` runs of consecutive windows.  Blocks add up, so the
scaled distributions (the bin edges divided by the run's final rms or mean) and the
block-bootstrap errors of their shapes (:mod:`analysis.stats.shapes`) are computed later,
exactly, from the tables alone (:func:`analysis.study.distributions.distribution_tables`).

In a 3D run (spheres) ``u``, ``v`` are the x and y components (the z component is not
histogrammed) and ``e_kin`` is the spheres' whole co-moving kinetic energy.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from ..core import rundir
from ..core.runmeta import RunLayout
from ..dumps import dumpformat, readers
from ..stats import shapes
from .histograms import energy_bins, window_energies
from .stream import Window, WrittenObserver

#: Most blocks of consecutive analysed windows the run is cut into (fewer windows: one
#: block each).
N_BLOCKS = 10
#: Velocity bins: this many, over +- this many rms of the first analysed window.
VELOCITY_BINS, VELOCITY_SPAN = 160, 8.0
#: Force bins: this many, from 0 to this many means of the first window with contacts.
FORCE_BINS, FORCE_SPAN = 120, 12.0
#: The histogrammed quantities, and those with power sums only.
HISTOGRAMMED = ("u", "v", "f_n")
SUMMED = HISTOGRAMMED + ("e_kin", "e_el")


def window_forces(window: Window) -> np.ndarray:
    """Normal forces ``fn > 0`` of the window's contacts that touch a flow disk
    [m_d d_m/tau^2] (wall-wall pairs, should the dump hold any, left out)."""
    out = []
    for frame in window.frames:
        af, cf = frame.atoms, frame.contact_frame
        i, j = readers.contact_atom_index(af, cf)
        flow = (af.type[i] == dumpformat.TYPE_FLOW) | (af.type[j] == dumpformat.TYPE_FLOW)
        out.append(cf.fn[flow & (cf.fn > 0)])
    return np.concatenate(out) if out else np.zeros(0)


class FluctuationHistograms(WrittenObserver):
    """Observer of the one pass: per-block histograms of ``u', v', f_n`` and power sums.

    Only the analysed windows are taken.

    Parameters
    ----------
    layout : RunLayout
        The run (its analysed windows fix the blocks).
    n_blocks : int
        Most blocks (:data:`N_BLOCKS`).
    """

    name = "fluctuations"
    files = {
        "fluctuation_histograms": rundir.FLUCTUATION_HISTOGRAMS_TABLE,
        "fluctuation_moments": rundir.FLUCTUATION_MOMENTS_TABLE,
    }

    def __init__(self, layout: RunLayout, n_blocks: int = N_BLOCKS):
        self.law = layout.meta.contact
        self.first = layout.n_transient
        self.n_analysed = len(layout.analysed)
        self.n_blocks = max(1, min(n_blocks, self.n_analysed))
        self.edges: dict[str, np.ndarray] = {}
        self.counts: dict[str, np.ndarray] = {}
        self.sums = {q: np.zeros((self.n_blocks, len(shapes.SUM_COLUMNS))) for q in SUMMED}
        self.outside = {q: np.zeros((self.n_blocks, 2), dtype=np.int64) for q in HISTOGRAMMED}

    def _bins(self, name: str, values: np.ndarray) -> None:
        """Fix the bins of ``name`` from the first batch that has values."""
        if name in self.edges or values.size == 0:
            return
        if name == "f_n":
            edges = energy_bins(0.0, FORCE_SPAN * float(np.mean(values)), FORCE_BINS, log=False)
        else:
            width = VELOCITY_SPAN * (float(np.sqrt(np.mean(values * values))) or 1.0)
            edges = energy_bins(-width, width, VELOCITY_BINS, log=False)
        self.edges[name] = edges
        self.counts[name] = np.zeros((self.n_blocks, len(edges) - 1), dtype=np.int64)

    def observe(self, window: Window) -> None:
        block = (window.index - self.first) * self.n_blocks // self.n_analysed
        e = window_energies(window, self.law)
        values = {"u": e["u"], "v": e["v"], "f_n": window_forces(window)}
        values |= {"e_kin": e["e_kin"], "e_el": e["e_el"]}
        for name in SUMMED:
            self.sums[name][block] += shapes.power_sums(values[name])
        for name in HISTOGRAMMED:
            self._bins(name, values[name])
            if name in self.edges:
                edges, v = self.edges[name], values[name]
                self.counts[name][block] += np.histogram(v, edges)[0]
                self.outside[name][block] += [np.sum(v < edges[0]), np.sum(v > edges[-1])]

    def result(self) -> tuple[pd.DataFrame, pd.DataFrame]:
        """The per-block histograms and power sums.

        Returns
        -------
        hist : DataFrame
            ``quantity`` (``u, v, f_n``), ``block, bin_lo, bin_hi, count`` (a quantity
            never seen, e.g. forces of a run without contacts, has no rows).
        moments : DataFrame
            One row per quantity (``u, v, f_n, e_kin, e_el``) and block: ``n, s1, s2,
            s3, s4`` (:func:`analysis.stats.shapes.power_sums`), ``underflow, overflow``
            (samples outside the bins; 0 for the energies, histogrammed elsewhere).
        """
        hist = [
            pd.DataFrame(
                {
                    "quantity": name,
                    "block": np.repeat(np.arange(self.n_blocks), len(edges) - 1),
                    "bin_lo": np.tile(edges[:-1], self.n_blocks),
                    "bin_hi": np.tile(edges[1:], self.n_blocks),
                    "count": self.counts[name].ravel(),
                }
            )
            for name, edges in self.edges.items()
        ]
        rows = []
        for name in SUMMED:
            outside = self.outside.get(name, np.zeros((self.n_blocks, 2), dtype=np.int64))
            for b in range(self.n_blocks):
                row = dict(zip(shapes.SUM_COLUMNS, self.sums[name][b]))
                row["n"] = int(row["n"])
                rows.append(
                    {
                        "quantity": name,
                        "block": b,
                        **row,
                        "underflow": int(outside[b, 0]),
                        "overflow": int(outside[b, 1]),
                    }
                )
        columns = ["quantity", "block", "bin_lo", "bin_hi", "count"]
        hist = pd.concat(hist, ignore_index=True) if hist else pd.DataFrame(columns=columns)
        return hist, pd.DataFrame(rows)
