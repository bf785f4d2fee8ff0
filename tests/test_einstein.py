"""The Einstein-relation estimators of analysis.stats.einstein on known trajectories.

* Overdamped Brownian disks with known ``D`` and drift ``+-mu f`` (two species, a
  common random drift of the whole packing, shuffled ids): ``D``, ``mu`` and ``T_ER =
  D/mu`` come back within their reported errors, and those errors match the scatter
  over independent seeds.
* Underdamped Langevin disks (exact Ornstein-Uhlenbeck steps): the short-lag MSD is
  ballistic, the fit rule starts after it, and the fitted ``D`` is right.
* A real LAMMPS run (slow): an elastic, frictionless disk fluid in a Langevin bath at
  ``T`` under a colour field gives ``T_ER = T`` and ``T_k = T``.

Numbers quoted in comments were measured with LAMMPS 22Jul2025.
"""

from __future__ import annotations

import math
import time

import numpy as np
import pytest
from lammps_snippets import read_atom_frames

from analysis.stats import displacements, einstein, kinetic, means
from simulation import params
from simulation.lammps_runner import run_lammps

# ---------------------------------------------------------------------------
# synthetic trajectories
# ---------------------------------------------------------------------------
#: Overdamped case: per species (light, heavy) diffusion [d_m^2/tau] and mobility
#: [tau/m_d], both at the temperature T_BROWNIAN = D/mu.
T_BROWNIAN = 0.25
MOBILITY = {"light": 2.0, "heavy": 0.5}
HEAVY_MASS = 4.0
F_BROWNIAN = 0.1
N_DISKS = 200
N_SEEDS = 12


def brownian_run(
    seed: int, n_frames: int = 3000, dt: float = 0.1, max_lag: int = 50, force=F_BROWNIAN
) -> displacements.DisplacementAccumulator:
    """Overdamped disks ``dy = c mu f dt + sqrt(2 D dt) xi`` fed frame by frame.

    Half the disks are light, half heavy; each species is half +1, half -1.  Every
    frame arrives with its ids shuffled, and the whole packing takes a common random
    step (the centre-of-mass drift the accumulator must remove).
    """
    rng = np.random.default_rng(seed)
    k = np.arange(N_DISKS)
    ids = 3 * rng.permutation(N_DISKS) + 1
    colour = np.where(k % 2 == 0, 1, -1)
    species = np.where(k % 4 < 2, "light", "heavy")
    mu = np.array([MOBILITY[s] for s in species])
    diff = T_BROWNIAN * mu
    mass = np.where(species == "heavy", HEAVY_MASS, 1.0)
    acc = displacements.DisplacementAccumulator(
        ids, colour, species, mass, lags=displacements.default_lags(max_lag)
    )
    y = rng.uniform(0.0, 20.0, N_DISKS)
    for frame in range(n_frames):
        order = rng.permutation(N_DISKS)
        acc.add_frame(frame * dt, ids[order], y[order])
        step = colour * mu * force * dt + np.sqrt(2.0 * diff * dt) * rng.standard_normal(N_DISKS)
        y = y + step + 0.3 * rng.standard_normal()
    return acc


@pytest.fixture(scope="module")
def brownian_estimates():
    """``einstein_by_species`` of N_SEEDS independent overdamped runs (about 1 s)."""
    return [
        einstein.einstein_by_species(brownian_run(seed).results(), F_BROWNIAN)
        for seed in range(N_SEEDS)
    ]


def _field(estimates, key, name) -> tuple[np.ndarray, np.ndarray]:
    return (
        np.array([e[key].__getattribute__(name) for e in estimates]),
        np.array([e[key].__getattribute__(name + "_err") for e in estimates]),
    )


def test_brownian_recovers_D_mu_and_T_per_species(brownian_estimates):
    """Each seed within 4 sigma of the truth; the seed mean within 4 of its error."""
    for species, mu_true in MOBILITY.items():
        truth = {
            "D": T_BROWNIAN * mu_true,
            "mu": mu_true,
            "T_ER": T_BROWNIAN,
            "T_slope": T_BROWNIAN,
        }
        for name, value in truth.items():
            v, err = _field(brownian_estimates, species, name)
            assert np.all(np.abs(v - value) < 4.0 * err), (species, name, v, err)
            mean, sem = means.combine_seeds(v, err)
            assert abs(mean - value) < 4.0 * sem, (species, name, mean, sem)
        for e in brownian_estimates:
            est = e[species]
            assert est.mobility_resolved and est.flag == ""
            # pure diffusion: the rule keeps every lag
            assert est.t_min == pytest.approx(0.1) and est.t_max == pytest.approx(5.0)
    # all coloured disks together: the means of the equal-sized species
    D_all = T_BROWNIAN * np.mean(list(MOBILITY.values()))
    v, err = _field(brownian_estimates, None, "D")
    assert abs(v.mean() - D_all) < 4.0 * err.mean() / math.sqrt(N_SEEDS)


def test_brownian_errors_match_the_scatter_over_seeds(brownian_estimates):
    """The block errors are within a factor 2 of the seed-to-seed standard deviation.

    Measured (30 seeds): scatter / reported error 0.76 .. 0.96 over D, mu, T_ER of
    both species.
    """
    for species in MOBILITY:
        for name in ("D", "mu", "T_ER", "T_slope"):
            v, err = _field(brownian_estimates, species, name)
            ratio = v.std(ddof=1) / np.sqrt(np.mean(err**2))
            assert 0.5 < ratio < 2.0, (species, name, ratio)


def test_centre_of_mass_drift_is_removed_and_chi_is_linear():
    """Pooled MSD = 2 D t and chi = mu t at every lag, within 4 sampling sigma."""
    acc = brownian_run(0)
    pooled = acc.results().pooled()
    t = pooled.lag_time
    n_colour = N_DISKS // 4  # disks per (colour, species) cell
    for species, mu_true in MOBILITY.items():
        D = T_BROWNIAN * mu_true
        # the common step of 0.3 d_m per frame alone would add 0.09 t/dt to the MSD
        msd = pooled.msd(species=species)[0]
        n = 2 * n_colour * acc.n_origins  # Gaussian dy: var(dy^2) = 2 (2 D t)^2
        np.testing.assert_array_less(np.abs(msd / (2 * D * t) - 1), 4 * math.sqrt(2 / n))
        chi = pooled.chi(F_BROWNIAN, species)[0]
        sigma_chi = np.sqrt(2 * (2 * D * t) / (n_colour * acc.n_origins)) / (2 * F_BROWNIAN)
        np.testing.assert_array_less(np.abs(chi - mu_true * t), 4 * sigma_chi)
    assert acc.n_origins == 3000 // acc.max_lag - 1


# ---------------------------------------------------------------------------
# underdamped Langevin: a ballistic short-time part
# ---------------------------------------------------------------------------
def langevin_run(
    seed: int,
    gamma: float = 1.0,
    temperature: float = 1.0,
    force: float = 0.2,
    dt: float = 0.2,
    n_frames: int = 20000,
    max_lag: int = 500,
    n_disks: int = 200,
):
    """Free unit-mass disks in a Langevin bath, exact Ornstein-Uhlenbeck steps of ``dt``.

    ``dv = -gamma (v - c f/gamma) dt + sqrt(2 gamma T) dW``: ``D = T/gamma``, ``mu =
    1/gamma``, velocity memory ``1/gamma``.
    """
    rng = np.random.default_rng(seed)
    colour = np.where(np.arange(n_disks) % 2 == 0, 1, -1)
    ids = np.arange(1, n_disks + 1)
    a = math.exp(-gamma * dt)
    var_v = temperature * (1.0 - a * a)
    var_x = temperature / gamma**2 * (2.0 * gamma * dt - 3.0 + 4.0 * a - a * a)
    cov = temperature / gamma * (1.0 - a) ** 2
    chol = np.linalg.cholesky([[var_x, cov], [cov, var_v]])
    drift = colour * force / gamma
    u = math.sqrt(temperature) * rng.standard_normal(n_disks)  # v - drift, equilibrium
    y = np.zeros(n_disks)
    acc = displacements.DisplacementAccumulator(
        ids, colour, lags=displacements.default_lags(max_lag)
    )
    for frame in range(n_frames):
        acc.add_frame(frame * dt, ids, y)
        xi = chol @ rng.standard_normal((2, n_disks))
        y = y + drift * dt + u * (1.0 - a) / gamma + xi[0]
        u = a * u + xi[1]
    return acc


def test_fit_rule_excludes_the_ballistic_part():
    """MSD ~ t^2 at short lags; the rule starts near 10/gamma and D = T/gamma.

    Measured (seed 0): alpha = 1.91 at t = 0.2/gamma, t_min = 15.8/gamma, D = 0.978(9),
    mu = 0.993(8), T_ER = 0.985(13) (truth 1); over 12 seeds T_ER = 0.9986(53), scatter
    0.018 for a mean reported error of 0.021.
    """
    gamma, temperature, force = 1.0, 1.0, 0.2
    acc = langevin_run(0, gamma, temperature, force)
    blocks = acc.results()
    pooled = blocks.pooled()
    msd = pooled.msd()[0]
    alpha = einstein.local_slope(pooled.lag_time, msd)
    assert alpha[0] > 1.8  # ballistic at the shortest lag (0.2 / gamma)
    est = einstein.einstein_estimate(blocks, force)
    assert est.flag == ""
    # alpha - 1 ~ 1/(gamma t): within 0.1 of 1 only after about 10/gamma
    assert est.t_min > 5.0 / gamma
    D_true, mu_true = temperature / gamma, 1.0 / gamma
    assert abs(est.D - D_true) < 4.0 * est.D_err
    assert abs(est.mu - mu_true) < 4.0 * est.mu_err
    assert abs(est.T_ER - temperature) < 4.0 * est.T_ER_err
    assert est.T_ER_err < 0.1 * temperature
    # the exact MSD of the bath, 2 D (t - (1 - exp(-gamma t))/gamma), ~ T t^2 at short lags
    t = pooled.lag_time
    exact = 2.0 * D_true * (t - (1.0 - np.exp(-gamma * t)) / gamma)
    np.testing.assert_allclose(msd[t < 1.0 / gamma], exact[t < 1.0 / gamma], rtol=0.03)


# ---------------------------------------------------------------------------
# small pure functions
# ---------------------------------------------------------------------------
def test_fit_range_rule_on_an_exact_caged_msd():
    """Super-diffusive, then a plateau, then diffusion: t_min is after the plateau."""
    t = np.logspace(-2, 3, 101)
    msd = t**2 / (1.0 + t**2) * 0.1 + 2.0 * 0.01 * t  # plateau 0.1 until t ~ 5, then D = 0.01
    alpha = einstein.local_slope(t, msd)
    # the MSD goes through alpha = 1 on its way into the plateau ...
    crossing = t[np.argmax(alpha < 1.0)]
    t_min, t_max = einstein.fit_range(t, msd)
    assert crossing <= 1.0 and t_min > 50.0 and t_max == t[-1]
    assert np.all(np.abs(alpha[t >= t_min] - 1.0) <= einstein.DEFAULT_SLOPE_TOL)
    assert math.isnan(einstein.fit_range(t, t**2)[0])  # never diffusive
    assert math.isnan(einstein.fit_range(t, msd, t_max=10.0)[0])  # plateau only
    assert einstein.strain_lag_range(0.5, 2.0, 0.01) == pytest.approx((50.0, 200.0))


def test_unresolved_mobility_gives_nan_with_a_flag():
    weak_force = 1e-3 * F_BROWNIAN  # drift 1e-4 d_m/tau against a spread of ~1 d_m
    blocks = brownian_run(1, n_frames=600, force=weak_force).results(n_blocks=5)
    weak = einstein.einstein_estimate(blocks, weak_force, "light")
    assert not weak.mobility_resolved and weak.flag == "mobility not resolved"
    assert math.isnan(weak.T_ER) and math.isnan(weak.T_slope) and math.isfinite(weak.D)


def test_a_field_free_run_gives_the_unperturbed_diffusion_alone():
    """f = 0: D of each species within 4 sigma of the truth, no mobility, no temperature."""
    blocks = brownian_run(3, force=0.0).results()
    for species, mu_true in MOBILITY.items():
        est = einstein.einstein_estimate(blocks, 0.0, species)
        assert est.flag == "field-free" and not est.mobility_resolved
        assert math.isnan(est.mu) and math.isnan(est.T_ER) and math.isnan(est.T_slope)
        assert abs(est.D - T_BROWNIAN * mu_true) < 4.0 * est.D_err, (species, est.D, est.D_err)


def test_linear_response_and_seed_combination():
    agrees, z = means.linear_response(1.0, 0.02, 1.03, 0.02)
    assert agrees and z == pytest.approx(0.03 / math.hypot(0.02, 0.02))
    agrees, z = means.linear_response(1.0, 0.01, 0.9, 0.02)
    assert not agrees and z < -2.0
    mean, err = means.combine_seeds([1.0, 2.0, np.nan, 3.0])
    assert mean == 2.0 and err == pytest.approx(1.0 / math.sqrt(3.0))
    assert means.combine_seeds([1.5], [0.1]) == (1.5, 0.1)
    # two seeds that happen to agree: their own errors set the floor, sqrt(0.3^2+0.4^2)/2
    assert means.combine_seeds([2.0, 2.0], [0.3, 0.4]) == (2.0, 0.25)
    # seeds that scatter more than their errors say: the scatter
    assert means.combine_seeds([1.0, 3.0], [0.1, 0.1])[1] == pytest.approx(1.0)


def test_kinetic_temperatures_per_species():
    rng = np.random.default_rng(3)
    n = 200000
    species = np.where(np.arange(n) % 2 == 0, "light", "heavy")
    mass = np.where(species == "heavy", HEAVY_MASS, 1.0)
    colour = np.where(np.arange(n) % 4 < 2, 1, -1)
    temperature = 0.7
    vy = np.sqrt(temperature / mass) * rng.standard_normal(n) + colour * 0.3 / mass
    vx = np.sqrt(temperature / mass) * rng.standard_normal(n) + 5.0
    cell = 10 * colour + (species == "heavy")  # the (colour, species) cells
    v_prime = kinetic.group_fluctuations(vy, mass, cell)
    u_prime = kinetic.group_fluctuations(vx, mass, cell)
    t_y = kinetic.kinetic_temperature_y(mass, v_prime, species)
    t_2d = kinetic.translational_temperature(mass, u_prime, v_prime, species)
    for s in ("light", "heavy"):
        assert t_y[s] == pytest.approx(temperature, rel=0.015)
        assert t_2d[s] == pytest.approx(temperature, rel=0.015)
    assert kinetic.kinetic_temperature_y(mass, v_prime) == pytest.approx(temperature, rel=0.01)
    mean, err = means.block_mean(np.arange(100.0), 4)
    assert mean == pytest.approx(49.5) and err > 0


def test_accumulator_checks_its_input():
    ids = np.arange(4)
    acc = displacements.DisplacementAccumulator(ids, [1, -1, 1, -1], lags=[1, 2])
    acc.add_frame(0.0, ids, np.zeros(4))
    acc.add_frame(0.5, ids, np.zeros(4))
    with pytest.raises(ValueError, match="evenly spaced"):
        acc.add_frame(1.2, ids, np.zeros(4))
    with pytest.raises(ValueError, match="ids differ"):
        acc.add_frame(1.0, [0, 1, 2, 7], np.zeros(4))
    with pytest.raises(ValueError, match="colour"):
        displacements.DisplacementAccumulator(ids, [1, -1, 2, 0])
    with pytest.raises(ValueError, match="fewer than"):
        acc.results()


def test_block_memory_is_bounded():
    """Origins beyond max_blocks blocks merge pairwise; the sums are unchanged."""
    ids = np.arange(6)
    colour = [1, -1, 1, -1, 0, 0]
    rng = np.random.default_rng(5)
    ys = np.cumsum(rng.standard_normal((400, 6)), axis=0)
    small = displacements.DisplacementAccumulator(ids, colour, lags=[1, 3], max_blocks=4)
    big = displacements.DisplacementAccumulator(ids, colour, lags=[1, 3], max_blocks=1000)
    for k, y in enumerate(ys):
        small.add_frame(k * 0.1, ids, y)
        big.add_frame(k * 0.1, ids, y)
    assert small.n_origins == big.n_origins == 399 // 3
    assert small.origins_per_block == 64 and len(small._open) <= 2
    a, b = small.results(n_blocks=2).pooled(), big.results(n_blocks=2).pooled()
    np.testing.assert_allclose(a.sum_dy2, b.sum_dy2)
    np.testing.assert_allclose(a.msd((0,)), b.msd((0,)))


# ---------------------------------------------------------------------------
# a real LAMMPS run: elastic disk fluid in a Langevin bath under a colour field
# ---------------------------------------------------------------------------
#: Bath temperature [m_d (d_m/tau)^2], Langevin damping time [tau], colour force
#: [m_d d_m/tau^2], spring constant [m_d/tau^2], time step [tau].
LANGEVIN = dict(T=1.0, damp=0.25, force=0.4, k_n=200.0, dt=0.01)
#: Disks on a SIDE x SIDE square lattice of number density RHO [1/d_m^2] (packing
#: fraction RHO pi/4 = 0.35), equilibrated for EQUIL, then run for RUN [tau].
SIDE = 16
RHO = 0.4456
EQUIL = 20.0
RUN = 2000.0
#: Dump interval [tau] and the largest lag [frames].
DUMP_EVERY = 1.0
MAX_LAG = 20


def langevin_script(seed: int, force: float) -> str:
    """The LAMMPS input: 2D frictionless gran/hooke disks, fix langevin, colour field."""
    p = LANGEVIN
    every = int(round(DUMP_EVERY / p["dt"]))
    return (
        "\n".join(
            [
                "dimension 2",
                "units lj",
                "atom_style sphere",
                "atom_modify map array",
                "boundary p p p",
                "comm_modify vel yes",
                f"lattice sq {RHO!r}",
                f"region box block 0 {SIDE} 0 {SIDE} -0.5 0.5",
                "create_box 2 box",
                "create_atoms 1 box",
                "set group all diameter 1.0",
                f"set group all density/disc {params.DISK_DENSITY!r}",
                # colours alternate along the lattice; the bath mixes them within EQUIL
                "group plus id 1:%d:2" % (SIDE * SIDE),
                "group minus subtract all plus",
                "set group minus type 2",
                f"velocity all create {p['T']!r} {seed} dist gaussian",
                # elastic and frictionless: no normal damping, no friction
                f"pair_style gran/hooke {p['k_n']!r} NULL 0.0 NULL 0.0 0",
                "pair_coeff * *",
                "neighbor 0.3 bin",
                "neigh_modify delay 0 every 1 check yes",
                f"timestep {p['dt']!r}",
                "fix integrate all nve",
                f"fix bath all langevin {p['T']!r} {p['T']!r} {p['damp']!r} {seed + 1}",
                "fix twod all enforce2d",
                f"run {int(round(EQUIL / p['dt']))}",
                "reset_timestep 0",
                f"fix cplus plus addforce 0.0 {force!r} 0.0",
                f"fix cminus minus addforce 0.0 {-force!r} 0.0",
                f"dump d all custom {every} atoms.dump id type mass y yu iy vx vy",
                "dump_modify d sort id format float %.10g",
                f"run {int(round(RUN / p['dt']))}",
            ]
        )
        + "\n"
    )


def run_langevin(tmp_path, seed: int, force: float):
    """Run the colour-field fluid; return (frames, box length L_y, wall seconds)."""
    run_dir = tmp_path / f"f{force}_s{seed}"
    run_dir.mkdir()
    template = run_dir / "in.einstein"
    template.write_text(langevin_script(seed, force))
    start = time.perf_counter()
    run_lammps(template, {}, run_dir)
    wall = time.perf_counter() - start
    frames = read_atom_frames(run_dir / "atoms.dump")
    L_y = SIDE / math.sqrt(RHO)
    return frames, L_y, wall


def colour_field_estimate(frames, L_y: float, force: float):
    """Feed a run's frames to the accumulator.

    Returns the estimate, the largest ``|y + iy L_y - yu|`` [d_m], and the block means
    (with errors) of the per-frame ``T_k,y`` and 2D translational temperature.
    """
    first = frames[0][1]
    colour = np.where(first["type"] == 1, *displacements.COLOURS)
    acc = displacements.DisplacementAccumulator(
        first["id"], colour, mass=first["mass"], lags=displacements.default_lags(MAX_LAG)
    )
    worst = 0.0
    t_y, t_2d = [], []
    for step, a in frames:
        # both dump columns give the unwrapped y of a 2D box: yu = y + iy L_y
        worst = max(worst, float(np.max(np.abs(a["y"] + a["iy"] * L_y - a["yu"]))))
        acc.add_frame(step * LANGEVIN["dt"], a["id"], a["yu"])
        # each frame's own colour-cell means removed (the colour drift c mu f)
        v = kinetic.group_fluctuations(a["vy"], a["mass"], a["type"])
        u = kinetic.group_fluctuations(a["vx"], a["mass"], a["type"])
        t_y.append(kinetic.kinetic_temperature_y(a["mass"], v))
        t_2d.append(kinetic.translational_temperature(a["mass"], u, v))
    est = einstein.einstein_estimate(acc.results(), force)
    return est, worst, means.block_mean(t_y), means.block_mean(t_2d)


@pytest.mark.slow
def test_langevin_disk_fluid_obeys_the_einstein_relation(tmp_path):
    """T_ER = T and T_k = T for an elastic disk fluid in a Langevin bath (two runs, ~15 s).

    Measured (seed 1, f = 0.4): D = 0.1250(11), mu = 0.1199(17), T_ER = 1.043(18),
    T_k,y = 0.9965(21), 2D T = 0.9936(19) (each frame's cell means removed: a factor
    1 - 1/128 from the 128 disks of a colour); at 2f: mu = 0.1186(9) (linear, z = -0.7) but
    T_ER = 1.089(16).  D along the field grows with f (field-induced dispersion), so the
    tolerance on T_ER is 6%; free disks (k_n -> 0) give T_ER = 1.011(17).
    """
    T, f = LANGEVIN["T"], LANGEVIN["force"]
    start = time.perf_counter()
    results = {}
    for force in (f, 2 * f):
        frames, L_y, _ = run_langevin(tmp_path, seed=1, force=force)
        results[force] = colour_field_estimate(frames, L_y, force)
    wall = time.perf_counter() - start
    est, worst, (t_y, t_y_err), (t_2d, t_2d_err) = results[f]
    print(f"wall {wall:.1f} s: {est}, T_k,y = {t_y:.4f}({t_y_err:.4f}), T_2D = {t_2d:.4f}")
    assert worst < 1e-6  # yu is written with 10 digits
    assert est.flag == "" and est.mobility_resolved
    assert abs(est.T_ER / T - 1.0) < 0.06 and est.T_ER_err / T < 0.04
    assert abs(est.T_slope / T - 1.0) < 0.06
    assert abs(t_y / T - 1.0) < 0.02 and abs(t_2d / T - 1.0) < 0.02
    est_2f = results[2 * f][0]
    agrees, z = means.linear_response(est.mu, est.mu_err, est_2f.mu, est_2f.mu_err)
    assert agrees, z
