"""What a snapshot draws: frames of a run with a per-disk energy, captured in the one pass.

Two per-disk quantities (:data:`QUANTITIES`), both in ``m_d (d_m/tau)^2``:

``kinetic`` (the default)
    The fluctuating kinetic energy about the local mean flow,
    ``e_kin' = m (u'^2 + v'^2)/2 + (m r^2/2) omega'^2/2``, the primes being
    deviations from the mass-weighted mean velocity (inertia-weighted mean
    spin) of the disk's cell over the analysis window that holds the frame:
    the per-disk summand of ``T_k`` (``beta = 1/2``), as in
    :mod:`analysis.runpass.histograms`.
``elastic``
    ``e_el = (k_n/2) sum_c x_c^2`` over the disk's contacts in the frame, the
    per-disk summand of ``E_e``.  Disks without a contact have 0.

:class:`SnapshotFrames` is the observer of the one pass
(:func:`analysis.runpass.stream.run_pass`) that keeps the first and the last analysed
frame of a run with both quantities; :func:`save_snapshots` writes them to the
run directory (:data:`analysis.core.rundir.SNAPSHOT_DATA`) and :func:`load_snapshots`
reads them back, so drawing a snapshot (:mod:`analysis.figures.snapshot`) reads no dump.
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from pathlib import Path

import numpy as np

from ..core import contact_law, rundir
from ..core.runmeta import RunLayout, RunMeta
from ..dumps import dumpformat
from ..frame import contacts, energies
from .stream import Window, WrittenObserver, run_pass

#: Per-disk colour quantities.
QUANTITIES = ("kinetic", "elastic")
DEFAULT_QUANTITY = "kinetic"


@dataclass
class SnapshotFrame:
    """One frame of a run with the per-disk colour quantity.

    Attributes
    ----------
    frame : int
        Frame index in the dumps (0 = step 0).
    time : float
        ``timestep * dt`` [tau].
    L_x : float
        Periodic length [d_m] (from ``meta.json``).
    atoms : AtomFrame
        The frame's atoms (rows sorted by id).
    contacts : ContactFrame
        The frame's contacts.
    quantity : str
        One of :data:`QUANTITIES`.
    value : ndarray, shape (n_atoms,)
        The quantity per atom [m_d (d_m/tau)^2]; NaN for wall disks.
    periodic_y : bool
        The Lees-Edwards box: y is periodic (contacts across it are drawn at both edges).
    """

    frame: int
    time: float
    L_x: float
    atoms: dumpformat.AtomFrame
    contacts: dumpformat.ContactFrame
    quantity: str
    value: np.ndarray
    periodic_y: bool = False


def check_quantity(quantity: str) -> None:
    """Refuse a colour quantity not in :data:`QUANTITIES` (before anything is read).

    Raises
    ------
    ValueError
        Naming the quantities there are.
    """
    if quantity not in QUANTITIES:
        raise ValueError(f"quantity must be one of {QUANTITIES}, got {quantity!r}")


def elastic_energy_per_disk(
    atoms: dumpformat.AtomFrame, contact_frame: dumpformat.ContactFrame, law
) -> np.ndarray:
    """``e_el`` of every flow disk, the energies of its contacts (``(k_n/2) sum_c x_c^2`` for
    linear springs; ``law`` as in :mod:`analysis.core.contact_law`) [m_d (d_m/tau)^2].

    A flow-flow contact counts for both disks, a flow-wall contact for the flow
    disk (:func:`analysis.frame.contacts.contact_instances`).

    Returns
    -------
    ndarray, shape (n_atoms,)
        Indexed like ``atoms``; 0 for flow disks without contacts, NaN for walls.
    """
    law = contact_law.as_law(law)
    inst = contacts.contact_instances(atoms, contact_frame, law)
    e = energies.sample_elastic_energy(inst.owner, inst.x, atoms.n_atoms, law, inst.pair)
    return np.where(atoms.type == dumpformat.TYPE_FLOW, e, np.nan)


def kinetic_fluctuation_per_disk(window: Window) -> list[np.ndarray]:
    """Fluctuating kinetic energy ``e_kin'`` of every flow disk in each frame of one window.

    The local mean flow is the mass-weighted mean velocity (and the ``m d^2``
    weighted mean spin) of each cell over all frames of the window, as in ``T_k``.

    Returns
    -------
    list of ndarray, shape (n_atoms,) each
        Per frame, indexed like its atoms [m_d (d_m/tau)^2]; NaN for walls.
    """
    s = window.samples
    e = energies.comoving_kinetic_energy(
        s["cell"], s["mass"], s["radius"], s["vx"], s["vy"], s["omegaz"],
        n_cells=window.layout.grid.n_cells, **window.three_d,
    )  # fmt: skip
    out, start = [], 0
    for f in window.frames:
        flow = f.atoms.type == dumpformat.TYPE_FLOW
        value = np.full(flow.size, np.nan)
        value[flow] = e[start : start + len(f.cell)]
        start += len(f.cell)
        out.append(value)
    return out


def window_snapshots(window: Window, quantity: str = DEFAULT_QUANTITY) -> list[SnapshotFrame]:
    """The frames of one window with their colour quantity.

    Raises
    ------
    ValueError
        For a quantity not in :data:`QUANTITIES`.
    """
    check_quantity(quantity)
    meta = window.layout.meta
    if quantity == "kinetic":
        values = kinetic_fluctuation_per_disk(window)
    else:
        values = [
            elastic_energy_per_disk(f.atoms, f.contact_frame, meta.contact) for f in window.frames
        ]
    return [
        SnapshotFrame(
            f.frame,
            f.time,
            meta.L_x,
            f.atoms,
            f.contact_frame,
            quantity,
            value,
            meta.is_lees_edwards,
        )  # fmt: skip
        for f, value in zip(window.frames, values)
    ]


#: The frames a run's snapshot shows: the first and the last analysed frame.
DRAWN = ("first", "last")


class SnapshotFrames(WrittenObserver):
    """Observer of the one pass: the first and the last analysed frame, both quantities.

    They are the first frame of the first analysed window and the last frame of the last
    one (the transient windows of a steady or sweep run are skipped).
    """

    name = "snapshots"
    files = {"snapshots": rundir.SNAPSHOT_DATA}

    def __init__(self, layout: RunLayout):
        self.layout = layout
        self.first_window = layout.n_transient
        self.last_window = len(layout.windows) - 1
        self.frames: dict[str, dict[str, SnapshotFrame]] = {}

    def observe(self, window: Window) -> None:
        for which, w, k in (("first", self.first_window, 0), ("last", self.last_window, -1)):
            if window.index == w:
                self.frames[which] = {q: window_snapshots(window, q)[k] for q in QUANTITIES}

    def result(self) -> dict[str, dict[str, SnapshotFrame]]:
        """``{"first" | "last": {quantity: SnapshotFrame}}``."""
        return self.frames


_ATOM_FIELDS = [f.name for f in fields(dumpformat.AtomFrame)]
_CONTACT_FIELDS = [f.name for f in fields(dumpformat.ContactFrame)]


def save_snapshots(path: str | Path, frames: dict[str, dict[str, SnapshotFrame]]) -> None:
    """Write the frames of :class:`SnapshotFrames` (NumPy ``.npz``, atomically)."""
    arrays = {}
    for which, by_quantity in frames.items():
        snap = by_quantity[DEFAULT_QUANTITY]
        # optional per-atom columns (a colour-field run's iy, colour) only where present
        arrays |= {
            f"{which}.atoms.{k}": getattr(snap.atoms, k)
            for k in _ATOM_FIELDS
            if getattr(snap.atoms, k) is not None
        }
        arrays |= {  # the z forces of a 3D run only where present
            f"{which}.contacts.{k}": getattr(snap.contacts, k)
            for k in _CONTACT_FIELDS
            if getattr(snap.contacts, k) is not None
        }
        arrays |= {f"{which}.value.{q}": s.value for q, s in by_quantity.items()}
        arrays |= {
            f"{which}.frame": snap.frame,
            f"{which}.time": snap.time,
            f"{which}.L_x": snap.L_x,
            f"{which}.periodic_y": snap.periodic_y,
        }
    with rundir.atomic_write(path, "wb") as fh:
        np.savez_compressed(fh, **arrays)


def load_snapshots(path: str | Path, quantity: str = DEFAULT_QUANTITY) -> list[SnapshotFrame]:
    """The first and the last analysed frame written by :func:`save_snapshots`.

    Raises
    ------
    ValueError
        For a quantity not in :data:`QUANTITIES`.
    """
    check_quantity(quantity)
    out = []
    with np.load(path) as data:

        def scalar(name, kind):
            return kind(data[name][()])

        for which in DRAWN:
            atoms = {
                k: data[f"{which}.atoms.{k}"] for k in _ATOM_FIELDS if f"{which}.atoms.{k}" in data
            }
            atoms["timestep"], atoms["tilt"] = int(atoms["timestep"]), float(atoms["tilt"])
            cont = {
                k: data[f"{which}.contacts.{k}"]
                for k in _CONTACT_FIELDS
                if f"{which}.contacts.{k}" in data
            }
            cont["timestep"] = int(cont["timestep"])
            out.append(
                SnapshotFrame(
                    scalar(f"{which}.frame", int),
                    scalar(f"{which}.time", float),
                    scalar(f"{which}.L_x", float),
                    dumpformat.AtomFrame(**atoms),
                    dumpformat.ContactFrame(**cont),
                    quantity,
                    data[f"{which}.value.{quantity}"],
                    scalar(f"{which}.periodic_y", bool),
                )
            )
    return out


def analysed_snapshots(
    run_dir: str | Path,
    settings=None,
    quantity: str = DEFAULT_QUANTITY,
    backend: str = "numpy",
) -> list[SnapshotFrame]:
    """The first and the last analysed frame of a run, from a pass of their own over the dumps.

    The workflow keeps the same frames in the run's one pass (:func:`save_snapshots`).

    Returns
    -------
    list of SnapshotFrame
        ``[first, last]``.
    """
    check_quantity(quantity)
    layout = RunMeta.read(run_dir).layout(settings)
    frames = run_pass(layout, [SnapshotFrames(layout)], backend)[SnapshotFrames.name]
    return [frames[which][quantity] for which in DRAWN]
