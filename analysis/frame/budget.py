"""Energy budget of a frame: power of the walls, dissipation, mechanical energy.

For the flow disks, with ``E = E_kin + E_el`` (kinetic energy, translation and
rotation, in the lab frame, plus the normal springs' energy of every contact, wall
contacts included: ``k_n x^2/2``, or ``(2/5) K x^(5/2)`` with Hertz contacts),

``dE/dt = P_in - D``

exactly: ``P_in = sum over wall contacts of F . u_wall`` is the work rate of
the walls on the flow (``F`` the force on the flow disk, ``u_wall`` the
velocity of the wall disk; the bottom wall is at rest), and
``D = sum_c (power_normal + power_friction)`` (:mod:`analysis.frame.mechanics`).
The tangential springs' stored energy is inside ``D`` (the dump does not hold
their stretch); it is bounded, so over a steady run it averages out.

Dissipation is also attributed to cells (:func:`cell_dissipation`): a
flow-flow contact gives half to each disk's cell, a wall contact all of it to
its flow disk's cell (the wall disks belong to no cell).

3D runs (spheres): the same with 3-vectors (the walls' power ``F . u_wall`` with the z
components) and the spheres' kinetic energy, translation and the three spins
(:func:`analysis.frame.energies.kinetic_energy`).
"""

from __future__ import annotations

import numpy as np

from ..core import contact_law
from ..dumps.dumpformat import TYPE_FLOW, TYPE_TOP, AtomFrame
from .energies import kinetic_energy
from .mechanics import ContactMechanics, force_on_flow, velocity_vectors

#: Keys of :func:`frame_budget` [m_d d_m^2/tau^3 for rates, m_d d_m^2/tau^2 for energies].
BUDGET_KEYS = ("P_in", "P_in_top", "D_rate", "D_rate_normal", "D_rate_friction", "E_total")


def _budget(p_in, p_in_top, mech: ContactMechanics, e_kin, law) -> dict[str, float]:
    """:data:`BUDGET_KEYS` from the power input, the contacts and the disks' kinetic energies."""
    d_normal = float(mech.power_normal.sum())
    d_friction = float(mech.power_friction.sum())
    return {
        "P_in": p_in,
        "P_in_top": p_in_top,
        "D_rate": d_normal + d_friction,
        "D_rate_normal": d_normal,
        "D_rate_friction": d_friction,
        "E_total": float(e_kin.sum() + contact_law.as_law(law).total_energy(mech.x, mech.pair)),
    }


def frame_budget(atoms: AtomFrame, mech: ContactMechanics, law) -> dict[str, float]:
    """Wall power, dissipation rate and mechanical energy of the flow in one frame.

    Parameters
    ----------
    atoms : AtomFrame
    mech : ContactMechanics
        Of the same frame.
    law : ContactLaw or float
        The contact law (:mod:`analysis.core.contact_law`; a float is the ``k_n`` [m_d/tau^2] of
        linear springs).

    Returns
    -------
    dict
        ``P_in`` (both walls), ``P_in_top`` (the moving wall alone), ``D_rate``
        ``= D_rate_normal + D_rate_friction``, and ``E_total`` (system totals,
        not per particle).
    """
    _, wall_row, force = force_on_flow(mech)
    if atoms.dimension == 2:
        u_wall = np.column_stack((atoms.vx[wall_row], atoms.vy[wall_row]))
    else:
        u_wall = velocity_vectors(atoms, wall_row)
    power = np.einsum("ij,ij->i", force, u_wall)
    flow = atoms.type == TYPE_FLOW
    e_kin = kinetic_energy(
        atoms.mass[flow], atoms.radius[flow], atoms.vx[flow], atoms.vy[flow], atoms.omegaz[flow],
        **flow_three_d(atoms, flow),
    )  # fmt: skip
    p_in_top = float(power[atoms.type[wall_row] == TYPE_TOP].sum())
    return _budget(float(power.sum()), p_in_top, mech, e_kin, law)


def frame_budget_lees_edwards(
    atoms: AtomFrame,
    mech: ContactMechanics,
    law,
    gamma_dot: float,
    strain_rate_y: float = 0.0,
) -> dict[str, float]:
    """:func:`frame_budget` of bulk shear in a periodic box (Lees-Edwards), no walls.

    The kinetic energy is taken about the affine flow ``u = (gamma_dot, eps_y) (y - ylo)``,
    with ``eps_y = (dL_y/dt) / L_y`` (0 at fixed volume), which a disk keeps when it crosses
    the boundary in y (its velocity is shifted by the image's there, so the lab-frame energy
    jumps).  With ``c = v - u`` and ``W_ay = sum_i m c_a c_y + sum_c F_a d_y`` the power of
    the deformation is ``P_in = -(gamma_dot W_xy + eps_y W_yy)``, i.e.
    ``-sigma_xy gamma_dot L_x L_y`` at fixed volume, with ``sigma`` compressive-positive
    (:mod:`analysis.frame.stress`), and ``dE/dt = P_in - D`` exactly as for the walls (the
    constant offset of ``u`` does not matter: the total ``sum_i m c_y`` stays 0).

    Parameters
    ----------
    atoms : AtomFrame
    mech : ContactMechanics
        Of the same frame, with the Lees-Edwards images
        (:func:`analysis.frame.mechanics.contact_mechanics` with ``images``).
    law : ContactLaw or float
        The contact law (:mod:`analysis.core.contact_law`; a float is the ``k_n`` [m_d/tau^2] of
        linear springs).
    gamma_dot : float
        Shear rate of the deformation [1/tau].
    strain_rate_y : float
        ``(dL_y/dt) / L_y`` [1/tau]: < 0 while the box is compressed (the ramp).

    Returns
    -------
    dict
        :data:`BUDGET_KEYS`; ``P_in_top`` (no moving wall) is NaN.
    """
    flow = atoms.type == TYPE_FLOW
    m, height = atoms.mass[flow], atoms.y[flow] - atoms.box[1, 0]
    c_x = atoms.vx[flow] - gamma_dot * height
    c_y = atoms.vy[flow] - strain_rate_y * height
    e_kin = kinetic_energy(
        m, atoms.radius[flow], c_x, c_y, atoms.omegaz[flow], **flow_three_d(atoms, flow)
    )
    w_xy = float(np.sum(m * c_x * c_y) + mech.force[:, 0] @ mech.d[:, 1])
    w_yy = float(np.sum(m * c_y * c_y) + mech.force[:, 1] @ mech.d[:, 1])
    return _budget(-(gamma_dot * w_xy + strain_rate_y * w_yy), np.nan, mech, e_kin, law)


def flow_three_d(atoms: AtomFrame, flow: np.ndarray) -> dict:
    """The 3D keywords of :func:`analysis.frame.energies.kinetic_energy` (``vz``, ``omegax``,
    ``omegay``) of the atoms ``flow`` of a frame; empty in 2D."""
    if atoms.dimension == 2:
        return {}
    return {"vz": atoms.vz[flow], "omegax": atoms.omegax[flow], "omegay": atoms.omegay[flow]}


def cell_dissipation(mech: ContactMechanics, atom_cell: np.ndarray, n_cells: int) -> np.ndarray:
    """Dissipation rate attributed to each cell in one frame [m_d d_m^2/tau^3].

    Parameters
    ----------
    mech : ContactMechanics
    atom_cell : ndarray of int, shape (n_atoms,)
        Cell of every flow disk (any value for wall disks: they are not used).
    n_cells : int

    Returns
    -------
    ndarray, shape (n_cells,)
        Sums to the frame's ``D_rate``.
    """
    share_i = np.where(mech.flow_j, 0.5, 1.0) * mech.flow_i
    share_j = np.where(mech.flow_i, 0.5, 1.0) * mech.flow_j
    diss = mech.dissipation
    cells = np.concatenate([atom_cell[mech.i], atom_cell[mech.j]])
    weights = np.concatenate([share_i * diss, share_j * diss])
    keep = weights != 0
    return np.bincount(cells[keep], weights=weights[keep], minlength=n_cells)
