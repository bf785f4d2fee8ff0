"""Contact mechanics of one frame: branch vectors, force vectors, relative velocities, power.

For a contact between atoms ``i`` (the dump's ``id1``) and ``j`` (``id2``):

``d = r_i - r_j``
    The branch vector [d_m], minimum image in the periodic x direction;
    ``n = d / |d|`` points from ``j`` to ``i``.  In the Lees-Edwards geometry
    also in y: the image of ``j`` ``k`` boxes up is shifted along x by ``k``
    times the box tilt and moves along x at ``k`` times the image speed
    ``gamma_dot L_y`` (:class:`LeesEdwardsImages`).
``F``
    The full contact force on ``i`` due to ``j``, ``(fnx + ftx, fny + fty)``
    [m_d d_m / tau^2]; the force on ``j`` is ``-F``.  Its normal part is
    ``fn n`` with ``fn = F_el(x) - eta_n v_n`` (``F_el = k_n x`` for gran/hooke, ``K x^(3/2)``
    for Hertz, :mod:`analysis.core.contact_law`), its tangential part ``F_t = (ftx, fty)``.
``v_n = (v_i - v_j) . n``
    Normal relative velocity [d_m/tau], positive when the disks separate.
``du``
    Velocity of ``i``'s contact point relative to ``j``'s, rotation included
    [d_m/tau]: ``v_i - v_j - (a_i w_i + a_j w_j) (z x n)`` with ``a`` the lever arms at
    which LAMMPS applies the tangential force (the radii for gran/hooke, ``r - x/2`` for
    pair granular, :meth:`analysis.core.contact_law.ContactLaw.lever`) and ``w`` the spins
    about z.

In a 3D run (spheres, a box periodic in x and z) the vectors have three components: ``d``
takes the minimum image in x and z (and the Lees-Edwards image in y as above), ``F`` is
``(fnx + ftx, fny + fty, fnz + ftz)``, and ``du = v_i - v_j - (a_i w_i + a_j w_j) x n``
with ``w`` the spin vectors; with ``w = (0, 0, w_z)`` this is the 2D form.

Power (rates of energy per contact, [m_d d_m^2 / tau^3]):

``power_normal = (F_el(x) - fn) v_n = eta_n v_n^2``
    Dissipated by the normal dashpot (>= 0).
``power_friction = -F_t . du``
    Taken out of the motion by the tangential force: friction and tangential
    damping, plus the rate at which a tangential spring stores energy
    (bounded, so its mean vanishes in a steady state; the spring's energy itself,
    :meth:`ContactMechanics.tangential_spring_force`, is the per-particle ``E_e_t``).

``F . du = -d(e_el)/dt - power_normal - power_friction`` for each contact (``e_el`` the
normal spring's energy, ``k_n x^2/2`` or ``(2/5) K x^(5/2)``)
(``F . du`` is the work rate of the pair's forces on the two disks' motion, and
``v_n = -dx/dt``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..core import contact_law
from ..dumps.dumpformat import TYPE_FLOW, AtomFrame, ContactFrame
from ..dumps.readers import contact_atom_index


@dataclass
class ContactMechanics:
    """Per-contact mechanics of one frame (arrays of length ``n_contacts``).

    Attributes
    ----------
    i, j : ndarray of int64
        Row indices (into the atom frame) of ``id1`` and ``id2``.
    flow_i, flow_j : ndarray of bool
        Whether ``i`` / ``j`` is a flow disk (a wall contact has one False).
    d : ndarray, shape (n, D)
        Branch vector ``r_i - r_j`` [d_m] (``D`` = 2, or 3 in a 3D run).
    force : ndarray, shape (n, D)
        Full contact force on ``i`` [m_d d_m / tau^2].
    force_t : ndarray, shape (n, D)
        Its tangential part ``(ftx, fty[, ftz])``.
    x : ndarray
        Compression ``a_i + a_j - |d|`` [d_m].
    v_n : ndarray
        Normal relative velocity (> 0 separating) [d_m/tau].
    du : ndarray, shape (n, D)
        Relative velocity of the contact points, rotation included [d_m/tau].
    power_normal, power_friction : ndarray
        Dissipation by the normal dashpot, and the tangential force's power
        taken out of the motion (see the module notes) [m_d d_m^2/tau^3].
    pair : ndarray or None
        The contact law's pair factor of each contact (``K`` for Hertz; None for linear
        springs, :mod:`analysis.core.contact_law`).
    """

    i: np.ndarray
    j: np.ndarray
    flow_i: np.ndarray
    flow_j: np.ndarray
    d: np.ndarray
    force: np.ndarray
    force_t: np.ndarray
    x: np.ndarray
    v_n: np.ndarray
    du: np.ndarray
    power_normal: np.ndarray
    power_friction: np.ndarray
    pair: np.ndarray | None = None

    @property
    def n_contacts(self) -> int:
        """Number of contacts."""
        return len(self.i)

    @property
    def dimension(self) -> int:
        """2 or 3: the number of components of the vectors."""
        return self.d.shape[1]

    @property
    def dissipation(self) -> np.ndarray:
        """``power_normal + power_friction`` per contact [m_d d_m^2/tau^3]."""
        return self.power_normal + self.power_friction

    @property
    def wall(self) -> np.ndarray:
        """Whether the contact is between a flow disk and a wall disk."""
        return self.flow_i != self.flow_j

    @property
    def slip(self) -> np.ndarray:
        """Tangential part of ``du``, ``du - (du . n) n``: the velocity of ``i``'s contact
        point relative to ``j``'s in the contact plane (LAMMPS's ``vtr``), shape (n, D)
        [d_m/tau]."""
        n = self.d / np.sqrt(np.einsum("ij,ij->i", self.d, self.d))[:, None]
        return self.du - np.einsum("ij,ij->i", self.du, n)[:, None] * n

    def effective_mass(self, atoms: AtomFrame) -> np.ndarray:
        """``m_i m_j / (m_i + m_j)`` of each contact, the flow disk's mass at a wall (the
        pair styles' ``m_eff``: a frozen wall disk counts as infinitely heavy) [m_d]."""
        m_i, m_j = atoms.mass[self.i], atoms.mass[self.j]
        return np.where(
            self.flow_i & self.flow_j, m_i * m_j / (m_i + m_j), np.where(self.flow_i, m_i, m_j)
        )

    def tangential_spring_force(self, atoms: AtomFrame, contacts: ContactFrame, law) -> np.ndarray:
        """Magnitude of the tangential spring's force in each contact of the frame
        ``atoms, contacts`` (the dumped tangential force less its dashpot part,
        :meth:`analysis.core.contact_law.ContactLaw.tangential_spring_force`) [m_d d_m/tau^2]."""
        return contact_law.as_law(law).tangential_spring_force(
            contacts.ft, self.force_t, self.slip, self.effective_mass(atoms)
        )


def minimum_image(delta, period: float) -> np.ndarray:
    """``delta`` folded into ``[-period/2, period/2]`` (the nearest periodic image)."""
    delta = np.asarray(delta, dtype=float)
    return delta - period * np.round(delta / period)


@dataclass(frozen=True)
class LeesEdwardsImages:
    """The periodic images in y of a Lees-Edwards box, as the forces of a frame saw them.

    The image of a disk ``k`` boxes up sits at ``(x + k tilt, y + k L_y)`` and moves at
    ``(vx + k u_x, vy + k u_y)``.

    Attributes
    ----------
    L_y, tilt : float
        Box height and tilt factor ``xy`` [d_m].
    u_x, u_y : float
        Velocity of the image above the box relative to the box [d_m/tau]:
        ``u_x = gamma_dot L_y`` (the run's ``v_wall``), ``u_y = dL_y/dt`` (its ``vy_wall``,
        0 at fixed volume).
    """

    L_y: float
    tilt: float
    u_x: float
    u_y: float = 0.0

    def nearest(self, dx, dy, dvx, dvy) -> tuple[np.ndarray, ...]:
        """``(dx, dy, dvx, dvy)`` of ``r_i - r_j`` to the nearest image of ``j`` in y.

        ``k = round(dy / L_y)`` brings ``|dy|`` to at most ``L_y / 2``; ``dx`` is still to
        be folded in x (:func:`minimum_image`).
        """
        k = np.round(dy / self.L_y)
        return dx - k * self.tilt, dy - k * self.L_y, dvx - k * self.u_x, dvy - k * self.u_y


def forces_images(
    atoms: AtomFrame, contacts: ContactFrame, u_x: float, u_y: float, dt: float
) -> LeesEdwardsImages:
    """The images a frame's dumped contacts were computed with.

    fix deform changes the box at the end of a step, after the forces: in every frame but
    the first of a run (its setup) the ghost images the forces saw sit where the box of the
    step before put them, tilt ``xy - u_x dt`` and height ``L_y - u_y dt``.  Of that box and
    the dumped one, the one whose branch lengths across the boundary in y match the dump's
    ``dist`` is chosen; without such a contact the former.

    Parameters
    ----------
    atoms, contacts : AtomFrame, ContactFrame
        The same timestep.
    u_x, u_y : float
        Velocity of the image above the box relative to the box [d_m/tau]
        (:class:`LeesEdwardsImages`).
    dt : float
        Time step [tau].
    """
    lagged = LeesEdwardsImages(atoms.L_y - u_y * dt, atoms.tilt - u_x * dt, u_x, u_y)
    dumped = LeesEdwardsImages(atoms.L_y, atoms.tilt, u_x, u_y)
    i, j = contact_atom_index(atoms, contacts)
    dy = atoms.y[i] - atoms.y[j]
    across = np.abs(dy) > 0.5 * atoms.L_y
    if not across.any():
        return lagged
    dx, dy = atoms.x[i][across] - atoms.x[j][across], dy[across]
    mismatch = []
    for images in (lagged, dumped):
        ddx, ddy, _, _ = images.nearest(dx, dy, 0.0, 0.0)
        dist = np.hypot(minimum_image(ddx, atoms.L_x), ddy)
        if atoms.dimension == 3:  # the z image does not depend on the box in y
            dz = minimum_image(atoms.z[i][across] - atoms.z[j][across], atoms.L_z)
            dist = np.sqrt(dist * dist + dz * dz)
        mismatch.append(np.max(np.abs(dist - contacts.dist[across])))
    return (lagged, dumped)[int(np.argmin(mismatch))]


def contact_mechanics(
    atoms: AtomFrame,
    contacts: ContactFrame,
    law,
    images: LeesEdwardsImages | None = None,
) -> ContactMechanics:
    """Branch, force, relative velocity and power of every contact of a frame.

    Parameters
    ----------
    atoms, contacts : AtomFrame, ContactFrame
        The same timestep; the contact frame must carry the force vectors
        (``fnx fny ftx fty``).
    law : ContactLaw or float
        The run's contact law (:mod:`analysis.core.contact_law`; a float is the ``k_n``
        [m_d/tau^2] of linear springs).
    images : LeesEdwardsImages, optional
        Lees-Edwards geometry: branches and relative velocities go to the nearest image in
        y (:func:`forces_images`).  None (walls): y is not periodic.

    Returns
    -------
    ContactMechanics
        With 3-vectors for a 3D frame (spheres; :func:`_contact_mechanics_3d`).
    """
    law = contact_law.as_law(law)
    if atoms.dimension == 3:
        return _contact_mechanics_3d(atoms, contacts, law, images)
    i, j = contact_atom_index(atoms, contacts)
    dx, dy = atoms.x[i] - atoms.x[j], atoms.y[i] - atoms.y[j]
    dvx, dvy = atoms.vx[i] - atoms.vx[j], atoms.vy[i] - atoms.vy[j]
    if images is not None:
        dx, dy, dvx, dvy = images.nearest(dx, dy, dvx, dvy)
    d = np.column_stack((minimum_image(dx, atoms.L_x), dy))
    dist = np.hypot(d[:, 0], d[:, 1])
    n = d / dist[:, None]
    z_cross_n = np.column_stack((-n[:, 1], n[:, 0]))
    dv = np.column_stack((dvx, dvy))
    v_n = np.einsum("ij,ij->i", dv, n)
    x = atoms.radius[i] + atoms.radius[j] - dist
    pair = law.pair_factor(atoms.radius[i], atoms.radius[j])
    lever = (
        law.lever(atoms.radius[i], x) * atoms.omegaz[i]
        + law.lever(atoms.radius[j], x) * atoms.omegaz[j]
    )
    du = dv - lever[:, None] * z_cross_n
    force_t = np.column_stack((contacts.ftx, contacts.fty))
    force = np.column_stack((contacts.fnx, contacts.fny)) + force_t
    return _assemble(atoms, contacts, law, (i, j), d, x, v_n, du, force_t, force, pair)


def _contact_mechanics_3d(
    atoms: AtomFrame, contacts: ContactFrame, law, images: LeesEdwardsImages | None
) -> ContactMechanics:
    """:func:`contact_mechanics` of a 3D frame: minimum image in x and z (and the
    Lees-Edwards image in y), ``du = dv - (a_i w_i + a_j w_j) x n`` with the spin vectors.

    Raises
    ------
    ValueError
        If the contact dump lacks the z components of the forces.
    """
    if contacts.dimension != 3:
        raise ValueError(
            f"timestep {contacts.timestep}: a 3D atom frame needs the contact columns "
            "fnz, ftz, which the contact dump lacks"
        )
    i, j = contact_atom_index(atoms, contacts)
    dx, dy = atoms.x[i] - atoms.x[j], atoms.y[i] - atoms.y[j]
    dvx, dvy = atoms.vx[i] - atoms.vx[j], atoms.vy[i] - atoms.vy[j]
    if images is not None:
        dx, dy, dvx, dvy = images.nearest(dx, dy, dvx, dvy)
    dz = minimum_image(atoms.z[i] - atoms.z[j], atoms.L_z)
    d = np.column_stack((minimum_image(dx, atoms.L_x), dy, dz))
    dist = np.sqrt(np.einsum("ij,ij->i", d, d))
    n = d / dist[:, None]
    dv = np.column_stack((dvx, dvy, atoms.vz[i] - atoms.vz[j]))
    v_n = np.einsum("ij,ij->i", dv, n)
    x = atoms.radius[i] + atoms.radius[j] - dist
    pair = law.pair_factor(atoms.radius[i], atoms.radius[j])
    spin = spin_vectors(atoms)
    lever = (
        law.lever(atoms.radius[i], x)[:, None] * spin[i]
        + law.lever(atoms.radius[j], x)[:, None] * spin[j]
    )
    du = dv - np.cross(lever, n)
    force_t = np.column_stack((contacts.ftx, contacts.fty, contacts.ftz))
    force = np.column_stack((contacts.fnx, contacts.fny, contacts.fnz)) + force_t
    return _assemble(atoms, contacts, law, (i, j), d, x, v_n, du, force_t, force, pair)


def _assemble(atoms, contacts, law, pairs, d, x, v_n, du, force_t, force, pair):
    """The :class:`ContactMechanics` of a frame from its contacts' geometry and forces (2D or
    3D alike): flags of the flow partners, and the powers of the normal dashpot
    ``(F_el(x) - fn) v_n`` and of the tangential force ``-F_t . du``."""
    i, j = pairs
    return ContactMechanics(
        i=i,
        j=j,
        flow_i=atoms.type[i] == TYPE_FLOW,
        flow_j=atoms.type[j] == TYPE_FLOW,
        d=d,
        force=force,
        force_t=force_t,
        x=x,
        v_n=v_n,
        du=du,
        power_normal=(law.force(x, pair) - contacts.fn) * v_n,
        power_friction=-np.einsum("ij,ij->i", force_t, du),
        pair=pair,
    )


def spin_vectors(atoms: AtomFrame) -> np.ndarray:
    """``(omegax, omegay, omegaz)`` of every atom of a 3D frame, shape (n_atoms, 3) [1/tau]."""
    return np.column_stack((atoms.omegax, atoms.omegay, atoms.omegaz))


def velocity_vectors(atoms: AtomFrame, rows=slice(None)) -> np.ndarray:
    """Velocities of the atoms ``rows`` as vectors, shape (n, 2) or (n, 3) in 3D [d_m/tau]."""
    comps = (atoms.vx, atoms.vy) if atoms.dimension == 2 else (atoms.vx, atoms.vy, atoms.vz)
    return np.column_stack([c[rows] for c in comps])


def force_on_flow(mech: ContactMechanics) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Wall contacts seen from their flow disk.

    Returns
    -------
    flow_row, wall_row : ndarray of int64
        Atom rows of the flow disk and of the wall disk of every wall contact.
    force : ndarray, shape (n_wall_contacts, D)
        Contact force on the flow disk due to the wall disk [m_d d_m / tau^2].
    """
    wall = mech.wall
    flip = mech.flow_j[wall]  # id2 is the flow disk: the force on it is -F
    flow_row = np.where(flip, mech.j[wall], mech.i[wall])
    wall_row = np.where(flip, mech.i[wall], mech.j[wall])
    force = np.where(flip[:, None], -mech.force[wall], mech.force[wall])
    return flow_row, wall_row, force
