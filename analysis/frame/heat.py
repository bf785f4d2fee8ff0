"""Flux of fluctuation energy across the gap, its local balance, and Fourier's law.

Per cell and window (definitions and derivation in docs/analysis.md), with
primes the deviations from the cell-window mean flow as in ``T_k``
(:func:`analysis.frame.comoving.cell_mean_flow`) and ``A`` the cell's area:

``q_y_kin = (1/A) sum_i e'_i v'_iy``
    Kinetic energy carried by the disks' fluctuating motion; ``e'`` is the
    co-moving kinetic energy, rotation included.
``q_y_pot = (1/A) sum_i e_pot,i v'_iy``
    Spring energy carried along: each flow-flow contact's energy (``k_n x^2/2``) is
    shared equally by its disks, a wall contact's belongs to its flow disk.
``q_y_coll = (1/A) sum_c [F_c . (u'_i + u'_j)/2] d_c,y l_c``
    Work passed from disk to disk through the contacts: ``F_c`` the full
    force on ``i``, ``u'`` the fluctuating velocities of the two contact
    points (rotation included), ``d = r_i - r_j``, ``l_c`` the fraction of the
    branch inside the cell (as for the stress, :mod:`analysis.frame.stress`).  Here
    the mean flow is the strip profile interpolated to each disk's centre, not
    the cell mean: a contact's relative velocity then loses its whole affine
    part, wherever in the strip it sits.
``q_y = q_y_kin + q_y_coll``
    The flux of fluctuating kinetic energy; positive upwards (towards the
    moving wall).

A wall disk's fluctuating velocity is its velocity minus the mean flow of its
flow partner's cell (the slip), without spin (wall disks do not rotate).

3D runs (spheres): ``A`` is the cell's volume, the velocities, spins and forces are
3-vectors (``u' = v - V - a (w - Omega) x n`` at a contact point), and ``e'`` is the
spheres' co-moving kinetic energy; the fluxes are still along y.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from ..core import contact_law
from ..dumps.dumpformat import TYPE_FLOW
from .comoving import cell_mean_flow, cell_mean_flow_3d
from .energies import kinetic_energy
from .mechanics import spin_vectors

#: Per-cell flux columns of the cells table.
FLUX_COLUMNS = ("q_y", "q_y_kin", "q_y_coll", "q_y_pot")


def mean_flow_at(s, n_y: int, strip_mean) -> np.ndarray:
    """A strip profile interpolated linearly between strip centres (flat beyond the edge ones).

    Parameters
    ----------
    s : ndarray
        Normalised heights.
    n_y : int
        Number of strips.
    strip_mean : ndarray, shape (n_y,)
        The profile's value in each strip.
    """
    centres = (np.arange(n_y) + 0.5) / n_y
    return np.interp(s, centres, strip_mean)


def contact_point_fluctuations(
    frame, n_y: int, Vx, Vy, Omega, law
) -> tuple[np.ndarray, np.ndarray]:
    """Fluctuating velocities of both contact points of every contact of a frame.

    The mean flow is the strip profile interpolated to each disk's centre
    (:func:`mean_flow_at`), so that the affine part of a contact's relative
    velocity is removed wherever it sits in its strip.

    Parameters
    ----------
    frame : analysis.runpass.stream.FrameSamples
        With ``atoms``, ``atom_s`` and ``mech``.
    n_y : int
        Number of strips.
    Vx, Vy, Omega : ndarray, shape (n_y,)
        The window's mean flow per strip.
    law : ContactLaw
        The run's contact law, for the lever arm ``a`` of its pair style
        (:meth:`analysis.core.contact_law.ContactLaw.lever`).

    Returns
    -------
    u_i, u_j : ndarray, shape (n_contacts, 2)
        ``u' = v - V - a (w - Omega) (z x n)`` at ``i``'s contact point and
        ``v - V + a (w - Omega) (z x n)`` at ``j``'s [d_m/tau] (``n`` from ``j``
        to ``i``); a wall disk: ``v - V`` at its flow partner's centre.
    """
    atoms, mech = frame.atoms, frame.mech
    n = mech.d / np.hypot(mech.d[:, 0], mech.d[:, 1])[:, None]
    z_cross_n = np.column_stack((-n[:, 1], n[:, 0]))
    s = frame.atom_s
    # a wall disk's fluctuation is taken against the mean flow where its flow partner is
    s_i = np.where(mech.flow_i, s[mech.i], s[mech.j])
    s_j = np.where(mech.flow_j, s[mech.j], s[mech.i])

    def end(rows, s_end, flow, sign):
        v = np.column_stack(
            (
                atoms.vx[rows] - mean_flow_at(s_end, n_y, Vx),
                atoms.vy[rows] - mean_flow_at(s_end, n_y, Vy),
            )
        )
        spin = atoms.omegaz[rows] - mean_flow_at(s_end, n_y, Omega)
        spin = np.where(flow, spin, 0.0) * law.lever(atoms.radius[rows], mech.x)
        return v + sign * spin[:, None] * z_cross_n

    return end(mech.i, s_i, mech.flow_i, -1.0), end(mech.j, s_j, mech.flow_j, 1.0)


def contact_point_fluctuations_3d(frame, n_y: int, mean_flow, law) -> tuple[np.ndarray, np.ndarray]:
    """:func:`contact_point_fluctuations` of a 3D frame.

    Parameters
    ----------
    frame : analysis.runpass.stream.FrameSamples
        With ``atoms``, ``atom_s`` and ``mech`` (3-vectors).
    n_y : int
        Number of strips.
    mean_flow : tuple of six ndarray, shape (n_y,)
        The window's mean flow per strip: ``Vx, Vy, Omega_z`` (:func:`cell_mean_flow`), then
        ``Vz, Omega_x, Omega_y`` (:func:`analysis.frame.comoving.cell_mean_flow_3d`).
    law : ContactLaw
        For the lever arm ``a``.

    Returns
    -------
    u_i, u_j : ndarray, shape (n_contacts, 3)
        ``v - V - a (w - Omega) x n`` at ``i``'s contact point and ``v - V + a (w - Omega) x n``
        at ``j``'s [d_m/tau]; a wall sphere: ``v - V`` at its flow partner's centre.
    """
    atoms, mech = frame.atoms, frame.mech
    n = mech.d / np.sqrt(np.einsum("ij,ij->i", mech.d, mech.d))[:, None]
    Vx, Vy, Oz, Vz, Ox, Oy = mean_flow
    velocity = np.column_stack((atoms.vx, atoms.vy, atoms.vz))
    spin = spin_vectors(atoms)
    s = frame.atom_s
    s_i = np.where(mech.flow_i, s[mech.i], s[mech.j])
    s_j = np.where(mech.flow_j, s[mech.j], s[mech.i])

    def end(rows, s_end, flow, sign):
        def at(profile):
            return mean_flow_at(s_end, n_y, profile)

        v = velocity[rows] - np.column_stack((at(Vx), at(Vy), at(Vz)))
        w = spin[rows] - np.column_stack((at(Ox), at(Oy), at(Oz)))
        w = np.where(flow[:, None], w, 0.0) * law.lever(atoms.radius[rows], mech.x)[:, None]
        return v + sign * np.cross(w, n)

    return end(mech.i, s_i, mech.flow_i, -1.0), end(mech.j, s_j, mech.flow_j, 1.0)


def window_fluxes(window, law) -> dict[str, np.ndarray]:
    """:data:`FLUX_COLUMNS` of every cell, time-averaged over a window's frames.

    Parameters
    ----------
    window : analysis.runpass.stream.Window
        The window: its frames, flat samples, cell grid and co-moving velocities (shared
        with the other observables of the window).
    law : ContactLaw or float
        The contact law (:mod:`analysis.core.contact_law`; a float is the ``k_n`` [m_d/tau^2] of
        linear springs).

    Returns
    -------
    dict of ndarray, shape (n_cells,)
        Fluxes [m_d/tau^3 = energy per time per length].
    """
    law = contact_law.as_law(law)
    buf, cat, grid = window.frames, window.samples, window.layout.grid
    cell, n_cells = cat["cell"], grid.n_cells
    args = (cell, cat["mass"], cat["radius"], cat["vx"], cat["vy"], cat["omegaz"])
    strip_flow = cell_mean_flow(cell // grid.n_x, *args[1:], n_cells=grid.n_y)
    u, vy_prime, w = window.comoving
    three_d = window.comoving_3d is not None
    if not three_d:
        e_kin = kinetic_energy(cat["mass"], cat["radius"], u, vy_prime, w)
    else:
        e_kin = window.comoving_kinetic_energy()
        extra = (cat["vz"], cat["omegax"], cat["omegay"])
        strip_flow += cell_mean_flow_3d(
            cell // grid.n_x, cat["mass"], cat["radius"], *extra, n_cells=grid.n_y
        )
    inv_area = 1.0 / np.array([f.cell_area for f in buf])[cat["frame"]]
    n_t = len(buf)
    q_kin = np.bincount(cell, weights=e_kin * vy_prime * inv_area, minlength=n_cells) / n_t
    # per frame: the spring energy each flow disk carries (half of each of its flow-flow
    # contacts', all of its wall contacts') and the contacts' transfer along their branches
    q_pot = np.zeros(n_cells)
    q_coll = np.zeros(n_cells)
    offset = 0
    for f in buf:
        mech = f.mech
        n_flow = len(f.cell)
        share = np.where(mech.flow_i & mech.flow_j, 0.5, 1.0) * law.energy(mech.x, mech.pair)
        n_atoms = f.atoms.n_atoms
        e_pot = np.bincount(mech.i, weights=share * mech.flow_i, minlength=n_atoms)
        e_pot += np.bincount(mech.j, weights=share * mech.flow_j, minlength=n_atoms)
        flow = f.atoms.type == TYPE_FLOW
        vy_f = vy_prime[offset : offset + n_flow]
        q_pot += np.bincount(f.cell, weights=e_pot[flow] * vy_f, minlength=n_cells) / f.cell_area
        offset += n_flow
        if three_d:
            u_i, u_j = contact_point_fluctuations_3d(f, grid.n_y, strip_flow, law)
        else:
            u_i, u_j = contact_point_fluctuations(f, grid.n_y, *strip_flow, law=law)
        transfer = 0.5 * np.einsum("ij,ij->i", mech.force, u_i + u_j) * mech.d[:, 1]
        contact, pcell, frac = f.pieces
        q_coll += np.bincount(pcell, weights=transfer[contact] * frac, minlength=n_cells) / (
            f.cell_area
        )
    q_pot /= n_t
    q_coll /= n_t
    return {"q_y": q_kin + q_coll, "q_y_kin": q_kin, "q_y_coll": q_coll, "q_y_pot": q_pot}


#: Per-strip columns of :func:`strip_profile` (each with ``<name>_err``).
PROFILE_COLUMNS = (
    *FLUX_COLUMNS,
    "T_g",
    "T_k",
    "production",
    "Gamma",
    "balance_residual",
)


def strip_profile(cells_df: pd.DataFrame) -> pd.DataFrame:
    """Heat-flux profile of a run across the gap, over its analysed windows.

    Cells of a strip (x-bins) are averaged first (per-area quantities plainly,
    temperatures weighted by particles), then the windows; errors are block
    errors over windows.  ``production = -sigma_xy gamma_dot`` is the work of
    the shear stress on the mean shear rate, ``Gamma`` the dissipation rate per
    area, and ``balance_residual = -d(q_y + q_y_pot)/dy + production - Gamma``
    the local steady-state energy balance (``numpy.gradient`` across strips).

    Returns
    -------
    DataFrame
        One row per strip: ``cell, y`` (strip centre above the bottom wall's
        inner edge [d_m]), then :data:`PROFILE_COLUMNS` and their ``_err``.
    """
    an = cells_df[~cells_df["transient"].astype(bool)] if "transient" in cells_df else cells_df
    an = an.assign(
        production=-an["sigma_xy"] * an["gamma_dot"],
        y=0.5 * (an["y_lo"] + an["y_hi"]),
        wT_g=an["T_g"] * an["n_particles"],
        wT_k=an["T_k"] * an["n_particles"],
    )
    per_area = [*FLUX_COLUMNS, "production", "Gamma", "y"]
    g = an.groupby(["window", "cell"])
    strips = g[per_area].mean()
    weights = g[["wT_g", "wT_k", "n_particles"]].sum()
    with np.errstate(invalid="ignore", divide="ignore"):
        strips["T_g"] = weights["wT_g"] / weights["n_particles"]
        strips["T_k"] = weights["wT_k"] / weights["n_particles"]
    strips = strips.reset_index()
    residual = []
    for _, w in strips.groupby("window", sort=True):
        y = w["y"].to_numpy()
        q = (w["q_y"] + w["q_y_pot"]).to_numpy()
        div = np.gradient(q, y) if len(y) > 1 else np.full(len(y), np.nan)
        residual.append(pd.Series(-div + w["production"] - w["Gamma"], index=w.index))
    strips["balance_residual"] = pd.concat(residual)
    by_strip = strips.groupby("cell")
    n = by_strip.size()
    mean = by_strip[["y", *PROFILE_COLUMNS]].mean()
    err = by_strip[list(PROFILE_COLUMNS)].std(ddof=1).div(np.sqrt(n), axis=0)
    out = pd.concat([mean, err.add_suffix("_err")], axis=1).reset_index()
    return out


def fourier_test(profile: pd.DataFrame) -> dict[str, float]:
    """Does the flux run down the gradient of T_g, or of T_k?

    For each temperature ``T``: ``fourier_share_T`` is the share of strips in
    which ``q_y`` has the sign of ``-dT/dy``, and ``kappa_T`` the median over
    strips of ``-q_y / (dT/dy)`` (an effective conductivity
    [1/tau: flux per length over temperature per length]).  NaN with fewer
    than three strips.

    Parameters
    ----------
    profile : DataFrame
        :func:`strip_profile` of a run.
    """
    out = {}
    for name in ("T_g", "T_k"):
        if len(profile) < 3:
            out[f"fourier_share_{name}"] = out[f"kappa_{name}"] = np.nan
            continue
        grad = np.gradient(profile[name].to_numpy(), profile["y"].to_numpy())
        q = profile["q_y"].to_numpy()
        out[f"fourier_share_{name}"] = float(np.mean(np.sign(q) == np.sign(-grad)))
        with np.errstate(invalid="ignore", divide="ignore"):
            out[f"kappa_{name}"] = float(np.nanmedian(-q / grad))
    return out


def balance_closure(profile: pd.DataFrame) -> float:
    """RMS of the balance residual over the interior strips relative to their mean ``Gamma``.

    The edge strips are left out: there the wall rows' slip work enters, which
    the strip fluxes do not resolve.  NaN with fewer than three strips.
    """
    inner = profile.iloc[1:-1]
    if inner.empty or not inner["Gamma"].mean() > 0:
        return np.nan  # too few strips, or nothing dissipated (a gas without contacts)
    return float(np.sqrt(np.mean(inner["balance_residual"] ** 2)) / inner["Gamma"].mean())
