"""Per-collision compressions, their attribution to particles, and an independent check.

The compression of a contact is ``x = r_i + r_j - dist`` [d_m], taken from
the contact dump's float64 ``dist``.  The paper's elastic energy (eq. 2) is a
sum *per particle over its collisions*: a flow-flow contact is one collision
of each of its two disks, a flow-wall contact is a collision of the flow disk
only (wall disks are boundary, not particles of any cell).  A "contact
instance" below is one (particle, collision) pair in that sense.

:func:`recompute_contacts` finds the touching pairs again from the atom
positions alone (brute force with the minimum image in x), so the contact
dump can be checked against the atoms dump (:func:`check_compressions`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..dumps.dumpformat import TYPE_FLOW, AtomFrame, ContactFrame
from ..dumps.readers import contact_atom_index


def compressions(atoms: AtomFrame, contacts: ContactFrame) -> np.ndarray:
    """Compression ``x = r_i + r_j - dist`` of every contact in the dump [d_m].

    Parameters
    ----------
    atoms, contacts : AtomFrame, ContactFrame
        The same timestep.

    Returns
    -------
    ndarray, shape (n_contacts,)
        Positive for touching pairs (the dump holds only those).
    """
    i, j = contact_atom_index(atoms, contacts)
    return atoms.radius[i] + atoms.radius[j] - contacts.dist


@dataclass
class ContactInstances:
    """Collisions attributed to flow disks (eq. 2's sum over j and c).

    Attributes
    ----------
    owner : ndarray of int64
        Row index (into the atom frame) of the flow disk the instance belongs to.
    x : ndarray of float64
        Compression of the collision [d_m].
    pair : ndarray of float64 or None
        The contact law's pair factor of the collision (``K`` for Hertz,
        :mod:`analysis.core.contact_law`); None for linear springs or without a law.
    e_t : ndarray of float64 or None
        The collision's tangential-spring energy (exact for the linear law's spring, an
        estimate for Hertz-Mindlin, 0 for the viscous law, :mod:`analysis.core.contact_law`)
        [m_d (d_m/tau)^2]; None without a law.
    """

    owner: np.ndarray
    x: np.ndarray
    pair: np.ndarray | None = None
    e_t: np.ndarray | None = None


def contact_instances(
    atoms: AtomFrame, contacts: ContactFrame, law=None, spring_force=None
) -> ContactInstances:
    """Every (flow disk, collision) pair of a frame.

    A flow-flow contact gives two instances (one per disk, same ``x``), a
    flow-wall contact one (the flow disk's).  Wall-wall pairs, should any be
    present, give none.  With a contact ``law`` (:mod:`analysis.core.contact_law`) the
    instances carry its pair factor and their tangential-spring energy, from
    ``spring_force`` (per contact, the spring's part of the tangential force,
    :meth:`analysis.frame.mechanics.ContactMechanics.tangential_spring_force`) or, without
    it, from the dumped ``|F_t|`` whole.
    """
    i, j = contact_atom_index(atoms, contacts)
    x = atoms.radius[i] + atoms.radius[j] - contacts.dist
    fi = atoms.type[i] == TYPE_FLOW
    fj = atoms.type[j] == TYPE_FLOW
    if law is None:
        return ContactInstances(
            owner=np.concatenate([i[fi], j[fj]]), x=np.concatenate([x[fi], x[fj]])
        )
    pair = law.pair_factor(atoms.radius[i], atoms.radius[j])
    e_t = law.tangential_energy(contacts.ft if spring_force is None else spring_force, x, pair)
    return ContactInstances(
        owner=np.concatenate([i[fi], j[fj]]),
        x=np.concatenate([x[fi], x[fj]]),
        pair=None if pair is None else np.concatenate([pair[fi], pair[fj]]),
        e_t=np.concatenate([e_t[fi], e_t[fj]]),
    )


def contact_counts(atoms: AtomFrame, contacts: ContactFrame) -> np.ndarray:
    """Number of contacts of every atom (walls included), indexed like ``atoms``.

    Returns
    -------
    ndarray of int64, shape (n_atoms,)
    """
    i, j = contact_atom_index(atoms, contacts)
    return np.bincount(np.concatenate([i, j]), minlength=atoms.n_atoms)


def per_particle_sums(
    inst: ContactInstances, n_atoms: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per-atom number of collisions, sum of x and sum of x^2 over them.

    Returns
    -------
    n, sx, sx2 : ndarray, shape (n_atoms,)
        Count, [d_m], [d_m^2]; zero for walls and for disks without contacts.
    """
    n = np.bincount(inst.owner, minlength=n_atoms)
    sx = np.bincount(inst.owner, weights=inst.x, minlength=n_atoms)
    sx2 = np.bincount(inst.owner, weights=inst.x * inst.x, minlength=n_atoms)
    return n, sx, sx2


# --------------------------------------------------------------------------
# independent check from positions
# --------------------------------------------------------------------------
def recompute_contacts(
    atoms: AtomFrame, L_x: float, chunk: int = 512
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Touching pairs from the positions alone: brute force, minimum image in x (and in z,
    with the frame's box depth, for a 3D frame of spheres).

    Wall-wall pairs are excluded, as in the LAMMPS neighbour list.  Cost is
    ``O(n^2)`` in ``chunk``-row blocks (memory ``O(chunk * n)``): meant for
    checks, not for production.

    Parameters
    ----------
    atoms : AtomFrame
    L_x : float
        Periodic length in x [d_m] (y is not periodic).
    chunk : int
        Rows per block.

    Returns
    -------
    id1, id2 : ndarray of int64
        Atom ids with ``id1 < id2``, sorted.
    x : ndarray of float64
        Compression ``r_i + r_j - |r_ij|`` > 0 [d_m].
    """
    n = atoms.n_atoms
    wall = atoms.type != TYPE_FLOW
    out_i, out_j, out_x = [], [], []
    for lo in range(0, n, chunk):
        rows = np.arange(lo, min(lo + chunk, n))
        dx = atoms.x[rows, None] - atoms.x[None, :]
        dx -= L_x * np.round(dx / L_x)  # minimum image
        dy = atoms.y[rows, None] - atoms.y[None, :]
        if atoms.dimension == 2:
            dist = np.hypot(dx, dy)
        else:  # spheres: periodic in z too
            dz = atoms.z[rows, None] - atoms.z[None, :]
            dz -= atoms.L_z * np.round(dz / atoms.L_z)
            dist = np.sqrt(dx * dx + dy * dy + dz * dz)
        x = atoms.radius[rows, None] + atoms.radius[None, :] - dist
        keep = (
            (x > 0) & (rows[:, None] < np.arange(n)[None, :]) & ~(wall[rows, None] & wall[None, :])
        )
        r, c = np.nonzero(keep)
        out_i.append(rows[r])
        out_j.append(c)
        out_x.append(x[r, c])
    i, j, x = (np.concatenate(v) for v in (out_i, out_j, out_x))
    id1, id2 = atoms.id[i], atoms.id[j]
    order = np.lexsort((id2, id1))
    return id1[order], id2[order], x[order]


@dataclass
class CompressionCheck:
    """Outcome of :func:`check_compressions`.

    Attributes
    ----------
    n_dump, n_positions : int
        Contacts in the dump; touching pairs found from positions.
    n_only_dump, n_only_positions : int
        Pairs found by one side only with ``x > tol`` (should be 0).
    max_abs_diff : float
        Largest ``|x_dump - x_positions|`` over common pairs [d_m].
    max_x : float
        Largest compression in the frame [d_m], for scale.
    """

    n_dump: int
    n_positions: int
    n_only_dump: int
    n_only_positions: int
    max_abs_diff: float
    max_x: float

    def ok(self, atol: float = 1e-9) -> bool:
        """True when the two sets agree: same pairs, compressions within ``atol``."""
        return self.n_only_dump == 0 and self.n_only_positions == 0 and self.max_abs_diff <= atol


def check_compressions(
    atoms: AtomFrame, contacts: ContactFrame, L_x: float, tol: float = 1e-12
) -> CompressionCheck:
    """Compare the dump's compressions with ones recomputed from positions.

    Pairs with ``x <= tol`` on one side only are not counted as mismatches:
    at exact touching the two computations may round either way.

    Parameters
    ----------
    atoms, contacts : AtomFrame, ContactFrame
        The same timestep.
    L_x : float
        Periodic length in x [d_m].
    tol : float
        Compression below which a one-sided pair is ignored [d_m].
    """
    x_dump = compressions(atoms, contacts)
    a, b = np.minimum(contacts.id1, contacts.id2), np.maximum(contacts.id1, contacts.id2)
    r1, r2, x_pos = recompute_contacts(atoms, L_x)
    key_d = a * (atoms.id.max() + 1) + b
    key_p = r1 * (atoms.id.max() + 1) + r2
    common, id_d, id_p = np.intersect1d(key_d, key_p, return_indices=True)
    only_d = np.setdiff1d(np.arange(len(key_d)), id_d)
    only_p = np.setdiff1d(np.arange(len(key_p)), id_p)
    diff = np.abs(x_dump[id_d] - x_pos[id_p])
    return CompressionCheck(
        n_dump=len(key_d),
        n_positions=len(key_p),
        n_only_dump=int(np.sum(x_dump[only_d] > tol)),
        n_only_positions=int(np.sum(x_pos[only_p] > tol)),
        max_abs_diff=float(diff.max()) if diff.size else 0.0,
        max_x=float(max(x_dump.max(initial=0.0), x_pos.max(initial=0.0))),
    )
