"""Energy budget of a frame: power of the walls, dissipation, mechanical energy.

For the flow disks, with ``E = E_kin + E_el`` (kinetic energy, translation and
rotation, in the lab frame, plus the normal springs' energy ``k_n x^2/2`` of
every contact, wall contacts included),

``dE/dt = P_in - D``

exactly: ``P_in = sum over wall contacts of F . u_wall`` is the work rate of
the walls on the flow (``F`` the force on the flow disk, ``u_wall`` the
velocity of the wall disk; the bottom wall is at rest), and
``D = sum_c (power_normal + power_friction)`` (:mod:`analysis.mechanics`).
The tangential springs' stored energy is inside ``D`` (the dump does not hold
their stretch); it is bounded, so over a steady run it averages out.

Dissipation is also attributed to cells (:func:`cell_dissipation`): a
flow-flow contact gives half to each disk's cell, a wall contact all of it to
its flow disk's cell (the wall disks belong to no cell).
"""

from __future__ import annotations

import numpy as np

from .energies import kinetic_energy
from .mechanics import ContactMechanics, force_on_flow
from .readers import TYPE_FLOW, TYPE_TOP, AtomFrame

#: Keys of :func:`frame_budget` [m_d d_m^2/tau^3 for rates, m_d d_m^2/tau^2 for energies].
BUDGET_KEYS = ("P_in", "P_in_top", "D_rate", "D_rate_normal", "D_rate_friction", "E_total")


def frame_budget(atoms: AtomFrame, mech: ContactMechanics, k_n: float) -> dict[str, float]:
    """Wall power, dissipation rate and mechanical energy of the flow in one frame.

    Parameters
    ----------
    atoms : AtomFrame
    mech : ContactMechanics
        Of the same frame.
    k_n : float
        Normal spring constant [m_d/tau^2].

    Returns
    -------
    dict
        ``P_in`` (both walls), ``P_in_top`` (the moving wall alone), ``D_rate``
        ``= D_rate_normal + D_rate_friction``, and ``E_total`` (system totals,
        not per particle).
    """
    _, wall_row, force = force_on_flow(mech)
    u_wall = np.column_stack((atoms.vx[wall_row], atoms.vy[wall_row]))
    power = np.einsum("ij,ij->i", force, u_wall)
    flow = atoms.type == TYPE_FLOW
    e_kin = kinetic_energy(
        atoms.mass[flow], atoms.radius[flow], atoms.vx[flow], atoms.vy[flow], atoms.omegaz[flow]
    )
    d_normal = float(mech.power_normal.sum())
    d_friction = float(mech.power_friction.sum())
    return {
        "P_in": float(power.sum()),
        "P_in_top": float(power[atoms.type[wall_row] == TYPE_TOP].sum()),
        "D_rate": d_normal + d_friction,
        "D_rate_normal": d_normal,
        "D_rate_friction": d_friction,
        "E_total": float(e_kin.sum() + 0.5 * k_n * np.sum(mech.x * mech.x)),
    }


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
