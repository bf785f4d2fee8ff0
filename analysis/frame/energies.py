"""Cell-window energies and temperatures (the paper's eqs. 2-4; definitions in docs/analysis.md).

Everything here is numpy in, numpy out, for one time window: the window's
*samples* (one per flow disk per frame, flattened over its ``N_t`` frames)
and its *contact instances* (one per flow disk per collision, see
:mod:`analysis.frame.contacts`).  Energies are per particle in ``m_d (d_m/tau)^2``
(k_n in ``m_d/tau^2``, compressions in ``d_m``).  All averages ``<.>`` are
population means over the cell-window samples (divide by ``N``, not ``N-1``).

Per-sample energies (one value per flow disk and frame):

``e_kin = m (u^2 + v^2)/2 + (m r^2/2) omega^2/2``
    Lab-frame kinetic energy, mean flow and rotation included
    (:func:`kinetic_energy`).
``e_kin' = m (u'^2 + v'^2)/2 + (m r^2/2) omega'^2/2``
    Co-moving kinetic energy (:func:`comoving_kinetic_energy`): primes are the
    deviations from the cell-window mean as in ``T_k`` below
    (:func:`comoving_velocities`).
``e_el = (k_n/2) sum_c x_c^2``
    Over the disk's collisions in that frame (:func:`sample_elastic_energy`); with Hertz
    contacts ``(2/5) sum_c K_c x_c^(5/2)`` (:mod:`analysis.core.contact_law`).

For cell ``l`` with ``N = sum_k n_l`` samples and ``N_c`` contact instances,
:func:`cell_window_stats` gives:

``T_k``
    ``1/(2N) [ sum m u'^2 + sum m v'^2 + (beta/4) sum m (d omega')^2 ]``,
    primes = deviation from the cell-window mean.  The mean velocity is the
    mass-weighted one (the cell's centre-of-mass velocity) and the mean spin
    is weighted by ``m d^2`` (the inertia), so that ``T_k`` is the kinetic
    energy left in the frame co-moving with the cell, and the mean shear flow
    is removed.  ``beta = 1/2`` makes the last term the rotational energy of a
    uniform disk, ``I omega^2 / 2`` with ``I = m r^2/2`` (the paper prints 1/4).
``E_e`` (eq. 2)
    ``(k_n/2) / N * sum over instances x^2`` (``= <e_el>``).  A flow-flow
    contact is counted for both disks, so the cell total is *twice* the spring
    energy stored in its flow-flow contacts; that is the paper's
    per-collision definition.
``n_c``, ``x_mean``
    ``N_c / N`` collisions per particle; ``<x_l> = sum x / N_c`` [d_m].
``E_e_mean`` (eq. 3)
    ``(k_n/2) n_c <x_l>^2``.
``T_e`` (eq. 4)
    ``(k_n/2) n_c <(x - <x_l>)^2>``, computed from the deviations (two-pass,
    no cancellation), so ``T_e = E_e - E_e_mean`` holds to rounding only.
Hertz contacts (``F = K x^(3/2)``, ``K`` per pair)
    ``E_e_mean = (2/5) n_c <K> <x_l>^(5/2)``, the energy of every collision at the mean
    compression, and ``T_e = E_e - E_e_mean``, which for small fluctuations is
    ``(1/2) (3/2) <K> <x_l>^(1/2) n_c <(x - <x_l>)^2>``: eq. 4 with the contact's
    stiffness at the mean load.  For linear springs both reduce to the lines above.
``T_g``
    ``T_k + T_e``.
``E_kin``
    ``<e_kin>``: the full kinetic energy, mean flow and rotation included.
``E_e_t``
    Energy of the tangential springs per particle, each contact's counted like ``E_e``'s:
    0 for the paper's viscous tangential force (gran/hooke has no spring),
    ``|F_t + m_eff gamma_t u_t|^2 / (2 k_t)`` for the linear law's tangential spring
    (``tangential: spring``: exact, the dumped force less its dashpot part) and an estimate
    ``|F_t|^2 / (2 k_t a)`` for the Mindlin springs of Hertz contacts
    (:mod:`analysis.core.contact_law`).  Not part of ``E_e``,
    ``T_e`` or ``U``: the paper's elastic energy is the normal compressions'.
``U``
    ``E_kin + E_e_mean`` (the paper's ``U = E_kin + <E_e>``).
``E_kin_comoving``
    ``<e_kin'>``; equals ``T_k`` exactly for ``beta = 1/2``.
``U_lab``, ``dU2_lab``
    Mean and variance over the cell-window samples (particle x frame) of
    ``e_kin + e_el``: ``U_lab = E_kin + E_e``.  The mean flow ``V`` enters
    the variance through the cross term ``m V.v'``: for an ideal 2D gas
    ``dU2_lab = T^2 + m V^2 T``.
``U_comoving``, ``dU2_comoving``
    Mean and variance over the cell-window samples of ``e_kin' + e_el``:
    ``U_comoving = E_kin_comoving + E_e``.  For an ideal 2D gas (no rotation,
    no contacts) ``e_kin'`` is exponential with mean T, so ``U = T``,
    ``dU2 = T^2``, ``c_v = 1`` and ``T_m = sqrt(dU2/c_v) = T_k``.

3D runs (spheres, :mod:`analysis.core.dimension`): every energy is still per particle.  The
velocities and spins have three components, passed as the keywords ``vz``, ``omegax``,
``omegay`` beside the 2D arguments (which keep ``vx, vy, omegaz``), and the sphere's
inertia is ``I = (2/5) m r^2``:

``e_kin = m (u^2 + v^2 + w^2)/2 + (2/5) m r^2 |omega|^2 / 2``
    and ``e_kin'`` likewise with the primes;
``T_k``
    ``1/(2N) [ sum m |u'|^2 + (beta/4) sum m d^2 |omega'|^2 ]`` with ``beta = 2/5``
    (:attr:`analysis.core.runmeta.RunLayout.beta`): the co-moving kinetic energy per particle.
    The mean flow subtracts the cell's mass-weighted mean of each velocity component and
    the inertia-weighted (``m d^2``) mean of each spin component.

The variances leave out the variance *between* cells and windows.
:func:`system_window_stats` gives the canonical, whole-system definition for
one window: with ``E(t) = sum over the flow disks of (e_kin' + e_el)`` in
frame ``t`` and ``N`` the mean number of flow disks per frame,
``U_system = <E(t)>_t / N`` and ``dU2_system = Var_t E(t) / N``.  For
particles that are independent from frame to frame, ``dU2_system`` is the
particle-weighted mean of the cells' ``dU2_comoving``.
"""

from __future__ import annotations

import numpy as np

from ..core import contact_law
from ..core.dimension import INERTIA_DISK, INERTIA_SPHERE
from .comoving import comoving_velocities, comoving_velocities_3d, weighted_deviation_sq

#: Output columns of :func:`cell_window_stats`, in table order.
STAT_COLUMNS = (
    "n_particles",
    "n_c",
    "x_mean",
    "T_k",
    "E_e",
    "E_e_mean",
    "T_e",
    "T_g",
    "E_kin",
    "U",
    "E_kin_comoving",
    "U_lab",
    "dU2_lab",
    "U_comoving",
    "dU2_comoving",
    "E_e_t",
)
#: Output keys of :func:`system_window_stats`.
SYSTEM_STAT_KEYS = ("U_system", "dU2_system")
#: Default rotational weight in T_k (uniform disk).
BETA_DISK = INERTIA_DISK


def is_three_d(vz, omegax, omegay) -> bool:
    """Whether the 3D components are given (all three), or none of them (2D).

    Raises
    ------
    ValueError
        If only some are given.
    """
    given = [a is not None for a in (vz, omegax, omegay)]
    if any(given) and not all(given):
        raise ValueError("3D samples need vz, omegax and omegay together")
    return all(given)


def kinetic_energy(mass, radius, vx, vy, omegaz, *, vz=None, omegax=None, omegay=None):
    """Per-particle kinetic energy of uniform disks, or of spheres in 3D [m_d (d_m/tau)^2].

    Disks: ``e_kin = m (vx^2 + vy^2)/2 + I omegaz^2/2`` with ``I = m r^2/2``.  Spheres (``vz``,
    ``omegax``, ``omegay`` given [d_m/tau], [1/tau]): ``m |v|^2/2 + I |omega|^2/2`` with
    ``I = (2/5) m r^2``.

    Returns
    -------
    ndarray
    """
    mass = np.asarray(mass, dtype=float)
    if not is_three_d(vz, omegax, omegay):
        return 0.5 * mass * (np.square(vx) + np.square(vy)) + 0.5 * INERTIA_DISK * mass * np.square(
            radius
        ) * np.square(omegaz)
    translation = np.square(vx) + np.square(vy) + np.square(vz)
    rotation = np.square(omegax) + np.square(omegay) + np.square(omegaz)
    return 0.5 * mass * translation + 0.5 * INERTIA_SPHERE * mass * np.square(radius) * rotation


def sample_elastic_energy(inst_sample, inst_x, n_samples: int, law, inst_pair=None) -> np.ndarray:
    """Elastic energy ``e_el`` of every sample: the energies of its collisions
    (``(k_n/2) sum_c x_c^2`` for linear springs) [m_d (d_m/tau)^2].

    Parameters
    ----------
    inst_sample : ndarray of int, shape (n_instances,)
        Sample each contact instance belongs to.
    inst_x : ndarray, shape (n_instances,)
        Compression of each instance [d_m].
    n_samples : int
        Number of samples; samples without contacts get 0.
    law : ContactLaw or float
        The contact law (:mod:`analysis.core.contact_law`); a float is the ``k_n`` [m_d/tau^2]
        of linear springs.
    inst_pair : ndarray, shape (n_instances,), optional
        The law's pair factor of each instance (``K`` for Hertz); None for linear springs.

    Returns
    -------
    ndarray, shape (n_samples,)
    """
    law = contact_law.as_law(law)
    return law.energy_sums(
        np.asarray(inst_sample, dtype=np.int64), np.asarray(inst_x, dtype=float), inst_pair,
        n_samples,
    )  # fmt: skip


def comoving_kinetic_energy(
    cell, mass, radius, vx, vy, omegaz, *, n_cells: int, vz=None, omegax=None, omegay=None
) -> np.ndarray:
    """Per-sample kinetic energy in the frame co-moving with its cell [m_d (d_m/tau)^2].

    ``e_kin' = m (u'^2 + v'^2)/2 + (m r^2/2) omega'^2/2`` with the primes of
    :func:`comoving_velocities`; its cell mean is ``T_k`` for ``beta = 1/2``.
    Parameters as in :func:`comoving_velocities`; with ``vz``, ``omegax``, ``omegay`` (3D)
    the spheres' energy with the primes of :func:`comoving_velocities_3d` too.

    Returns
    -------
    ndarray, shape (n_samples,)
    """
    u, v, w = comoving_velocities(cell, mass, radius, vx, vy, omegaz, n_cells=n_cells)
    if not is_three_d(vz, omegax, omegay):
        return kinetic_energy(mass, radius, u, v, w)
    uz, wx, wy = comoving_velocities_3d(cell, mass, radius, vz, omegax, omegay, n_cells=n_cells)
    return kinetic_energy(mass, radius, u, v, w, vz=uz, omegax=wx, omegay=wy)


def cell_window_stats(
    cell,
    mass,
    radius,
    vx,
    vy,
    omegaz,
    inst_sample,
    inst_x,
    *,
    n_frames: int,
    n_cells: int,
    law,
    inst_pair=None,
    inst_e_t=None,
    beta: float = BETA_DISK,
    vz=None,
    omegax=None,
    omegay=None,
) -> dict[str, np.ndarray]:
    """Energies and temperatures of every cell in one time window.

    Parameters
    ----------
    cell : ndarray of int, shape (n_samples,)
        Cell of each sample (flow disk x frame), in ``[0, n_cells)``.
    mass, radius : ndarray, shape (n_samples,)
        [m_d], [d_m].
    vx, vy : ndarray, shape (n_samples,)
        Velocity [d_m/tau].
    omegaz : ndarray, shape (n_samples,)
        Angular velocity [1/tau].
    inst_sample : ndarray of int, shape (n_instances,)
        Sample each contact instance belongs to (a flow-flow contact appears
        once for each of its disks, a flow-wall contact once).
    inst_x : ndarray, shape (n_instances,)
        Compression of each instance [d_m].
    n_frames : int
        ``N_t``, frames in the window (``n_particles = N / N_t``).
    n_cells : int
        Number of cells.
    law : ContactLaw or float
        The contact law (:mod:`analysis.core.contact_law`); a float is the ``k_n`` [m_d/tau^2]
        of linear springs.
    inst_pair : ndarray, shape (n_instances,), optional
        The law's pair factor of each instance (``K`` for Hertz); None for linear springs.
    inst_e_t : ndarray, shape (n_instances,), optional
        Tangential-spring energy of each instance [m_d (d_m/tau)^2]
        (:meth:`analysis.core.contact_law.HertzSpring.tangential_energy`); None: no springs.
    beta : float
        Rotational weight in ``T_k``; 1/2 for uniform disks (2/5 for spheres).  The
        energies ``e_kin`` and ``e_kin'`` always use the body's inertia (``m r^2/2`` for
        disks, ``(2/5) m r^2`` for spheres).
    vz, omegax, omegay : ndarray, shape (n_samples,), optional
        3D runs: velocity along z [d_m/tau] and spins about x and y [1/tau]; None in 2D.

    Returns
    -------
    dict of ndarray, shape (n_cells,)
        Keys :data:`STAT_COLUMNS` (definitions in the module docstring).
        ``n_particles`` is dimensionless, ``n_c`` collisions per particle,
        ``x_mean`` [d_m], energies and temperatures [m_d (d_m/tau)^2],
        ``dU2*`` [m_d^2 (d_m/tau)^4].  Empty cells are NaN; cells without
        contacts have ``x_mean`` NaN and zero elastic terms.
    """
    law = contact_law.as_law(law)
    cell = np.asarray(cell, dtype=np.int64)
    mass = np.asarray(mass, dtype=float)
    inst_sample = np.asarray(inst_sample, dtype=np.int64)
    inst_x = np.asarray(inst_x, dtype=float)
    n_s = len(cell)
    N = np.bincount(cell, minlength=n_cells).astype(float)
    inert = mass * np.square(2.0 * np.asarray(radius, dtype=float))  # m d^2
    u, v, w = comoving_velocities(cell, mass, radius, vx, vy, omegaz, n_cells=n_cells)
    if not is_three_d(vz, omegax, omegay):
        kin2 = np.bincount(
            cell, weights=mass * (u * u + v * v) + 0.25 * beta * inert * w * w, minlength=n_cells
        )
        e_kin = kinetic_energy(mass, radius, vx, vy, omegaz)
        e_kin_c = kinetic_energy(mass, radius, u, v, w)
    else:
        uz, wx, wy = comoving_velocities_3d(cell, mass, radius, vz, omegax, omegay, n_cells=n_cells)
        spin2 = w * w + wx * wx + wy * wy
        kin2 = np.bincount(
            cell,
            weights=mass * (u * u + v * v + uz * uz) + 0.25 * beta * inert * spin2,
            minlength=n_cells,
        )
        e_kin = kinetic_energy(mass, radius, vx, vy, omegaz, vz=vz, omegax=omegax, omegay=omegay)
        e_kin_c = kinetic_energy(mass, radius, u, v, w, vz=uz, omegax=wx, omegay=wy)
    e_el = sample_elastic_energy(inst_sample, inst_x, n_s, law, inst_pair)
    inst_cell = cell[inst_sample]
    n_inst = np.bincount(inst_cell, minlength=n_cells).astype(float)
    ones = np.ones(n_s)
    with np.errstate(divide="ignore"):
        inv_N = np.where(N > 0, 1.0 / N, np.nan)

    def cell_mean(values):  # <values> per cell
        return np.bincount(cell, weights=values, minlength=n_cells) * inv_N

    def cell_var(values):  # population variance per cell, two-pass
        return weighted_deviation_sq(cell, n_cells, ones, values) * inv_N

    with np.errstate(invalid="ignore", divide="ignore"):
        x_mean = np.bincount(inst_cell, weights=inst_x, minlength=n_cells) / n_inst
        out = {
            "n_particles": N / n_frames,
            "n_c": n_inst * inv_N,
            "x_mean": x_mean,
            "T_k": 0.5 * kin2 * inv_N,
            "E_e": cell_mean(e_el),
            # the tangential springs' energy per particle, apart from E_e (eq. 2 is the normal
            # compressions'); 0 without tangential springs
            "E_e_t": cell_mean(
                np.zeros(n_s)
                if inst_e_t is None
                else np.bincount(inst_sample, weights=inst_e_t, minlength=n_s)
            ),  # fmt: skip
            "E_kin": cell_mean(e_kin),
            "E_kin_comoving": cell_mean(e_kin_c),
            "dU2_lab": cell_var(e_kin + e_el),
            "dU2_comoving": cell_var(e_kin_c + e_el),
        }
    # no contacts -> no elastic energy (0, not NaN); empty cell -> NaN like the rest
    if law.name == "hooke":
        k_n = law.k_n
        with np.errstate(invalid="ignore", divide="ignore"):
            t_e = weighted_deviation_sq(inst_cell, n_cells, np.ones(len(inst_x)), inst_x)
            out["T_e"] = 0.5 * k_n * t_e * inv_N
        e_mean = np.where(n_inst > 0, 0.5 * k_n * out["n_c"] * np.nan_to_num(x_mean) ** 2, 0.0)
        out["E_e_mean"] = np.where(N > 0, e_mean, np.nan)
    else:
        # the energy of every collision at its cell's mean compression, with the cell's mean
        # pair factor; T_e is what the spread of the compressions adds to it
        with np.errstate(invalid="ignore", divide="ignore"):
            pair_mean = np.bincount(inst_cell, weights=inst_pair, minlength=n_cells) / n_inst
        per_collision = law.energy(np.nan_to_num(x_mean), np.nan_to_num(pair_mean))
        e_mean = np.where(n_inst > 0, out["n_c"] * per_collision, 0.0)
        out["E_e_mean"] = np.where(N > 0, e_mean, np.nan)
        out["T_e"] = out["E_e"] - out["E_e_mean"]
    out["T_g"] = out["T_k"] + out["T_e"]
    out["U"] = out["E_kin"] + out["E_e_mean"]
    out["U_lab"] = out["E_kin"] + out["E_e"]
    out["U_comoving"] = out["E_kin_comoving"] + out["E_e"]
    return {k: out[k] for k in STAT_COLUMNS}


def system_window_stats(
    frame,
    cell,
    mass,
    radius,
    vx,
    vy,
    omegaz,
    inst_sample,
    inst_x,
    *,
    n_frames: int,
    n_cells: int,
    law,
    inst_pair=None,
    vz=None,
    omegax=None,
    omegay=None,
) -> dict[str, float]:
    """Whole-system energy and its fluctuation over the frames of one window.

    In each frame ``t`` the total ``E(t) = sum over the flow disks of
    (e_kin' + e_el)`` is taken, ``e_kin'`` about each disk's cell-window mean
    (as in :func:`comoving_kinetic_energy`), and with ``N`` the mean number
    of flow disks per frame::

        U_system   = mean_t E(t) / N
        dU2_system = Var_t E(t) / N      (population variance over the frames)

    ``U_system`` equals the particle-weighted mean of the cells'
    ``U_comoving``.

    Parameters
    ----------
    frame : ndarray of int, shape (n_samples,)
        Frame of each sample within the window, in ``[0, n_frames)``.
    cell, mass, radius, vx, vy, omegaz, inst_sample, inst_x
        As in :func:`cell_window_stats`.
    n_frames : int
        ``N_t``, frames in the window; a frame without samples counts with ``E = 0``.
    n_cells : int
        Number of cells.
    law, inst_pair, vz, omegax, omegay
        As in :func:`cell_window_stats`.

    Returns
    -------
    dict of float
        ``U_system`` [m_d (d_m/tau)^2] and ``dU2_system`` [m_d^2 (d_m/tau)^4]
        (keys :data:`SYSTEM_STAT_KEYS`); NaN without samples.

    Raises
    ------
    ValueError
        If ``frame`` has another length than ``cell`` or a value outside
        ``[0, n_frames)``.
    """
    frame = np.asarray(frame, dtype=np.int64)
    n_s = len(np.asarray(cell))
    if frame.shape != (n_s,):
        raise ValueError(f"frame: expected shape ({n_s},), got {frame.shape}")
    if n_s and (frame.min() < 0 or frame.max() >= n_frames):
        raise ValueError(
            f"frame: values must lie in [0, {n_frames}), got [{frame.min()}, {frame.max()}]"
        )
    if n_s == 0:
        return {"U_system": float("nan"), "dU2_system": float("nan")}
    three_d = {"vz": vz, "omegax": omegax, "omegay": omegay}
    energy = comoving_kinetic_energy(
        cell, mass, radius, vx, vy, omegaz, n_cells=n_cells, **three_d
    ) + sample_elastic_energy(inst_sample, inst_x, n_s, law, inst_pair)
    total = np.bincount(frame, weights=energy, minlength=n_frames)  # E(t)
    n_mean = n_s / n_frames
    dev = total - total.mean()
    return {
        "U_system": float(total.mean() / n_mean),
        "dU2_system": float(np.mean(dev * dev) / n_mean),
    }
