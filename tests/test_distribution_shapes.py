"""The distribution-shape estimators recover the parameters of synthetic samples of known shape,
and the one pass writes per-run fluctuation histograms the study tables can scale exactly."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from analysis.core import rundir, tables
from analysis.runpass import fluctuations, per_run
from analysis.stats import shapes
from analysis.study import distributions

#: Synthetic run: blocks and samples per block (the tail holds ~ 10^4 samples).
N_BLOCKS, PER_BLOCK = 10, 20_000
#: Allowed distance from the true value, in bootstrap errors (the error itself is
#: uncertain with ten blocks).
SIGMAS = 4.0


def blocked(samples: np.ndarray, edges: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per-block histograms and power sums of samples of shape (N_BLOCKS, PER_BLOCK)."""
    hists = np.array([np.histogram(b, edges)[0] for b in samples])
    sums = np.array([shapes.power_sums(b) for b in samples])
    return hists, sums


def velocity_edges(scale: float) -> np.ndarray:
    span = fluctuations.VELOCITY_SPAN * scale
    return np.linspace(-span, span, fluctuations.VELOCITY_BINS + 1)


def symmetric_stretched(rng, alpha: float, size) -> np.ndarray:
    """Samples of ``P(x) ~ exp(-|x|^alpha)``: ``|x|^alpha`` is Gamma of shape ``1/alpha``."""
    magnitude = rng.gamma(1.0 / alpha, 1.0, size=size) ** (1.0 / alpha)
    return magnitude * rng.choice([-1.0, 1.0], size=size)


@pytest.mark.slow  # seconds of work, not LAMMPS (the fast tier stays an inner loop)
def test_gaussian_velocities_give_alpha_two_and_flatness_three():
    rng = np.random.default_rng(1)
    sigma = 0.37  # any rms: the fit is on the scaled histogram
    hists, sums = blocked(rng.normal(0.0, sigma, (N_BLOCKS, PER_BLOCK)), velocity_edges(sigma))
    edges = velocity_edges(sigma)
    fit = shapes.tail_bootstrap(edges, hists, sums, symmetric=True)
    assert 0 < fit["alpha_err"] < 0.1
    assert abs(fit["alpha"] - shapes.GAUSSIAN_ALPHA) < SIGMAS * fit["alpha_err"]
    assert fit["c"] == pytest.approx(0.5, abs=SIGMAS * fit["c_err"])  # exp(-u^2/2)
    flat, err = shapes.block_bootstrap(shapes.flatness, sums)
    assert 0 < err < 0.05
    assert abs(flat - shapes.GAUSSIAN_FLATNESS) < SIGMAS * err


@pytest.mark.slow  # seconds of work, not LAMMPS (the fast tier stays an inner loop)
@pytest.mark.parametrize("alpha", [0.8, 1.3])
def test_stretched_exponential_tails_give_their_exponent(alpha):
    rng = np.random.default_rng(int(alpha * 10))
    x = symmetric_stretched(rng, alpha, (N_BLOCKS, PER_BLOCK))
    scale = float(np.sqrt(np.mean(x * x)))
    edges = velocity_edges(scale)
    hists, sums = blocked(x, edges)
    fit = shapes.tail_bootstrap(edges, hists, sums, symmetric=True)
    assert 0 < fit["alpha_err"] < 0.1
    assert abs(fit["alpha"] - alpha) < SIGMAS * fit["alpha_err"]
    # and the flatness of exp(-|x|^a): Gamma(5/a) Gamma(1/a) / Gamma(3/a)^2
    from math import gamma

    expected = gamma(5 / alpha) * gamma(1 / alpha) / gamma(3 / alpha) ** 2
    flat, err = shapes.block_bootstrap(shapes.flatness, sums)
    assert abs(flat - expected) < SIGMAS * err


def test_exponential_forces_give_beta_one():
    rng = np.random.default_rng(2)
    f_mean = 3.1
    f = rng.exponential(f_mean, (N_BLOCKS, PER_BLOCK))
    edges = np.linspace(0.0, fluctuations.FORCE_SPAN * f_mean, fluctuations.FORCE_BINS + 1)
    hists, sums = blocked(f, edges)
    fit = shapes.tail_bootstrap(edges, hists, sums, symmetric=False, alpha=1.0)
    assert 0 < fit["c_err"] < 0.05
    assert abs(fit["c"] - 1.0) < SIGMAS * fit["c_err"]


def test_gamma_three_halves_is_the_kinetic_energy_reference():
    """Two Gaussian translations and one rotation at one temperature: e_kin is Gamma(3/2)."""
    rng = np.random.default_rng(3)
    m, r, T = 1.0, 0.5, 0.8
    size = (N_BLOCKS, PER_BLOCK)
    u, v = rng.normal(0, np.sqrt(T / m), size), rng.normal(0, np.sqrt(T / m), size)
    inertia = 0.5 * m * r * r
    w = rng.normal(0, np.sqrt(T / inertia), size)
    e = 0.5 * m * (u * u + v * v) + 0.5 * inertia * w * w
    sums = np.array([shapes.power_sums(b) for b in e])
    k, err = shapes.block_bootstrap(shapes.gamma_shape, sums)
    assert 0 < err < 0.05
    assert abs(k - shapes.GAMMA_SHAPE_DISK) < SIGMAS * err
    # the reference density has unit mean and the moment-matched shape
    x = np.linspace(1e-6, 40, 400_001)
    pdf = shapes.gamma_pdf(x, shapes.GAMMA_SHAPE_DISK)
    dx = x[1] - x[0]
    assert np.sum(pdf) * dx == pytest.approx(1.0, abs=2e-3)
    assert np.sum(x * pdf) * dx == pytest.approx(1.0, abs=1e-3)
    # translations alone: the exponential
    trans = np.array([shapes.power_sums(b) for b in 0.5 * m * (u * u + v * v)])
    k, err = shapes.block_bootstrap(shapes.gamma_shape, trans)
    assert abs(k - shapes.GAMMA_SHAPE_TRANSLATION) < SIGMAS * err


def test_binned_fit_ignores_the_bins_below_the_threshold_and_too_few_samples():
    edges = np.linspace(0.0, 8.0, 81)
    counts = np.zeros(80)
    assert np.isnan(shapes.tail_fit(edges, counts)["alpha"])
    # an exact exponential histogram, any counts below the threshold
    centres = 0.5 * (edges[1:] + edges[:-1])
    counts = np.round(1e6 * (np.exp(-edges[:-1]) - np.exp(-edges[1:])))
    counts[centres < 1] = 7
    fit = shapes.tail_fit(edges, counts, alpha=1.0)
    assert fit["c"] == pytest.approx(1.0, rel=1e-3)
    fit = shapes.tail_fit(edges, counts)
    assert fit["alpha"] == pytest.approx(1.0, rel=1e-2)


def test_one_block_has_no_error():
    sums = shapes.power_sums(np.arange(10.0))[None, :]
    value, err = shapes.block_bootstrap(shapes.flatness, sums)
    assert np.isfinite(value) and np.isnan(err)


@pytest.mark.slow
def test_one_pass_writes_fluctuation_tables_that_scale_exactly(sheared_run, tiny_config, tmp_path):
    """The run's fluctuation tables: blocks add up to the analysed samples, the scaled
    velocity histogram is a density of unit second moment, the force one of unit mean."""
    results = per_run.analyze(sheared_run, tiny_config["analysis"])
    run = tmp_path / "run"
    run.mkdir()
    (run / rundir.META).write_text((sheared_run / rundir.META).read_text())
    paths = per_run.write_results(results, run)
    for key in ("fluctuation_histograms", "fluctuation_moments"):
        assert paths[key].exists()
    sums = tables.read_table(paths["fluctuation_moments"])
    moments = results["moments"].set_index("quantity")
    per_q = sums.groupby("quantity")[["n", "s1", "s2"]].sum()
    for q in ("u", "v", "e_kin", "e_el"):
        assert per_q.loc[q, "n"] == moments.loc[q, "n"]
        assert per_q.loc[q, "s1"] / per_q.loc[q, "n"] == pytest.approx(
            moments.loc[q, "mean"], rel=1e-9, abs=1e-12
        )
    dist = distributions.run_distributions(run)
    vel = dist["velocity"]
    for q in shapes.VELOCITY_COMPONENTS:
        h = vel[vel["quantity"] == q]
        width = h["x_hi"] - h["x_lo"]
        inside = (h["pdf"] * width).sum()
        row = sums[sums["quantity"] == q]
        outside = (row["underflow"].sum() + row["overflow"].sum()) / row["n"].sum()
        assert inside + outside == pytest.approx(1.0, abs=1e-12)
        centre = 0.5 * (h["x_lo"] + h["x_hi"])
        second = (h["pdf"] * width * centre**2).sum()
        # a sample moved to its bin centre changes its square by at most w |x| + w^2/4, so
        # the binned second moment is that close to 1, less the share of the samples outside
        w = width.max()
        bound = w * (h["pdf"] * width * centre.abs()).sum() + w * w / 4
        assert second <= 1.0 + bound
        if outside == 0:
            assert second >= 1.0 - bound
    f = dist["forces"]
    fn = f[f["quantity"] == "f_n"]
    w = fn["x_hi"] - fn["x_lo"]
    assert (fn["pdf"] * w).sum() <= 1.0 + 1e-12
    assert (fn["pdf"] * w * 0.5 * (fn["x_lo"] + fn["x_hi"])).sum() == pytest.approx(
        1.0, abs=w.max() / 2 + 0.05
    )
    shape = dist["shapes"].iloc[0]
    assert shape["n_blocks"] == min(
        fluctuations.N_BLOCKS, int(results["system"]["n_windows"].iloc[0])
    )
    for col in ("flatness_u", "flatness_v", "k_kin", "k_el"):
        assert np.isfinite(shape[col]) and shape[col] > 0, col
    # the energy histograms keep their columns: the new observer leaves them alone
    assert list(results["histograms"].columns) == ["quantity", "bin_lo", "bin_hi", "count", "pdf"]
    assert isinstance(dist["energies"], pd.DataFrame) and not dist["energies"].empty
