"""The frames of a run's two LAMMPS dumps: their columns, the atom types, and the frame classes.

Two files per run (named in its ``meta.json``, see :mod:`analysis.core.rundir`):

``atoms.dump.gz``
    ``dump custom``: ``id type radius mass x y z vx vy vz omegaz`` per atom,
    sorted by id, 17 significant digits; a 3D run (spheres) adds ``omegax omegay``,
    and the column ``omegax`` is what marks a dump as 3D (:data:`ATOM_COLUMNS_3D`).
``contacts.dump.gz``
    ``dump local``: ``id1 id2 dist fn ft fnx fny ftx fty``, one row per
    touching pair; ``(fnx + ftx, fny + fty)`` is the full contact force on
    ``id1`` due to ``id2``.  A 3D run adds ``fnz ftz`` (:data:`CONTACT_COLUMNS_3D`).
    ``dist`` has 17 significant digits, the forces 10 (dumps written before the forces
    were shortened have 17: both read alike).

Units are LAMMPS ``lj`` with ``d_m = 1``, mean-disk mass 1, time ``tau``.  Every
inconsistency a reader finds raises :class:`DumpError` naming the file and the timestep.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: Columns the analysis needs from the per-atom dump (z, vz are ignored in 2D).
ATOM_COLUMNS = ("id", "type", "radius", "mass", "x", "y", "vx", "vy", "omegaz")
#: Per-atom columns of a colour-field run (the Einstein relation): the image flag along y and
#: the colour; read where a dump has them (:attr:`AtomFrame.iy`, :attr:`AtomFrame.colour`).
TRACER_COLUMNS = ("iy", "v_colour")
#: Per-atom columns of a 3D dump (spheres) besides :data:`ATOM_COLUMNS`; ``omegax`` marks a
#: dump as 3D (a 2D dump has ``z`` and ``vz`` too, constant, and they are not read there).
ATOM_COLUMNS_3D = ("z", "vz", "omegax", "omegay")
#: The column whose presence makes a per-atom dump a 3D one.
MARK_3D = "omegax"
#: Columns the analysis needs from the per-contact dump.
CONTACT_COLUMNS = ("id1", "id2", "dist", "fn", "ft", "fnx", "fny", "ftx", "fty")
#: Per-contact columns of a 3D dump: the z components of the normal and tangential force.
CONTACT_COLUMNS_3D = ("fnz", "ftz")
#: Float columns of a contact frame (every column but the ids).
CONTACT_FLOAT_COLUMNS = CONTACT_COLUMNS[2:]
#: Atom types written by the templates.
TYPE_FLOW, TYPE_BOTTOM, TYPE_TOP = 1, 2, 3


class DumpError(ValueError):
    """A dump is truncated, corrupt or inconsistent; the message names file and timestep."""


@dataclass
class AtomFrame:
    """One frame of the per-atom dump, rows sorted by id.

    Attributes
    ----------
    timestep : int
        LAMMPS step of the frame.
    box : ndarray, shape (3, 2)
        ``[[xlo, xhi], [ylo, yhi], [zlo, zhi]]`` [d_m]: the box's own edges, also for a
        triclinic box (whose dump header holds the bounds of its bounding box, from
        which the edges are recovered).
    id, type : ndarray of int64
        Atom ids and types (1 flow, 2 bottom wall, 3 top wall).
    radius, mass : ndarray of float64
        [d_m] and [m_d].
    x, y : ndarray of float64
        Positions as LAMMPS writes them (x wrapped into the box) [d_m].
    vx, vy : ndarray of float64
        Velocities [d_m/tau].
    omegaz : ndarray of float64
        Angular velocity about z [1/tau].
    tilt : float
        Tilt factor ``xy`` of a triclinic box [d_m] (the Lees-Edwards shear: the periodic
        image above the box is shifted by ``tilt`` along x); 0 for an orthogonal box.
    z, vz : ndarray of float64 or None
        3D runs: position (z wrapped into the box) [d_m] and velocity along z [d_m/tau];
        None for a 2D dump.
    omegax, omegay : ndarray of float64 or None
        3D runs: angular velocity about x and y [1/tau]; None for a 2D dump.
    iy : ndarray of int64 or None
        Image flag along y (the unwrapped height is ``y + iy L_y``), where the dump has it
        (the colour-field runs, :data:`TRACER_COLUMNS`).
    colour : ndarray of int64 or None
        Colour of each atom in a colour-field run (+1, -1; 0 for none), where the dump has it.
    """

    timestep: int
    box: np.ndarray
    id: np.ndarray
    type: np.ndarray
    radius: np.ndarray
    mass: np.ndarray
    x: np.ndarray
    y: np.ndarray
    vx: np.ndarray
    vy: np.ndarray
    omegaz: np.ndarray
    tilt: float = 0.0
    iy: np.ndarray | None = None
    colour: np.ndarray | None = None
    z: np.ndarray | None = None
    vz: np.ndarray | None = None
    omegax: np.ndarray | None = None
    omegay: np.ndarray | None = None

    @property
    def dimension(self) -> int:
        """3 for a dump of spheres (it has ``omegax``), 2 for disks."""
        return 2 if self.omegax is None else 3

    @property
    def n_atoms(self) -> int:
        """Number of atoms in the frame."""
        return len(self.id)

    @property
    def L_x(self) -> float:
        """Periodic box length in x [d_m]."""
        return float(self.box[0, 1] - self.box[0, 0])

    @property
    def L_y(self) -> float:
        """Box height in y [d_m]."""
        return float(self.box[1, 1] - self.box[1, 0])

    @property
    def L_z(self) -> float:
        """Box depth in z [d_m]: periodic in a 3D run (1 for the 2D box from -0.5 to 0.5)."""
        return float(self.box[2, 1] - self.box[2, 0])


@dataclass
class ContactFrame:
    """One frame of the per-contact dump (one row per touching pair).

    Attributes
    ----------
    timestep : int
        LAMMPS step of the frame.
    id1, id2 : ndarray of int64
        Atom ids of the pair.
    dist : ndarray of float64
        Centre distance [d_m].
    fn, ft : ndarray of float64
        Signed normal force (> 0 repulsive; damping can make it negative) and
        the magnitude of the tangential force [m_d d_m / tau^2].
    fnx, fny, ftx, fty : ndarray of float64
        Normal and tangential force vectors on ``id1`` due to ``id2``
        [m_d d_m / tau^2]; the force on ``id2`` is their opposite.
    fnz, ftz : ndarray of float64 or None
        3D runs: their z components [m_d d_m / tau^2]; None for a 2D dump.
    """

    timestep: int
    id1: np.ndarray
    id2: np.ndarray
    dist: np.ndarray
    fn: np.ndarray
    ft: np.ndarray
    fnx: np.ndarray
    fny: np.ndarray
    ftx: np.ndarray
    fty: np.ndarray
    fnz: np.ndarray | None = None
    ftz: np.ndarray | None = None

    @property
    def dimension(self) -> int:
        """3 for a dump with the z components of the forces, else 2."""
        return 2 if self.fnz is None else 3

    @property
    def force_x(self) -> np.ndarray:
        """x component of the full contact force on ``id1`` [m_d d_m / tau^2]."""
        return self.fnx + self.ftx

    @property
    def force_y(self) -> np.ndarray:
        """y component of the full contact force on ``id1`` [m_d d_m / tau^2]."""
        return self.fny + self.fty

    @property
    def force_z(self) -> np.ndarray:
        """z component of the full contact force on ``id1`` (3D dumps only).

        Raises
        ------
        ValueError
            For a 2D dump (no ``fnz``, ``ftz``).
        """
        if self.fnz is None:
            raise ValueError(f"timestep {self.timestep}: a 2D contact dump has no fnz, ftz")
        return self.fnz + self.ftz

    @property
    def n_contacts(self) -> int:
        """Number of touching pairs."""
        return len(self.id1)
