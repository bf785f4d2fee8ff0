"""Cell-window energies and temperatures (the paper's eqs. 2-4; definitions in docs/analysis.md).

Everything here is numpy in, numpy out, for one time window: the window's
*samples* (one per flow disk per frame, flattened over its ``N_t`` frames)
and its *contact instances* (one per flow disk per collision, see
:mod:`analysis.contacts`).  Energies are per particle in ``m_d (d_m/tau)^2``
(k_n in ``m_d/tau^2``, compressions in ``d_m``).  All averages ``<.>`` are
population means over the cell-window samples (divide by ``N``, not ``N-1``).

For cell ``l`` with ``N = sum_k n_l`` samples and ``N_c`` contact instances:

``T_k``
    ``1/(2N) [ sum m u'^2 + sum m v'^2 + (beta/4) sum m (d omega')^2 ]``,
    primes = deviation from the cell-window mean.  The mean velocity is the
    mass-weighted one (the cell's centre-of-mass velocity) and the mean spin
    is weighted by ``m d^2`` (the inertia), so that ``T_k`` is the kinetic
    energy left in the frame co-moving with the cell, and the mean shear flow
    is removed.  ``beta = 1/2`` makes the last term the rotational energy of a
    uniform disk, ``I omega^2 / 2`` with ``I = m r^2/2`` (the paper prints 1/4).
``E_e`` (eq. 2)
    ``(k_n/2) / N * sum over instances x^2``.  A flow-flow contact is counted
    for both disks, so the cell total is *twice* the spring energy stored in
    its flow-flow contacts; that is the paper's per-collision definition.
``n_c``, ``x_mean``
    ``N_c / N`` collisions per particle; ``<x_l> = sum x / N_c`` [d_m].
``E_e_mean`` (eq. 3)
    ``(k_n/2) n_c <x_l>^2``.
``T_e`` (eq. 4)
    ``(k_n/2) n_c <(x - <x_l>)^2>``, computed from the deviations (two-pass,
    no cancellation), so ``T_e = E_e - E_e_mean`` holds to rounding only.
``T_g``
    ``T_k + T_e``.
``E_kin``
    ``<e_kin>`` with ``e_kin = m (u^2 + v^2)/2 + (m r^2/2) omega^2/2``: the
    full kinetic energy, mean flow and rotation included.
``U``
    ``E_kin + E_e_mean`` (the paper's ``U = E_kin + <E_e>``).
``dU2``
    ``<(u - <u>)^2>`` over the cell-window samples (particle x frame) of the
    per-particle energy ``u = e_kin + e_el``, ``e_el = (k_n/2) sum_c x_c^2``
    over that particle's collisions in that frame.  For an ideal 2D gas
    (no rotation, no contacts) ``u = m v^2/2`` is exponential with mean T, so
    ``dU2 = T^2``, ``U = T``, ``c_v = 1`` and ``T_m = sqrt(dU2/c_v) = T_k``.
"""

from __future__ import annotations

import numpy as np

#: Output columns of :func:`cell_window_stats`, in table order.
STAT_COLUMNS = ("n_particles", "n_c", "x_mean", "T_k", "E_e", "E_e_mean", "T_e", "T_g",
                "E_kin", "U", "dU2")
#: Default rotational weight in T_k (uniform disk).
BETA_DISK = 0.5


def kinetic_energy(mass, radius, vx, vy, omegaz) -> np.ndarray:
    """Per-particle kinetic energy with disk inertia ``I = m r^2/2`` [m_d (d_m/tau)^2].

    ``e_kin = m (vx^2 + vy^2)/2 + I omegaz^2/2``.
    """
    mass = np.asarray(mass, dtype=float)
    return 0.5 * mass * (np.square(vx) + np.square(vy)) + 0.25 * mass * np.square(radius) * np.square(omegaz)


def elastic_energy(sum_x2, k_n: float) -> np.ndarray:
    """Per-particle elastic energy ``(k_n/2) sum_c x_c^2`` [m_d (d_m/tau)^2] (eq. 2's summand)."""
    return 0.5 * k_n * np.asarray(sum_x2, dtype=float)


def _weighted_deviation_sq(cell, n_cells, weight, value):
    """Per cell: ``sum w (value - mean_w)^2`` with the w-weighted cell mean (two passes)."""
    sw = np.bincount(cell, weights=weight, minlength=n_cells)
    swv = np.bincount(cell, weights=weight * value, minlength=n_cells)
    with np.errstate(invalid="ignore", divide="ignore"):
        mean = np.where(sw > 0, swv / sw, 0.0)
    dev = value - mean[cell]
    return np.bincount(cell, weights=weight * dev * dev, minlength=n_cells)


def cell_window_stats(cell, mass, radius, vx, vy, omegaz, inst_sample, inst_x, *,
                      n_frames: int, n_cells: int, k_n: float, beta: float = BETA_DISK) -> dict[str, np.ndarray]:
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
    k_n : float
        Normal spring constant [m_d/tau^2].
    beta : float
        Rotational weight in ``T_k``; 1/2 for uniform disks.

    Returns
    -------
    dict of ndarray, shape (n_cells,)
        Keys :data:`STAT_COLUMNS` (definitions in the module docstring).
        Empty cells are NaN; cells without contacts have ``x_mean`` NaN and
        zero elastic terms.
    """
    cell = np.asarray(cell, dtype=np.int64)
    mass = np.asarray(mass, dtype=float)
    inst_sample = np.asarray(inst_sample, dtype=np.int64)
    inst_x = np.asarray(inst_x, dtype=float)
    n_s = len(cell)
    N = np.bincount(cell, minlength=n_cells).astype(float)
    inert = mass * np.square(2.0 * np.asarray(radius, dtype=float))  # m d^2
    kin2 = (_weighted_deviation_sq(cell, n_cells, mass, np.asarray(vx, dtype=float))
            + _weighted_deviation_sq(cell, n_cells, mass, np.asarray(vy, dtype=float))
            + 0.25 * beta * _weighted_deviation_sq(cell, n_cells, inert, np.asarray(omegaz, dtype=float)))
    e_kin = kinetic_energy(mass, radius, vx, vy, omegaz)
    e_el = elastic_energy(np.bincount(inst_sample, weights=inst_x * inst_x, minlength=n_s), k_n)
    inst_cell = cell[inst_sample]
    n_inst = np.bincount(inst_cell, minlength=n_cells).astype(float)
    ones = np.ones(n_s)
    with np.errstate(invalid="ignore", divide="ignore"):
        inv_N = np.where(N > 0, 1.0 / N, np.nan)
        x_mean = np.bincount(inst_cell, weights=inst_x, minlength=n_cells) / n_inst
        out = {"n_particles": N / n_frames, "n_c": n_inst * inv_N, "x_mean": x_mean,
               "T_k": 0.5 * kin2 * inv_N,
               "E_e": 0.5 * k_n * np.bincount(inst_cell, weights=inst_x * inst_x, minlength=n_cells) * inv_N,
               "T_e": 0.5 * k_n * _weighted_deviation_sq(inst_cell, n_cells, np.ones(len(inst_x)), inst_x) * inv_N,
               "E_kin": np.bincount(cell, weights=e_kin, minlength=n_cells) * inv_N,
               "dU2": _weighted_deviation_sq(cell, n_cells, ones, e_kin + e_el) * inv_N}
    # no contacts -> no elastic energy (0, not NaN); empty cell -> NaN like the rest
    e_mean = np.where(n_inst > 0, 0.5 * k_n * out["n_c"] * np.nan_to_num(x_mean) ** 2, 0.0)
    out["E_e_mean"] = np.where(N > 0, e_mean, np.nan)
    out["T_g"] = out["T_k"] + out["T_e"]
    out["U"] = out["E_kin"] + out["E_e_mean"]
    return {k: out[k] for k in STAT_COLUMNS}
