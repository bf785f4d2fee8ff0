"""The Green-Kubo estimator on series with a known correlation integral, by hand, and the
stress series' file handling (reading, merging resumed segments)."""

from __future__ import annotations

import gzip

import numpy as np
import pytest
from scipy import signal

from analysis.stats import green_kubo
from simulation import checkpoints


def ar1(n: int, phi: float, seed: int, mean: float = 0.0) -> np.ndarray:
    """An AR(1) series x_i = phi x_(i-1) + e_i (unit innovations), started stationary."""
    rng = np.random.default_rng(seed)
    e = rng.standard_normal(n)
    e[0] /= np.sqrt(1 - phi**2)
    return signal.lfilter([1.0], [1.0, -phi], e) + mean


def ar1_integral(phi: float, row_time: float) -> float:
    """int_0^inf C(t) dt of an AR(1) series of rows ``row_time`` apart, as the trapezoid sum
    row_time (C_0/2 + sum_k>=1 C_k) with C_k = phi^k / (1 - phi^2)."""
    var = 1.0 / (1.0 - phi**2)
    return row_time * var * (0.5 + phi / (1.0 - phi))


def test_autocovariance_matches_the_direct_sum():
    x = np.array([1.0, 3.0, 2.0, 5.0, 4.0])
    d = x - x.mean()
    direct = [np.mean(d[: len(x) - k] * d[k:]) for k in range(3)]
    assert green_kubo.autocovariance(x, 2) == pytest.approx(direct, rel=1e-12)


def test_plateau_lag_and_trapezoid_by_hand():
    acov = np.array([4.0, 2.0, 1.0, -0.5, 0.3])
    # k = 1, 2: the means over (k, k + 1) are 1.5 and 0.25; k = 3: (-0.5 + 0.3)/2 < 0
    assert green_kubo.plateau_lag(acov) == 3
    # 0.1 (4/2 + 2 + 1 - 0.5)
    assert green_kubo.trapezoid_integral(acov, 0.1, 3) == pytest.approx(0.45)
    assert green_kubo.plateau_lag(np.array([1.0, 0.5, 0.2])) == 2
    # a single noisy crossing at k = 2 does not cut the positive tail at 3 and 4; at k = 4
    # the window widens to (4, 5, 6), whose mean (0.5 - 1 - 1)/3 is negative
    assert green_kubo.plateau_lag(np.array([4.0, 2.0, -0.1, 1.0, 0.5, -1.0, -1.0])) == 4


def test_jackknife_of_a_mean_is_the_standard_error():
    blocks = [1.0, 2.0, 4.0, 7.0]
    mean, err = green_kubo.block_jackknife(np.mean, blocks)
    assert mean == pytest.approx(3.5)
    assert err == pytest.approx(np.std(blocks, ddof=1) / 2.0)


def test_temperature_of_an_ar1_series_with_a_known_integral():
    phi, row_time, area, gamma_dot, mean = 0.8, 0.01, 50.0, 0.2, 30.0
    s = ar1(200_000, phi, seed=3, mean=mean)
    est = green_kubo.green_kubo(s, row_time, area, gamma_dot)
    exact = area * ar1_integral(phi, row_time) / (mean / gamma_dot)
    assert est.resolved
    assert abs(est.T_GK - exact) < 3 * est.T_GK_err
    assert est.T_GK_err < 0.05 * exact
    assert est.eta == pytest.approx(mean / gamma_dot, rel=0.01)


def test_the_jackknife_error_is_the_scatter_of_independent_series():
    phi, row_time = 0.6, 1.0
    estimates = [
        green_kubo.green_kubo(ar1(20_000, phi, seed, mean=10.0), row_time, 1.0, 1.0)
        for seed in range(12)
    ]
    spread = np.std([e.T_GK for e in estimates], ddof=1)
    typical = np.median([e.T_GK_err for e in estimates])
    assert 0.5 < typical / spread < 2.0


#: AR(1) coefficient of the pooled-estimate calibration: integrated correlation time
#: (1 + phi) / (1 - phi) = 19 rows.
POOL_PHI = 0.9


def _pooled_states(run_rows: int, n_runs: int, n_states: int = 30, first_seed: int = 7):
    """Pooled estimates of ``n_states`` independent states of ``n_runs`` AR(1) runs each
    (mean 10, area and rate 1, so the exact T_GK is the integral over 10)."""
    return [
        green_kubo.pooled_green_kubo(
            [ar1(run_rows, POOL_PHI, 1000 * k + j + first_seed, mean=10.0) for j in range(n_runs)],
            1.0,
            1.0,
            1.0,
        )
        for k in range(n_states)
    ]


@pytest.mark.parametrize(
    "run_rows, n_runs, bias, error_ratio",
    [
        # 12 runs of 16 correlation times: the plateau rule keeps positive noise, +9 % (one
        # series of the same length: +22 %), and the jackknife over runs gives 0.6 of the
        # scatter
        (300, 12, (0.0, 0.15), (0.45, 0.75)),
        # 12 runs of 53 correlation times: +4 %, 0.84 of the scatter
        (1000, 12, (-0.03, 0.08), (0.65, 1.05)),
        # 3 runs of 53 correlation times (three field-free seeds, the 2000-disk study's
        # regime): here +4 %, scatter 28 % of the value, the 3-block jackknife 0.66 of it;
        # another 60 states (other seeds) gave +20 %, 56 % and 0.38: heavy tails (a few
        # long plateau lags), so only loose bounds hold
        (1000, 3, (-0.05, 0.3), (0.3, 0.8)),
    ],
)
def test_pooled_short_runs_are_calibrated_on_a_known_integral(run_rows, n_runs, bias, error_ratio):
    """Over independent states of a few runs each: the mean of the pooled estimates against
    the exact integral (its bias), and their jackknife error against their scatter."""
    exact = ar1_integral(POOL_PHI, 1.0) / 10.0
    states = _pooled_states(run_rows, n_runs, n_states=60 if n_runs < 12 else 30)
    values = np.array([e.T_GK for e in states])
    assert bias[0] < values.mean() / exact - 1.0 < bias[1]
    ratio = np.median([e.T_GK_err for e in states]) / values.std(ddof=1)
    assert error_ratio[0] < ratio < error_ratio[1]
    assert states[0].n_blocks == n_runs and states[0].n_rows == n_runs * run_rows


def test_a_short_run_alone_is_flagged_and_pooling_needs_two_runs():
    runs = [ar1(600, POOL_PHI, seed, mean=10.0) for seed in range(3)]
    assert not green_kubo.green_kubo(runs[0], 1.0, 1.0, 1.0).resolved  # blocks of 60 rows
    assert green_kubo.pooled_green_kubo(runs, 1.0, 1.0, 1.0).resolved
    with pytest.raises(ValueError, match="at least 2 runs"):
        green_kubo.pooled_green_kubo(runs[:1], 1.0, 1.0, 1.0)


def test_interval_means_keep_the_integral():
    """Rows that are means of 10 samples (as LAMMPS writes them) give the integral of the
    underlying series."""
    phi, dt = 0.95, 0.001
    fine = ar1(400_000, phi, seed=5, mean=20.0)
    rows = fine.reshape(-1, 10).mean(axis=1)
    est_fine = green_kubo.green_kubo(fine, dt, 1.0, 1.0)
    est_rows = green_kubo.green_kubo(rows, 10 * dt, 1.0, 1.0)
    assert est_fine.integral == pytest.approx(ar1_integral(phi, dt), rel=0.1)
    assert abs(est_rows.integral - est_fine.integral) < 3 * est_fine.T_GK_err * 20.0


def test_a_short_series_is_refused():
    with pytest.raises(ValueError, match="at least 200 rows"):
        green_kubo.green_kubo(np.ones(50), 1.0, 1.0, 1.0)
    with pytest.raises(ValueError, match="gamma_dot"):
        green_kubo.green_kubo(np.ones(500), 1.0, 1.0, 0.0)


HEADER = (
    "# Time-averaged data for fix stress_series\n# TimeStep c_stress[1] c_stress[2] c_stress[4]\n"
)


def test_read_stress_series_refuses_gaps_and_bad_rows(tmp_path):
    good = tmp_path / "s.txt"
    good.write_text(HEADER + "50 1 2 -3\n100 1 2 -4\n150 1 2 -5\n")
    table = green_kubo.read_stress_series(good)
    assert list(table["P_xy"]) == [-3.0, -4.0, -5.0]
    gap = tmp_path / "gap.txt"
    gap.write_text(HEADER + "50 1 2 -3\n100 1 2 -4\n200 1 2 -5\n")
    with pytest.raises(ValueError, match="not evenly spaced"):
        green_kubo.read_stress_series(gap)
    bad = tmp_path / "bad.txt"
    bad.write_text(HEADER + "50 1 2\n")
    with pytest.raises(ValueError, match="line 3 has 3 columns"):
        green_kubo.read_stress_series(bad)
    empty = tmp_path / "empty.txt"
    empty.write_text(HEADER)
    with pytest.raises(ValueError, match="no data rows"):
        green_kubo.read_stress_series(empty)


def test_merged_segments_keep_each_row_once(tmp_path):
    """A run killed after step 200 and resumed from its checkpoint at step 100: the merged
    series keeps segment 0 up to step 100 and segment 1 after it, and a row cut short by the
    kill is dropped."""
    (tmp_path / checkpoints.series_segment_name(0)).write_text(
        HEADER + "50 1 1 -1\n100 1 1 -2\n150 1 1 -99\n200 1 1 -99\n250 1 1"
    )
    (tmp_path / checkpoints.series_segment_name(1)).write_text(HEADER + "150 1 1 -3\n200 1 1 -4\n")
    checkpoints.write_segments(tmp_path, [{"index": 0, "start": 0}, {"index": 1, "start": 100}])
    checkpoints.merge_series(tmp_path, "stress.txt.gz")
    with gzip.open(tmp_path / "stress.txt.gz", "rt") as fh:
        assert fh.read().count("#") == 2
    table = green_kubo.read_stress_series(tmp_path / "stress.txt.gz")
    assert list(table["step"]) == [50, 100, 150, 200]
    assert list(table["P_xy"]) == [-1.0, -2.0, -3.0, -4.0]
    assert not list(tmp_path.glob("stress.part*.txt"))
