"""The density temperature of a steady run: number fluctuations in sub-boxes and the
compressibility equation.

In equilibrium the number N of particles in a sub-volume large compared with d_m fluctuates
as ``<dN^2> / <N> = T (d rho / d P)`` (the compressibility equation, k_B = 1; rho the
number density).  A driven steady state defines its density temperature by the same
relation, with ``d rho / d P`` from the pressure of steady states at neighbouring volume
fractions at the same shear rate::

    T_rho = Gamma_inf dP/drho = Gamma_inf <a> dP/dnu

(``<a>`` the mean particle area, so ``rho = nu / <a>``).  Ono et al. (PRL 89, 095703, 2002)
use the pressure fluctuations instead; at fixed volume those are not T times a
compressibility (a Born term enters), while the number fluctuations of open sub-volumes are.

``Gamma_inf``: finite sub-boxes differ from the thermodynamic limit by their perimeter and
by the share ``f`` of the box they take (the total N is fixed).  Following the small-system
method (Schnell et al., J. Phys. Chem. B 115, 10911, 2011), the open sub-box has
``Gamma(L) = Gamma_inf + c / L``, and in the closed box a sub-box measures
``<dN^2>/<N> = Gamma(L) - f Gamma_inf``; the weighted fit of
``Gamma_inf (1 - f) + c / L`` over the sides gives ``Gamma_inf`` (:func:`extrapolate`).
Sub-boxes are squares in the lab frame tiling the box (x periodic at any height, also in the
tilted Lees-Edwards box, so only the y range must lie inside the box); errors are block
errors over the frames (:data:`N_BLOCKS` contiguous blocks, jackknife).
"""

from __future__ import annotations

import itertools

import numpy as np
import pandas as pd

from ..dumps.dumpformat import TYPE_FLOW
from ..dumps.readers import iter_atom_frames
from ..stats.green_kubo import block_jackknife

#: Smallest sub-box side [d_m]: below about 3 d_m a sub-box lies within the correlation length
#: of a dense fluid and Gamma(L) is not yet linear in 1/L (the exact check's Gamma_inf moves
#: by 15 % between sides 2-4 and 3-8 in a 200-disk box, and agrees with 800 disks from 3 up).
MIN_SIDE = 3.0
#: Step between sub-box sides [d_m]; the largest is half the shorter side of the box.
SIDE_STEP = 0.5
#: Contiguous frame blocks of the error.
N_BLOCKS = 10


def subbox_sides(box: np.ndarray) -> tuple[float, ...]:
    """Sub-box sides for a box ``[[xlo, xhi], [ylo, yhi], ...]``: from :data:`MIN_SIDE` to half
    its shorter side in steps of :data:`SIDE_STEP` [d_m].

    Raises
    ------
    ValueError
        If the box is too small for three sides (shorter side below 2 (MIN_SIDE + SIDE_STEP)).
    """
    shorter = min(box[0, 1] - box[0, 0], box[1, 1] - box[1, 0])
    sides = tuple(float(s) for s in np.arange(MIN_SIDE, shorter / 2 + 1e-9, SIDE_STEP))
    if len(sides) < 3:
        raise ValueError(
            f"a box of shorter side {shorter:.3g} d_m holds fewer than three sub-box sides "
            f"from {MIN_SIDE} to half of it: too small for the density temperature"
        )
    return sides


def subbox_counts(x: np.ndarray, y: np.ndarray, box: np.ndarray, side: float) -> np.ndarray:
    """Particle counts of the square sub-boxes of side ``side`` tiling the box (one frame).

    Parameters
    ----------
    x, y : ndarray
        Particle positions [d_m] (x wrapped into ``[xlo, xhi)`` at the particle's height).
    box : ndarray, shape (>= 2, 2)
        ``[[xlo, xhi], [ylo, yhi], ...]`` [d_m].
    side : float
        Sub-box side [d_m]; ``floor(L_x/side) * floor(L_y/side)`` sub-boxes are counted.

    Raises
    ------
    ValueError
        If not even one sub-box fits.
    """
    (xlo, xhi), (ylo, yhi) = box[0], box[1]
    n_x, n_y = int((xhi - xlo) // side), int((yhi - ylo) // side)
    if n_x < 1 or n_y < 1:
        raise ValueError(f"no sub-box of side {side} fits in a box of {xhi - xlo} x {yhi - ylo}")
    i = np.floor(((x - xlo) % (xhi - xlo)) / side).astype(np.int64)
    j = np.floor((y - ylo) / side).astype(np.int64)
    inside = (i < n_x) & (j >= 0) & (j < n_y)
    return np.bincount(i[inside] * n_y + j[inside], minlength=n_x * n_y)


def frame_moments(frames, sides) -> np.ndarray:
    """Per frame and side: the sum of the counts, of their squares, and the number of
    sub-boxes, with each side's box share ``f``; shape ``(n_frames, n_sides, 4)``."""
    rows = []
    for frame in frames:
        flow = frame.type == TYPE_FLOW
        x, y = frame.x[flow], frame.y[flow]
        area = (frame.box[0, 1] - frame.box[0, 0]) * (frame.box[1, 1] - frame.box[1, 0])
        per_side = []
        for side in sides:
            counts = subbox_counts(x, y, frame.box, side).astype(np.float64)
            per_side.append([counts.sum(), (counts**2).sum(), len(counts), side**2 / area])
        rows.append(per_side)
    if not rows:
        raise ValueError("no frames to count")
    return np.asarray(rows)


def count_ratio(moments: np.ndarray) -> np.ndarray:
    """``<dN^2>/<N>`` per side, from summed frame moments (``moments``: shape
    ``(n_frames, n_sides, 4)`` as :func:`frame_moments`)."""
    total = moments.sum(axis=0)
    n_boxes = total[:, 2]
    mean = total[:, 0] / n_boxes
    var = total[:, 1] / n_boxes - mean**2
    return var / mean


def extrapolate(sides, shares, ratio, ratio_err) -> tuple[float, float, float]:
    """``Gamma_inf`` and its error (from the weights), and ``c``, of the weighted fit
    ``<dN^2>/<N> = Gamma_inf (1 - f) + c / L`` over the sides.

    The sub-box of an open system has ``Gamma(L) = Gamma_inf + c / L`` (the perimeter term);
    in a box of fixed N a sub-box of share f loses ``f Gamma_inf`` of it (the particles it
    gains come from the rest of the box), so the measured ratio is ``Gamma(L) - f Gamma_inf``.
    """
    inv = 1.0 / np.asarray(sides, dtype=np.float64)
    w = 1.0 / np.asarray(ratio_err, dtype=np.float64) ** 2
    design = np.column_stack([1.0 - np.asarray(shares, dtype=np.float64), inv])
    cov = np.linalg.inv(design.T @ (design * w[:, None]))
    coef = cov @ design.T @ (w * np.asarray(ratio))
    return float(coef[0]), float(np.sqrt(cov[0, 0])), float(coef[1])


def number_fluctuations(frames, sides=None, n_blocks: int = N_BLOCKS) -> pd.DataFrame:
    """``Gamma(L)`` per sub-box side with block errors, and the extrapolated ``Gamma_inf``.

    ``sides`` [d_m]: default :func:`subbox_sides` of the first frame's box.

    Returns a table with one row per side (``side``, ``share`` f, ``mean_N``, the measured
    ``ratio`` ``<dN^2>/<N>`` with its block error, and ``Gamma = ratio + f Gamma_inf``, the
    open sub-box's value) and a last row ``side = inf`` holding ``Gamma_inf`` and its
    jackknife error (the fit of :func:`extrapolate` repeated with each block left out).

    Raises
    ------
    ValueError
        If there are fewer frames than blocks.
    """
    frames = iter(frames)
    first = next(frames, None)
    if first is None:
        raise ValueError("no frames to count")
    sides = subbox_sides(first.box) if sides is None else tuple(sides)
    moments = frame_moments(itertools.chain([first], frames), sides)
    if len(moments) < n_blocks:
        raise ValueError(f"{len(moments)} frames cannot make {n_blocks} blocks")
    size = len(moments) // n_blocks
    blocks = [moments[j * size : (j + 1) * size] for j in range(n_blocks)]
    shares = moments[0, :, 3]
    ratio = count_ratio(moments[: n_blocks * size])
    ratio_err = np.array([count_ratio(b) for b in blocks]).std(axis=0, ddof=1) / np.sqrt(n_blocks)

    def limit(parts) -> float:
        return extrapolate(sides, shares, count_ratio(np.concatenate(parts)), ratio_err)[0]

    gamma_inf, gamma_inf_err = block_jackknife(limit, blocks)
    total = moments.sum(axis=0)
    table = pd.DataFrame(
        {
            "side": np.asarray(sides, dtype=np.float64),
            "share": shares,
            "mean_N": total[:, 0] / total[:, 2],
            "ratio": ratio,
            "ratio_err": ratio_err,
            # the open sub-box's Gamma(L): the measured ratio with the fixed-N loss put back
            "Gamma": ratio + shares * gamma_inf,
            "Gamma_err": ratio_err,
        }
    )
    limit_row = {"side": np.inf, "share": 0.0, "mean_N": np.nan, "ratio": np.nan}
    limit_row.update(ratio_err=np.nan, Gamma=gamma_inf, Gamma_err=gamma_inf_err)
    return pd.concat([table, pd.DataFrame([limit_row])], ignore_index=True)


def run_number_fluctuations(meta, sides=None, n_blocks: int = N_BLOCKS) -> pd.DataFrame:
    """:func:`number_fluctuations` of a run's per-atom dump (every frame but the first, the
    start state), with the run's ``nu``, ``v_wall``, ``seed``, ``force_per_pressure`` and
    mean flow-particle area ``mean_area`` [d_m^2] in every row."""
    frames = iter_atom_frames(meta.run_dir / meta.atoms_file)
    next(frames, None)
    table = number_fluctuations(frames, sides, n_blocks)
    area = float(meta.raw["A_flow"]) / meta.n_flow
    for key, value in (
        ("nu", meta.nu),
        ("v_wall", meta.v_wall),
        ("seed", meta.seed),
        (
            "force_per_pressure",
            np.nan if meta.response is None else meta.response.force_per_pressure,
        ),
        ("mean_area", area),
    ):
        table.insert(len(table.columns), key, value)
    return table


def density_temperature(gamma_inf: float, mean_area: float, dP_dnu: float) -> float:
    """``T_rho = Gamma_inf <a> dP/dnu`` [m_d d_m^2/tau^2 for P in m_d/tau^2 (2D)]."""
    return gamma_inf * mean_area * dP_dnu
