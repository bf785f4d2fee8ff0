"""Steady-state tests: statistical inefficiency, equilibration detection, drift test."""

import math

import numpy as np
import pandas as pd
import pytest
from scipy import stats as scipy_stats

from analysis.stats import drift_null
from analysis.stats.equilibration import (
    detect_equilibration,
    equilibration_strain,
    statistical_inefficiency,
)
from analysis.stats.stationarity import (
    DEFAULT_ALPHA,
    DEFAULT_MAX_CORRELATION,
    DEFAULT_QUANTITIES,
    DriftResult,
    drift_test,
    stationarity,
)


def ar1(n, phi, rng, burn=200):
    """Stationary AR(1) series with unit innovations (burn-in removes the start-up)."""
    e = rng.standard_normal(n + burn)
    x = np.empty(n + burn)
    x[0] = e[0] / math.sqrt(1.0 - phi * phi)
    for i in range(1, n + burn):
        x[i] = phi * x[i - 1] + e[i]
    return x[burn:]


def reference_g(x, mintime=3):
    """Plain-loop transcription of pymbar's statisticalInefficiency(fast=False)."""
    x = np.asarray(x, dtype=float)
    n = x.size
    dx = x - x.mean()
    sigma2 = np.mean(dx * dx)
    g, t = 1.0, 1
    while t < n - 1:
        c = np.sum(dx[: n - t] * dx[t:]) / ((n - t) * sigma2)
        if c <= 0.0 and t > mintime:
            break
        g += 2.0 * c * (1.0 - t / n)
        t += 1
    return max(g, 1.0)


# --- statistical inefficiency ------------------------------------------------------------


def test_g_hand_computed_step_series():
    # x = 1,1,1,1,0,0,0,0: C(1) = 5/7, C(2) = 1/3, C(3) = -1/5, C(4) = -1.
    # mintime=3 keeps lags 1..3 -> g = 1 + 2 (7/8 * 5/7 + 3/4 * 1/3 - 5/8 * 1/5) = 2.5;
    # mintime=0 stops at lag 3 -> g = 1 + 2 (5/8 + 1/4) = 2.75.
    x = [1, 1, 1, 1, 0, 0, 0, 0]
    assert statistical_inefficiency(x) == pytest.approx(2.5, abs=1e-12)
    assert statistical_inefficiency(x, mintime=0) == pytest.approx(2.75, abs=1e-12)


@pytest.mark.parametrize("n", [3, 4, 5, 8, 13, 40, 101])
def test_g_matches_pymbar_loop(n):
    rng = np.random.default_rng(n)
    for phi in (-0.5, 0.0, 0.7):
        x = 3.0 + ar1(n, phi, rng)
        assert statistical_inefficiency(x) == pytest.approx(reference_g(x), rel=1e-12)


def test_g_white_noise_close_to_one():
    gs = [
        statistical_inefficiency(np.random.default_rng(s).standard_normal(10_000)) for s in range(5)
    ]
    assert all(g >= 1.0 for g in gs)
    assert np.mean(gs) == pytest.approx(1.0, abs=0.05)


@pytest.mark.parametrize("phi", [0.5, 0.8])
def test_g_ar1_close_to_theory(phi):
    gs = [statistical_inefficiency(ar1(10_000, phi, np.random.default_rng(s))) for s in range(5)]
    assert np.mean(gs) == pytest.approx((1 + phi) / (1 - phi), rel=0.10)


def test_g_degenerate_cases():
    assert statistical_inefficiency([2.0] * 50) == 1.0
    assert statistical_inefficiency([1.0, 5.0]) == 1.0
    assert statistical_inefficiency([]) == 1.0
    # strongly anticorrelated: raw estimate < 1 is clamped
    assert statistical_inefficiency([1.0, -1.0] * 20) == 1.0
    with pytest.raises(ValueError):
        statistical_inefficiency([1.0, np.nan, 2.0, 3.0])


# --- equilibration detection -------------------------------------------------------------


def relaxation(seed, n=200, noise=0.1):
    k = np.arange(n)
    return 1.0 + 5.0 * np.exp(-k / 5.0) + noise * np.random.default_rng(seed).standard_normal(n)


def test_detect_equilibration_exponential_relaxation():
    t0s = np.array([detect_equilibration(relaxation(s))[0] for s in range(1, 41)])
    # 5 exp(-t/5) falls to the noise level (0.1) at t ~ 20; the heuristic has a
    # small tail of late picks, hence a fraction rather than every seed.
    inside = (t0s >= 10) & (t0s <= 40)
    assert inside.mean() >= 0.9
    assert 12 <= np.median(t0s) <= 30


def test_detect_equilibration_return_values_consistent():
    x = relaxation(3)
    t0, g, n_eff = detect_equilibration(x)
    assert g == pytest.approx(statistical_inefficiency(x[t0:]))
    assert n_eff == pytest.approx((x.size - t0) / g)
    # n_eff is the maximum over every candidate start
    others = [(x.size - t) / statistical_inefficiency(x[t:]) for t in range(x.size - 2)]
    assert n_eff == pytest.approx(max(others))


def test_detect_equilibration_stationary_and_degenerate():
    # white noise with g = 1 is stationary from the start: t0 = 0 gives n_eff = N, the maximum
    for seed in (1, 2, 3, 4):
        x = np.random.default_rng(seed).standard_normal(100)
        assert statistical_inefficiency(x) == 1.0
        assert detect_equilibration(x) == (0, 1.0, 100.0)
    assert detect_equilibration(np.full(10, 4.0)) == (0, 1.0, 10.0)
    assert detect_equilibration([1.0, 2.0]) == (0, 1.0, 2.0)
    with pytest.raises(ValueError):
        detect_equilibration([1.0, 2.0, np.inf, 4.0])


def test_equilibration_strain():
    x = relaxation(7)
    strain = 0.05 * np.arange(x.size) + 0.025
    t0, _, _ = detect_equilibration(x)
    assert equilibration_strain(strain, x) == pytest.approx(strain[t0])
    assert 0.5 <= equilibration_strain(strain, x) <= 2.0
    # non-finite windows are dropped before detection
    xs, ss = np.insert(x, 0, np.nan), np.insert(strain, 0, -1.0)
    assert equilibration_strain(ss, xs) == pytest.approx(strain[t0])
    assert math.isnan(equilibration_strain([0.1, 0.2], [1.0, 2.0]))
    assert math.isnan(equilibration_strain([0.1, 0.2, 0.3], [1.0, np.nan, 2.0]))


# --- drift test --------------------------------------------------------------------------

# x = 0..3, y = 1, 3, 2, 5: mean x = 1.5, mean y = 2.75, S_xx = 5, S_xy = 5.5 -> slope 1.1;
# residuals -0.1, 0.8, -1.3, 0.6, RSS = 2.7, s^2 = 1.35, var = 1.35 / 5 = 0.27.
X4 = np.array([0.0, 1.0, 2.0, 3.0])
Y4 = np.array([1.0, 3.0, 2.0, 5.0])


def test_drift_hand_computed_four_points():
    r = drift_test(X4, Y4)
    assert isinstance(r, DriftResult)
    assert r.n == 4
    assert r.slope == pytest.approx(1.1, abs=1e-12)
    assert r.slope_err == pytest.approx(math.sqrt(0.27), abs=1e-12)
    assert r.t == pytest.approx(1.1 / math.sqrt(0.27), abs=1e-12)
    assert r.drift == pytest.approx(1.1 * 3 / 2.75, abs=1e-12)
    assert r.drift_err == pytest.approx(math.sqrt(0.27) * 3 / 2.75, abs=1e-12)
    cal = drift_null.calibration(4, DEFAULT_MAX_CORRELATION, DEFAULT_ALPHA)
    assert r.critical_t == cal.critical_t
    assert r.detectable == pytest.approx(cal.power_factor * r.drift_err)
    # residual lag-1 correlation: sum r_i r_(i+1) / 3 over sum r_i^2 / 4
    # = (-0.08 - 1.04 - 0.78) / 3 / (2.7 / 4)
    assert r.correlation == pytest.approx(-1.9 / 3 / 0.675)
    assert not r.significant()


def test_drift_errors_raise_the_variance_only_when_larger():
    # propagated variance: sum ((x - 1.5)/5)^2 err^2 = (2.25+0.25+0.25+2.25)/25 err^2 = err^2 / 5
    big = drift_test(X4, Y4, errors=np.full(4, 2.0))
    assert big.slope == pytest.approx(1.1)
    assert big.slope_err == pytest.approx(math.sqrt(4.0 / 5.0))
    small = drift_test(X4, Y4, errors=np.full(4, 0.1))
    assert small.slope_err == pytest.approx(math.sqrt(0.27))


def test_drift_nan_and_inf_ignored():
    x = np.array([0.0, 1.0, np.inf, 2.0, 3.0, 7.0])
    y = np.array([1.0, 3.0, 9.0, 2.0, 5.0, np.nan])
    r = drift_test(x, y)
    assert r.n == 4
    assert r.slope == pytest.approx(1.1)
    assert r.slope_err == pytest.approx(math.sqrt(0.27))
    # a NaN error drops its point too
    e = np.array([0.1, 0.1, 0.1, 0.1, np.nan, 0.1])
    assert drift_test(x, y, errors=e).n == 3


def test_drift_too_few_points_gives_nans():
    for x, y in [
        ([], []),
        ([1.0], [2.0]),
        ([1.0, 2.0], [2.0, 3.0]),
        ([1.0, 2.0, 3.0], [np.nan, 1.0, 2.0]),
        ([1.0, 1.0, 1.0], [1.0, 2.0, 3.0]),
    ]:
        r = drift_test(x, y)
        assert all(math.isnan(v) for v in (r.slope, r.slope_err, r.t, r.drift, r.drift_err))
        assert not r.significant()
    assert drift_test([1.0, 2.0], [2.0, 3.0]).n == 2
    with pytest.raises(ValueError):
        drift_test([1.0, 2.0, 3.0], [1.0, 2.0])


def test_drift_constant_and_exact_line():
    c = drift_test([0.0, 1.0, 2.0, 3.0], [2.0] * 4)
    assert (c.slope, c.t, c.drift) == (0.0, 0.0, 0.0)
    line = drift_test([0.0, 1.0, 2.0, 3.0], [1.0, 2.0, 3.0, 4.0])
    assert line.slope == pytest.approx(1.0)
    assert line.t == math.inf or abs(line.t) > 1e6


# --- the calibration of the drift test -------------------------------------------------------


@pytest.mark.parametrize("n", [4, 6, 10])
def test_gaussian_white_noise_critical_value_is_students(n):
    """Independent Gaussian windows: t of an OLS slope is Student t with n - 2 dof, so the
    Monte Carlo null's 0.27 % quantile must be that of Student's distribution (MC error)."""
    slope, se = drift_null._null_sample(n, 0.0, "gaussian")
    mc = np.quantile(np.abs(slope) / se, 1.0 - DEFAULT_ALPHA)
    assert mc == pytest.approx(scipy_stats.t.isf(DEFAULT_ALPHA / 2, n - 2), rel=0.08)
    # and the test's critical value is at least that (the skewed noise may need more)
    assert drift_null.calibration(n, 0.0, DEFAULT_ALPHA).critical_t >= 0.95 * mc


def test_large_n_limit_is_the_inflated_gaussian():
    cal = drift_null.calibration(10_000, 0.5, DEFAULT_ALPHA)
    inflation = math.sqrt(1.5 / 0.5)
    assert cal.critical_t == pytest.approx(3.0 * inflation, rel=1e-3)
    assert cal.power_factor == pytest.approx((3.0 + 0.8416) * inflation, rel=1e-3)


def test_calibration_is_deterministic_and_grows_with_the_correlation():
    a = drift_null.calibration(8, 0.5, 0.01)
    drift_null.calibration.cache_clear()
    assert drift_null.calibration(8, 0.5, 0.01) == a
    weaker = drift_null.calibration(8, 0.2, 0.01)
    assert weaker.critical_t < a.critical_t and weaker.power_factor < a.power_factor
    with pytest.raises(ValueError, match="at least 3"):
        drift_null.calibration(2, 0.5, 0.01)
    with pytest.raises(ValueError, match="max_correlation"):
        drift_null.calibration(8, 1.0, 0.01)


def fresh_ar1(n, phi, size, noise, seed):
    """AR(1) series from another random stream than the calibration's."""
    return drift_null.ar1_noise(n, phi, size, noise, np.random.default_rng(seed))


@pytest.mark.parametrize("noise", drift_null.NOISES)
@pytest.mark.parametrize("n", [6, 12])
def test_false_positive_rate_is_nominal_at_the_bound(noise, n):
    """At the calibrated correlation the test flags a stationary series at its level, for
    Gaussian and for skewed noise (4000 fresh series; 5 % level so that the binomial error
    is small): within 3 binomial standard errors of 5 % for the less favourable noise, and
    not above it for the other."""
    alpha, phi, size = 0.05, DEFAULT_MAX_CORRELATION, 4000
    y = fresh_ar1(n, phi, size, noise, seed=7 + n)
    x = np.arange(n, dtype=float)
    flagged = np.mean(
        [drift_test(x, 10.0 + row, max_correlation=phi, alpha=alpha).significant() for row in y]
    )
    tol = 3.0 * math.sqrt(alpha * (1 - alpha) / size)
    assert flagged <= alpha + tol
    assert flagged >= (alpha - tol if noise == "gamma" else 0.0)


def test_weaker_correlation_is_conservative():
    n, size = 8, 4000
    y = fresh_ar1(n, 0.0, size, "gaussian", seed=3)
    flagged = np.mean([drift_test(np.arange(n), 10 + row, alpha=0.05).significant() for row in y])
    assert flagged < 0.05


def test_detectable_drift_is_found_with_the_stated_power():
    """A drift of the reported detectable size (computed from the median error under the
    null model) is found in about 80 % of series at the correlation bound."""
    n, phi, size, alpha = 10, DEFAULT_MAX_CORRELATION, 3000, 0.05
    cal = drift_null.calibration(n, phi, alpha)
    y = fresh_ar1(n, phi, size, "gamma", seed=21)
    _, se = drift_null.ols_slope_and_error(y)
    slope = cal.power_factor * float(np.median(se))
    x = np.arange(n, dtype=float)
    tests = [drift_test(x, row + slope * x, max_correlation=phi, alpha=alpha) for row in y]
    found = np.mean([r.significant() for r in tests])
    assert found == pytest.approx(0.8, abs=3.0 * math.sqrt(0.16 / size) + 0.02)


def stationary_frame(seed, n=40, phi=0.5, quantities=("U",)):
    rng = np.random.default_rng(seed)
    data = {"strain": np.linspace(0.05, 2.0, n)}
    for q in quantities:
        data[q] = 10.0 + ar1(n, phi, rng)
    return pd.DataFrame(data)


def test_linear_drift_flagged():
    n = 20
    strain = np.linspace(0.5, 4.5, n)  # span 4, mid 2.5
    rng = np.random.default_rng(11)
    # U = 5 (1 + 0.3 (s - 2.5) / 4): symmetric about the mid-strain, so mean(U) = 5 and
    # slope * span / mean = (5 * 0.3 / 4) * 4 / 5 = 0.30 exactly without noise.
    data = {
        "strain": strain,
        "U": 5.0 * (1.0 + 0.3 * (strain - 2.5) / 4.0) + 0.01 * rng.standard_normal(n),
        "T_g": 0.2 + 0.002 * rng.standard_normal(n),
        "E_e": 3.0 + 0.03 * rng.standard_normal(n),
        "T_k": 0.1 + 0.001 * rng.standard_normal(n),
    }
    out = stationarity(data)
    assert out["steady"] is False
    assert out["n_windows_tested"] == n
    assert out["drift_U"] == pytest.approx(0.30, abs=0.01)
    assert out["drift_U_t"] > out["drift_critical_t"]
    assert 0 < out["drift_U_err"] < 0.01
    # 20 windows with 0.2 % noise on U: a drift of under 5 % would have been seen
    cal = drift_null.calibration(n, DEFAULT_MAX_CORRELATION, DEFAULT_ALPHA)
    assert out["drift_U_detectable"] == pytest.approx(cal.power_factor * out["drift_U_err"])
    assert out["drift_U_detectable"] < 0.05
    for q in ("T_g", "E_e", "T_k"):
        assert abs(out[f"drift_{q}"]) < 0.02


def test_small_significant_drift_is_steady_within_the_tolerance():
    """A precise run drifting by 5 %: significant, steady only with a 10 % margin; the 30 %
    drift of the previous test stays unsteady under the same margin."""
    n = 20
    strain = np.linspace(0.5, 4.5, n)
    rng = np.random.default_rng(5)
    data = {
        "strain": strain,
        "U": 5.0 * (1.0 + 0.05 * (strain - 2.5) / 4.0) + 0.001 * rng.standard_normal(n),
        "T_g": 0.2 + 0.002 * rng.standard_normal(n),
        "E_e": 3.0 + 0.03 * rng.standard_normal(n),
        "T_k": 0.1 + 0.001 * rng.standard_normal(n),
    }
    strict = stationarity(data)
    assert strict["drift_U_t"] > 3 * strict["drift_critical_t"] and strict["steady"] is False
    assert strict["drift_U"] == pytest.approx(0.05, abs=0.002)
    assert stationarity(data, tolerance=0.1)["steady"] is True
    assert stationarity(data, tolerance=0.04)["steady"] is False
    data["U"] = 5.0 * (1.0 + 0.3 * (strain - 2.5) / 4.0)
    assert stationarity(data, tolerance=0.1)["steady"] is False
    with pytest.raises(ValueError, match="tolerance"):
        stationarity(data, tolerance=-0.1)


def test_stationarity_keys_and_values():
    df = stationary_frame(1, quantities=DEFAULT_QUANTITIES)
    out = stationarity(df)
    expected = {
        "steady",
        "n_windows_tested",
        "detectable_drift",
        "drift_critical_t",
        "window_correlation",
    } | {f"drift_{q}{s}" for q in DEFAULT_QUANTITIES for s in ("", "_err", "_t", "_detectable")}
    assert set(out) == expected
    assert isinstance(out["steady"], bool)
    assert out["n_windows_tested"] == 40
    r = drift_test(df["strain"], df["E_e"])
    assert out["drift_E_e"] == r.drift and out["drift_E_e_t"] == r.t
    assert out["drift_critical_t"] == r.critical_t
    assert out["window_correlation"] == drift_test(df["strain"], df["U"]).correlation
    # the power: the 80 % drift of each quantity; the run's the weakest of U and T_g
    assert out["drift_E_e_detectable"] == r.detectable
    assert out["detectable_drift"] == max(out[f"drift_{q}_detectable"] for q in ("U", "T_g"))
    # a looser level detects smaller drifts
    assert stationarity(df, sigma=2.0)["drift_E_e_detectable"] < r.detectable
    # a dict of arrays gives the same answer as the DataFrame
    assert stationarity({k: df[k].to_numpy() for k in df}) == out


def test_stationarity_too_few_windows():
    data = {
        "strain": [0.1, 0.2],
        "U": [1.0, 2.0],
        "T_g": [1.0, 1.0],
        "E_e": [3.0, 1.0],
        "T_k": [0.5, 0.6],
    }
    out = stationarity(data)
    assert out["steady"] is False
    assert out["n_windows_tested"] == 2
    assert all(math.isnan(v) for k, v in out.items() if k.startswith("drift_"))


def test_stationarity_nan_windows_and_errors():
    df = stationary_frame(2, quantities=("U", "T_g"))
    clean = stationarity(df, quantities=("U", "T_g"))
    df.loc[[3, 17], "U"] = np.nan
    out = stationarity(df, quantities=("U", "T_g"))
    assert out["n_windows_tested"] == 40  # T_g still uses every window
    assert out["drift_T_g"] == clean["drift_T_g"]
    assert math.isfinite(out["drift_U_t"])
    # a quantity with no usable windows does not decide the verdict
    df["T_g"] = np.nan
    only_u = stationarity(df, quantities=("U", "T_g"))
    assert math.isnan(only_u["drift_T_g_t"])
    u = drift_test(df["strain"], df["U"])
    assert only_u["steady"] == (not u.significant())
    with pytest.raises(KeyError):
        stationarity(df, quantities=("missing",))
    with pytest.raises(ValueError):
        stationarity(df, quantities=("U",), sigma=0.0)


# --- the estimators of pymbar ------------------------------------------------------------


@pytest.mark.parametrize("seed", range(4))
def test_inefficiency_and_equilibration_agree_with_pymbar(seed):
    """The kept estimators against pymbar.timeseries itself: g exactly (fast=False,
    mintime=3), the equilibration start exactly and n_eff up to pymbar's (N - t0 + 1)."""
    timeseries = pytest.importorskip("pymbar.timeseries")
    rng = np.random.default_rng(seed)
    x = np.exp(-np.arange(120) / 15.0) * 3.0 + ar1(120, 0.7, rng)
    assert statistical_inefficiency(x) == pytest.approx(
        timeseries.statistical_inefficiency(x, fast=False, mintime=3), rel=1e-12
    )
    t0, g, n_eff = detect_equilibration(x)
    t0_ref, g_ref, n_eff_ref = timeseries.detect_equilibration(x, fast=False)
    assert t0 == int(t0_ref)
    assert g == pytest.approx(float(g_ref), rel=1e-5)
    assert n_eff == pytest.approx(float(n_eff_ref) * (x.size - t0) / (x.size - t0 + 1), rel=1e-5)
