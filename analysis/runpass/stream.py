"""One streaming pass over a run's dumps, shared by every observable.

:func:`iter_samples` reads the paired dumps frame by frame
(:func:`analysis.dumps.readers.iter_run_frames`), measures the gap from the walls,
assigns the disks to cells and attributes collisions to flow disks
(:class:`FrameSamples`); :func:`iter_windows` groups the frames into the
run's windows (:class:`Window`), holding one window at a time, so memory does
not grow with the run length.

:func:`run_pass` is the one pass: it hands each window to a list of
*observers*, in the spirit of MDAnalysis's ``AnalysisBase`` (prepare / per
frame / conclude) but as small classes with two methods,

- ``observe(window)``: take what it needs from one window;
- ``result()``: the observable, once every window has been seen;

and two attributes: ``name``, the key of its result in what :func:`run_pass` returns, and
``transient``, whether it wants the transient windows of a steady or sweep run too (the cell
table does, to show the approach to the steady state; the distributions do not).  An
observer whose result the workflow writes beside the dumps derives from
:class:`WrittenObserver` and declares its files there (the workflow's list of them is
:data:`analysis.runpass.per_run.OBSERVERS`).

The cell-window table (:class:`analysis.runpass.windows.CellTable`), the energy
histograms (:class:`analysis.runpass.histograms.EnergyHistograms`), the velocity
profile (:class:`analysis.runpass.profiles.VelocityProfile`) and the snapshot frames
(:class:`analysis.runpass.snapshot_data.SnapshotFrames`) are such observers; a new
per-frame observable is one more class, and the run's dumps are still parsed
once.

The contact mechanics of a frame (forces, branch pieces in the cells, wall
loads, energy budget) are computed on first use only, so an observer that
needs energies alone does not pay for the stress and the heat flux.

Energies are per particle in ``m_d (d_m/tau)^2``, lengths in ``d_m``, times
in ``tau``.
"""

from __future__ import annotations

from functools import cached_property
from typing import ClassVar, Iterator, Mapping, Protocol, Sequence

import numpy as np

from ..core.runmeta import RunLayout, RunMeta
from ..dumps import dumpformat, readers
from ..frame import budget, comoving, contacts, energies, gap, mechanics
from ..frame import stress as stress_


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
        ``A_flow / (L_x H)``; in 3D the spheres' volume over ``L_x L_z H``.
    strain : float
        Accumulated shear strain ``int v_wall / H dt`` since step 0.
    cell : ndarray of int64
        Flat cell id of each flow disk.
    mass, radius, vx, vy, omegaz : ndarray
        Per flow disk [m_d], [d_m], [d_m/tau], [1/tau].
    vz, omegax, omegay : ndarray or None
        3D runs: per flow sphere [d_m/tau], [1/tau] (:data:`SAMPLE_ARRAYS_3D`); None in 2D.
    inst_owner : ndarray of int64
        Flow-disk index (into the arrays above) of each collision instance.
    inst_x : ndarray
        Compression of each instance [d_m].
    inst_pair : ndarray or None
        The contact law's pair factor of each instance (None for linear springs).
    inst_e_t : ndarray
        Tangential-spring energy of each instance (0 for the viscous law) [m_d (d_m/tau)^2].
    cell_area : float
        Area of every cell in this frame [d_m^2]; in 3D its volume ``L_x L_z H / n_cells``
        [d_m^3] (the name is kept: it is what the per-area quantities divide by).
    atoms : AtomFrame
        The whole frame (walls included).
    contact_frame : ContactFrame
        The frame's contacts as dumped.
    atom_cell : ndarray of int64
        Cell of every atom (wall disks clipped into the edge strips).
    atom_s : ndarray
        Normalised height ``(y - bottom_inner) / H`` of every atom.

    The mechanics (computed on first use): ``mech`` (the contacts'
    :class:`~analysis.frame.mechanics.ContactMechanics`), ``pieces`` (branch pieces in
    the gap, :func:`analysis.frame.stress.branch_pieces`), ``frame_values`` (wall loads,
    :data:`analysis.frame.stress.WALL_LOAD_KEYS`, and energy budget,
    :data:`analysis.frame.budget.BUDGET_KEYS`), ``virial_cells`` (shape
    ``(n_cells, 4)``, :data:`analysis.frame.stress.COMPONENTS`, [m_d d_m^2/tau^2]),
    ``virial_system`` (shape ``(4,)``) and ``dissipation_cells`` (shape
    ``(n_cells,)``, [m_d d_m^2/tau^3]).
    """

    def __init__(self, frame, time, H, strain, atoms, contact_frame, layout: RunLayout, bottom):
        meta, grid = layout.meta, layout.grid
        self.frame, self.time, self.H, self.strain = frame, time, H, strain
        self.atoms, self.contact_frame = atoms, contact_frame
        self._meta, self._grid = meta, grid
        flow = atoms.type == dumpformat.TYPE_FLOW
        flow_index = np.cumsum(flow) - 1  # atom row -> flow-disk index
        self.atom_s = (atoms.y - bottom) / H
        self.atom_cell = grid.assign(self.atom_s, atoms.x)
        if meta.dimension == 2:
            self.nu = gap.flow_area(atoms) / (meta.L_x * H)
        else:
            self.nu = gap.flow_volume(atoms) / (meta.cross_section * H)
        self.cell = self.atom_cell[flow]
        self.mass = atoms.mass[flow]
        self.radius = atoms.radius[flow]
        self.vx = atoms.vx[flow]
        self.vy = atoms.vy[flow]
        self.omegaz = atoms.omegaz[flow]
        for name in SAMPLE_ARRAYS_3D:  # None in 2D
            values = getattr(atoms, name)
            setattr(self, name, None if values is None else values[flow])
        # the tangential springs' energy from the spring's part of F_t (the mechanics, which
        # every frame's virial and dissipation need anyway, give the contacts' slip)
        spring_force = self.mech.tangential_spring_force(atoms, contact_frame, meta.contact)
        inst = contacts.contact_instances(atoms, contact_frame, meta.contact, spring_force)
        self.inst_owner = flow_index[inst.owner]
        self.inst_x = inst.x
        self.inst_pair = inst.pair
        self.inst_e_t = inst.e_t
        if meta.dimension == 2:
            self.cell_area = meta.L_x * H / grid.n_cells
        else:
            self.cell_area = meta.cross_section * H / grid.n_cells

    @cached_property
    def _mechanics(self) -> tuple:
        return frame_mechanics(self.atoms, self.contact_frame, self.atom_s, self._grid, self._meta)

    @property
    def mech(self) -> mechanics.ContactMechanics:
        return self._mechanics[0]

    @property
    def pieces(self) -> tuple:
        return self._mechanics[1]

    @property
    def frame_values(self) -> dict:
        return self._mechanics[2]

    @cached_property
    def virial_cells(self) -> np.ndarray:
        return stress_.virial_of_pieces(self.mech, self.pieces, self._grid.n_cells)

    @cached_property
    def virial_system(self) -> np.ndarray:
        return stress_.contact_virial(self.mech)

    @cached_property
    def dissipation_cells(self) -> np.ndarray:
        return budget.cell_dissipation(self.mech, self.atom_cell, self._grid.n_cells)


def frame_mechanics(
    af, cf, s, grid, meta: RunMeta
) -> tuple[mechanics.ContactMechanics, tuple, dict]:
    """A frame's contacts, their branch pieces in the cells, and its wall loads and budget.

    Walls: plain y, the walls' loads and power.  Lees-Edwards: the Lees-Edwards image in y
    (image velocity ``(v_wall, vy_wall) = (gamma_dot, dL_y/dt / L_y) L_y``), branches across
    the periodic boundary, no wall loads (NaN) and the power of the deformation
    (:func:`analysis.frame.budget.frame_budget_lees_edwards`).
    """
    law = meta.contact
    if not meta.is_lees_edwards:
        mech = mechanics.contact_mechanics(af, cf, law)
        pieces = stress_.branch_pieces(mech, s, af.x, grid)
        return mech, pieces, stress_.wall_loads(af, mech) | budget.frame_budget(af, mech, law)
    images = mechanics.forces_images(af, cf, meta.v_wall, meta.vy_wall, meta.dt)
    mech = mechanics.contact_mechanics(af, cf, law, images)
    pieces = stress_.branch_pieces(mech, s, af.x, grid, lees_edwards=(af.L_y, images.tilt))
    frame_values = stress_.no_wall_loads() | budget.frame_budget_lees_edwards(
        af, mech, law, meta.v_wall / af.L_y, meta.vy_wall / af.L_y
    )
    return mech, pieces, frame_values


def iter_samples(
    layout: RunLayout, backend: str = "numpy", first_frame: int = 0
) -> Iterator[FrameSamples]:
    """Stream a run as :class:`FrameSamples`, one per frame from ``first_frame`` on.

    Frames before ``first_frame`` are read (the strain is accumulated over
    them) but not turned into samples.
    """
    meta = layout.meta
    strain, prev = 0.0, None
    for k, (af, cf) in enumerate(readers.iter_run_frames(meta, backend)):
        bottom, top = gap.gap_edges(af, meta)
        H = top - bottom
        t = af.timestep * meta.dt
        if prev is not None:  # trapezoid rule: exact for constant H, second order for a ramp
            strain += meta.v_wall * (t - prev[0]) * 0.5 * (1.0 / H + 1.0 / prev[1])
        prev = (t, H)
        if k >= first_frame:
            yield FrameSamples(k, t, H, strain, af, cf, layout, bottom)


#: Per-sample arrays of :class:`FrameSamples`, in the argument order of
#: :func:`analysis.frame.energies.cell_window_stats`.
SAMPLE_ARRAYS = ("cell", "mass", "radius", "vx", "vy", "omegaz")
#: Per-sample arrays of a 3D run besides :data:`SAMPLE_ARRAYS`: the keywords of
#: :func:`analysis.frame.energies.cell_window_stats` (None in 2D).
SAMPLE_ARRAYS_3D = ("vz", "omegax", "omegay")


def window_samples(buf: Sequence[FrameSamples]) -> dict[str, np.ndarray]:
    """One window's frames as flat arrays: :data:`SAMPLE_ARRAYS`, :data:`SAMPLE_ARRAYS_3D`
    (None in 2D), ``frame`` (index in the window of each sample), ``inst_sample`` (sample of
    each contact instance), ``inst_x``, ``inst_pair`` (None for linear springs) and
    ``inst_e_t``."""
    sizes = [len(f.cell) for f in buf]
    offsets = np.cumsum([0] + sizes[:-1])
    out = {name: np.concatenate([getattr(f, name) for f in buf]) for name in SAMPLE_ARRAYS}
    for name in SAMPLE_ARRAYS_3D:
        parts = [getattr(f, name) for f in buf]
        out[name] = None if parts[0] is None else np.concatenate(parts)
    out["frame"] = np.repeat(np.arange(len(buf)), sizes)
    out["inst_sample"] = np.concatenate([f.inst_owner + o for f, o in zip(buf, offsets)])
    out["inst_x"] = np.concatenate([f.inst_x for f in buf])
    pairs = [f.inst_pair for f in buf]
    out["inst_pair"] = None if any(p is None for p in pairs) else np.concatenate(pairs)
    out["inst_e_t"] = np.concatenate([f.inst_e_t for f in buf])
    return out


class Window:
    """One window of a run: its frames and what several observers share.

    Attributes
    ----------
    index : int
        Window index, counted from the first frame of the run.
    frames : list of FrameSamples
        The window's frames, in time order.
    transient : bool
        Whether the window holds a frame of the transient
        (:class:`analysis.core.runmeta.RunLayout`).
    layout : RunLayout
        The run's cells and windows.
    """

    def __init__(self, index: int, frames: list[FrameSamples], layout: RunLayout):
        self.index, self.frames, self.layout = index, frames, layout
        self.transient = index < layout.n_transient

    @cached_property
    def samples(self) -> dict[str, np.ndarray]:
        """The window's flow-disk samples as flat arrays (:func:`window_samples`)."""
        return window_samples(self.frames)

    @cached_property
    def comoving(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Velocities and spin of every sample about its cell's window mean flow
        (:func:`analysis.frame.comoving.comoving_velocities`) [d_m/tau], [1/tau]."""
        s = self.samples
        return comoving.comoving_velocities(
            s["cell"], s["mass"], s["radius"], s["vx"], s["vy"], s["omegaz"],
            n_cells=self.layout.grid.n_cells,
        )  # fmt: skip

    @cached_property
    def three_d(self) -> dict:
        """The 3D sample arrays as keywords (``vz``, ``omegax``, ``omegay`` of
        :func:`analysis.frame.energies.cell_window_stats`); empty in 2D."""
        s = self.samples
        if s["vz"] is None:
            return {}
        return {name: s[name] for name in SAMPLE_ARRAYS_3D}

    @cached_property
    def comoving_3d(self) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
        """3D runs: ``vz`` and the spins about x and y of every sample about its cell's window
        mean flow (:func:`analysis.frame.comoving.comoving_velocities_3d`) [d_m/tau], [1/tau];
        None in 2D.  :attr:`comoving` holds the x, y and spin-z components in both."""
        if not self.three_d:
            return None
        s = self.samples
        return comoving.comoving_velocities_3d(
            s["cell"], s["mass"], s["radius"], s["vz"], s["omegax"], s["omegay"],
            n_cells=self.layout.grid.n_cells,
        )  # fmt: skip

    def comoving_kinetic_energy(self) -> np.ndarray:
        """Every sample's kinetic energy about its cell's window mean flow, rotation included
        (:func:`analysis.frame.energies.kinetic_energy` of :attr:`comoving` and, in 3D,
        :attr:`comoving_3d`) [m_d (d_m/tau)^2]."""
        s = self.samples
        u, v, w = self.comoving
        extra = self.comoving_3d
        if extra is None:
            return energies.kinetic_energy(s["mass"], s["radius"], u, v, w)
        uz, wx, wy = extra
        return energies.kinetic_energy(s["mass"], s["radius"], u, v, w, vz=uz, omegax=wx, omegay=wy)

    @cached_property
    def H(self) -> float:
        """Window-mean gap [d_m]."""
        return float(np.mean([f.H for f in self.frames]))


def iter_windows(
    layout: RunLayout, backend: str = "numpy", include_transient: bool = False
) -> Iterator[Window]:
    """Stream the windows of a run, one :class:`Window` held at a time.

    Windows are counted from the first frame of the run (index 0).  The
    incomplete trailing window is skipped, and so are the transient windows
    unless ``include_transient`` (their frames are then read but not sampled).
    """
    wins = layout.windows
    first = 0 if include_transient else layout.n_transient
    frame_to_window = {f: w for w, rng in enumerate(wins) if w >= first for f in rng}
    buf: list[FrameSamples] = []
    for fs in iter_samples(layout, backend, first_frame=wins[first].start):
        w = frame_to_window.get(fs.frame)
        if w is None:
            continue  # the incomplete trailing window
        buf.append(fs)
        if len(buf) == len(wins[w]):
            yield Window(w, buf, layout)
            buf = []


class Observer(Protocol):
    """What :func:`run_pass` drives: one observable of a run."""

    #: Key of its result in what :func:`run_pass` returns (unique among the observers).
    name: str
    #: Whether the transient windows are handed to :meth:`observe` as well.
    transient: bool

    def observe(self, window: Window) -> None:
        """Take what the observable needs from one window."""

    def result(self):
        """The observable, after the last window."""


class WrittenObserver:
    """Base of an observer whose result the workflow writes beside the run's dumps.

    A subclass declares its :attr:`name`, its :attr:`files` (output key -> file name in the
    run directory, the names of :mod:`analysis.core.rundir`) and, if it applies to some
    protocols only, :attr:`protocols`; :meth:`outputs` keys its result by the files.  The
    analysis rules' outputs are built from these declarations, so a file name is typed once.
    """

    #: Key of the result in what :func:`run_pass` returns.
    name: ClassVar[str]
    #: Output key -> file name: one file holds the result, several the parts of a tuple
    #: result in order.
    files: ClassVar[Mapping[str, str]]
    #: The ``meta.json`` protocols of the runs it observes (None: every shear run).
    protocols: ClassVar[frozenset[str] | None] = None
    #: Whether the transient windows are handed to ``observe`` as well.
    transient: ClassVar[bool] = False

    @classmethod
    def applies_to(cls, protocol: str) -> bool:
        """Whether a run of ``protocol`` has this observable."""
        return cls.protocols is None or protocol in cls.protocols

    def outputs(self, result) -> dict[str, object]:
        """``result`` (what :meth:`result` returned) keyed by the output keys of :attr:`files`."""
        keys = tuple(self.files)
        if len(keys) == 1:
            return {keys[0]: result}
        return dict(zip(keys, result, strict=True))


def run_pass(
    layout: RunLayout, observers: Sequence[Observer], backend: str = "numpy"
) -> dict[str, object]:
    """Stream a run's dumps once and hand every window to every observer.

    Parameters
    ----------
    layout : RunLayout
        The run and its cells and windows (``RunMeta.read(run_dir).layout(settings)``).
    observers : sequence
        Objects with ``observe(window)``, ``result()``, ``name`` and ``transient``
        (:class:`Observer`), usually built from the same ``layout``; no two of one name.
    backend : {"numpy", "mdanalysis"}
        Per-atom dump parser (identical results).

    Returns
    -------
    dict
        ``observer.result()`` of each observer, keyed by its ``name`` (in the observers'
        order).

    Raises
    ------
    ValueError
        If two observers have one name.
    analysis.dumps.dumpformat.DumpError
        On truncated or inconsistent dumps.
    """
    names = [o.name for o in observers]
    if len(set(names)) != len(names):
        raise ValueError(f"observers must have distinct names, got {names}")
    # transient frames are sampled only if an observer asks for them
    with_transient = any(o.transient for o in observers)
    for window in iter_windows(layout, backend, include_transient=with_transient):
        for observer in observers:
            if observer.transient or not window.transient:
                observer.observe(window)
    return {observer.name: observer.result() for observer in observers}
