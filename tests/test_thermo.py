"""Sweep fits, c_v and T_m: the ideal 2D gas and synthetic sweeps with known answers."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from synthetic_runs import meta_record

from analysis.core.runmeta import RunMeta
from analysis.frame import energies
from analysis.runpass import summary
from analysis.stats import fits
from analysis.study import thermo


def ideal_gas_run(T, rng, n_windows=4, n_cells=2, n_per_cell=20_000, n_frames=5):
    """System row of a fake run: 2D Maxwellian disks, no rotation, no contacts, temperature T."""
    rows = []
    for w in range(n_windows):
        n = n_cells * n_per_cell
        cell = np.repeat(np.arange(n_cells), n_per_cell)
        vx, vy = rng.normal(0, np.sqrt(T), (2, n))
        s = energies.cell_window_stats(
            cell,
            np.ones(n),
            np.full(n, 0.5),
            vx,
            vy,
            np.zeros(n),
            np.array([], int),
            np.array([]),
            n_frames=n_frames,
            n_cells=n_cells,
            law=1.0,
        )
        rows.append(
            pd.DataFrame(
                {
                    "window": w,
                    "t_start": w,
                    "t_end": w + 1,
                    "strain": w,
                    "nu": 0.1,
                    "H": 10.0,
                    "cell": np.arange(n_cells),
                    **s,
                }
            )
        )
    meta = RunMeta.from_dict(
        meta_record(
            protocol="sweep",
            nu=0.1,
            v_wall=T,
            seed=1,
            strain=1.0,
            n_flow=n_cells * n_per_cell,
            k_n=1.0,
            dt=1.0,
            L_x=10.0,
            H=10.0,
            d_wall=1.0,
            sample_every=1,
            n_frames=n_windows * n_frames,
            files={"atoms": "atoms.dump.gz", "contacts": "contacts.dump.gz"},
        ),
        "ideal_gas",
    )
    return summary.system_summary(
        pd.concat(rows, ignore_index=True), meta, {"window_frames": n_frames}
    )


def test_ideal_gas_model_temperature_equals_kinetic_temperature():
    rng = np.random.default_rng(2)
    temps = [0.01, 0.1, 1.0, 10.0, 100.0]
    rows = pd.concat([ideal_gas_run(T, rng) for T in temps], ignore_index=True)
    np.testing.assert_allclose(rows["T_k"], temps, rtol=0.02)
    # no rotation, no contacts: U = E_kin, which exceeds T_k only by the sample mean flow (~T/N)
    np.testing.assert_allclose(rows["U"], rows["T_k"], rtol=1e-3)
    assert np.all(rows["U"] >= rows["T_k"])
    np.testing.assert_allclose(rows["dU2"], np.square(temps), rtol=0.05)  # Var(m v^2/2) = T^2 in 2D
    assert np.all(rows["T_k_err"] > 0)
    sweep, fit = thermo.sweep_table(rows, tm_form="sqrt_ratio")
    assert fit["a"] == pytest.approx(1.0, abs=0.01)
    assert fit["a_err"] < 0.01
    np.testing.assert_allclose(sweep["c_v"], 1.0, rtol=0.03)
    np.testing.assert_allclose(sweep["T_m"], sweep["T_k"], rtol=0.04)
    # the error bars are honest: T_m within 3 sigma of T_k
    assert np.all(
        np.abs(sweep["T_m"] - sweep["T_k"])
        < 3 * np.hypot(sweep["T_m_err"], sweep["T_k_err"]) + 1e-12
    )
    # with c_v = 1 the printed form agrees too
    printed, _ = thermo.sweep_table(rows, tm_form="printed")
    np.testing.assert_allclose(printed["T_m"], sweep["T_k"], rtol=0.05)


def _rows(v, U, T_g, rel_err=0.01, dU2=None):
    n = len(v)
    d = {
        "nu": 0.86,
        "v_wall": v,
        "U": U,
        "T_g": T_g,
        "T_k": 0.1 * T_g,
        "T_e": 0.9 * T_g,
        "E_kin": 0.2 * U,
        "E_e_mean": 0.8 * U,
        "dU2": np.ones(n) if dU2 is None else dU2,
    }
    for q in thermo.SWEEP_QUANTITIES:
        if q in d:  # no U_cv: the paper's U serves for c_v too
            d[q + "_err"] = rel_err * np.abs(d[q])
    return pd.DataFrame(d)


def test_power_law_exact_data():
    T = np.logspace(-3, 2, 8)
    U = 3.0 * T**2.0
    fit = fits.fit_power_law(T, U)
    assert fit.a == pytest.approx(2.0, abs=1e-12) and fit.C == pytest.approx(3.0, rel=1e-12)
    assert fit.a_err == pytest.approx(0.0, abs=1e-10)
    cv, cv_err = fit.c_v(T)
    np.testing.assert_allclose(cv, 6.0 * T, rtol=1e-10)
    # fit_min_U drops the small-U points
    part = fits.fit_power_law(T, U, U_min=1.0)
    assert part.n == int(np.sum(U >= 1.0)) and part.U_min >= 1.0
    with pytest.raises(ValueError, match="fit_min_U"):
        fits.fit_power_law(T, U, U_min=1e9)


def test_power_law_error_matches_scatter():
    """The reported standard error of a matches the spread of a over noisy realisations."""
    rng = np.random.default_rng(0)
    T = np.logspace(-2, 2, 10)
    a_hat, a_err = [], []
    for _ in range(2000):
        U = 2.0 * T**1.5 * np.exp(rng.normal(0, 0.1, T.size))
        f = fits.fit_power_law(T, U)
        a_hat.append(f.a)
        a_err.append(f.a_err)
    assert np.mean(a_hat) == pytest.approx(1.5, abs=0.005)
    assert np.mean(a_err) == pytest.approx(np.std(a_hat), rel=0.1)


def test_log_speed_fit_and_model_temperature_forms():
    v = np.logspace(-4, 1, 6)
    U = 5.0 + 0.4 * np.log(v)
    T_g = 2.0 + 0.1 * np.log(v)
    dU2 = np.full(6, 0.16)
    lf = fits.fit_log_speed(v, U, T_g, slow_fraction=0.5)
    assert lf.c_v == pytest.approx(4.0) and lf.v_max == pytest.approx(v[2])
    assert lf.U_fit.slope == pytest.approx(0.4) and lf.T_g_fit.intercept == pytest.approx(2.0)
    sweep, fit = thermo.sweep_table(
        _rows(v, U, T_g, dU2=dU2), tm_form="sqrt_ratio", slow_fraction=0.5
    )
    slow = sweep["in_lnv_fit"].to_numpy()
    assert slow.tolist() == [True, True, True, False, False, False]
    np.testing.assert_allclose(sweep.loc[slow, "c_v_lnv"], 4.0)
    np.testing.assert_allclose(sweep.loc[slow, "T_m_lnv"], np.sqrt(0.16 / 4.0))  # sqrt(dU2/c_v)
    assert sweep.loc[~slow, "T_m_lnv"].isna().all()
    printed, _ = thermo.sweep_table(_rows(v, U, T_g, dU2=dU2), tm_form="printed", slow_fraction=0.5)
    np.testing.assert_allclose(printed.loc[slow, "T_m_lnv"], np.sqrt(0.16) / 4.0)  # sqrt(dU2)/c_v
    assert fit["B"] == pytest.approx(0.4) and fit["D"] == pytest.approx(0.1) and fit["n_lnv"] == 3


def test_model_temperature_error_propagation():
    tm, err = thermo.model_temperature(4.0, 1.0, dU2_err=0.4, c_v_err=0.1)
    assert tm == pytest.approx(2.0)
    assert err == pytest.approx(2.0 * 0.5 * np.hypot(0.1, 0.1))
    tm, err = thermo.model_temperature(4.0, 2.0, dU2_err=0.4, c_v_err=0.2, form="printed")
    assert tm == pytest.approx(1.0)
    assert err == pytest.approx(1.0 * np.hypot(0.05, 0.1))
    with pytest.raises(ValueError, match="tm_form"):
        thermo.model_temperature(1.0, 1.0, form="other")


def test_seeds_at_one_speed_are_combined_and_one_nu_required():
    v = np.array([0.1, 0.1, 1.0, 10.0])
    rows = _rows(v, np.array([1.0, 3.0, 10.0, 100.0]), np.array([1.0, 1.0, 5.0, 50.0]))
    sweep, fit = thermo.sweep_table(rows)
    assert sweep["v_wall"].tolist() == [0.1, 1.0, 10.0]
    assert sweep["U"].iloc[0] == 2.0 and sweep["n_runs"].iloc[0] == 2
    # the seeds disagree (1 and 3): the seed-to-seed error std/sqrt(2) = 1 beats the statistical
    # sqrt(0.01^2 + 0.03^2)/2; where they agree (T_g 1 and 1) the statistical error stays
    assert sweep["U_err"].iloc[0] == pytest.approx(1.0)
    assert sweep["T_g_err"].iloc[0] == pytest.approx(np.hypot(0.01, 0.01) / 2)
    rows.loc[0, "nu"] = 0.80
    with pytest.raises(ValueError, match="one nu"):
        thermo.sweep_table(rows)


def _seeded_sweep(a_by_seed, steady=None):
    """Exact power laws U = T_g^a, one system row per seed and speed (four speeds)."""
    v = np.array([0.1, 1.0, 10.0, 100.0])
    T_g = np.array([0.01, 0.1, 1.0, 10.0])
    frames = []
    for seed, a in enumerate(a_by_seed, start=1):
        rows = _rows(v, T_g**a, T_g, rel_err=1e-6)
        rows["seed"] = seed
        rows["steady"] = True if steady is None else steady[seed - 1]
        frames.append(rows)
    return pd.concat(frames, ignore_index=True)


def test_exponent_error_includes_seed_to_seed_scatter():
    """Three packings with exact exponents 1.9, 2.0, 2.1: a's error is their SEM, not the fit's."""
    rows = _seeded_sweep([1.9, 2.0, 2.1])
    _, fit = thermo.sweep_table(rows)
    assert fit["n_seeds"] == 3
    sem = np.std([1.9, 2.0, 2.1], ddof=1) / np.sqrt(3)  # 0.0577
    assert fit["a_seed_err"] == pytest.approx(sem, rel=1e-6)
    assert fit["a_err"] == pytest.approx(sem, rel=1e-6)  # the pooled fit alone is near-exact
    # one seed: no seed error, the fit error
    _, one = thermo.sweep_table(rows[rows["seed"] == 2])
    assert one["a"] == pytest.approx(2.0, abs=1e-9) and one["a_err"] < 1e-6
    assert "a_seed_err" not in one


def test_steady_only_fits_exclude_unsteady_speeds():
    rows = _seeded_sweep([2.0])
    rows.loc[rows["v_wall"] == 100.0, "U"] *= 10  # an unsteady point far off the law
    rows.loc[rows["v_wall"] == 100.0, "steady"] = False
    sweep, fit = thermo.sweep_table(rows, steady_only=True)
    assert fit["a"] == pytest.approx(2.0, abs=1e-9) and fit["n_power"] == 3
    assert sweep["steady"].tolist() == [True, True, True, False]
    assert sweep["in_power_fit"].tolist() == [True, True, True, False]
    _, all_points = thermo.sweep_table(rows, steady_only=False)
    assert all_points["a"] > 2.1 and all_points["n_power"] == 4


def test_steady_only_averages_the_steady_runs_of_a_speed():
    """Three seeds; at v = 100 seed 3 is unsteady and far off: the speed enters the fit with the
    mean of seeds 1 and 2; a speed with no steady run stays in the table, unfitted."""
    rows = _seeded_sweep([2.0, 2.0, 2.0])
    off = (rows["v_wall"] == 100.0) & (rows["seed"] == 3)
    rows.loc[off, "U"] *= 10
    rows.loc[off, "steady"] = False
    sweep, fit = thermo.sweep_table(rows, steady_only=True)
    fast = sweep[sweep["v_wall"] == 100.0].iloc[0]
    assert fast["steady"] and fast["n_runs"] == 2 and fast["U"] == pytest.approx(100.0)
    assert fit["a"] == pytest.approx(2.0, abs=1e-9) and fit["n_power"] == 4
    rows.loc[rows["v_wall"] == 0.1, "steady"] = False
    sweep, fit = thermo.sweep_table(rows, steady_only=True)
    slow = sweep[sweep["v_wall"] == 0.1].iloc[0]
    assert not slow["steady"] and slow["n_runs"] == 3 and not slow["in_power_fit"]
    assert fit["n_power"] == 3


def test_figures_draw_one_panel_per_nominal_nu():
    """Seed averages differ in the last digits of nu; the figures still draw one panel per nu."""
    from analysis.figures import paper

    v = np.array([0.1, 1.0, 10.0])
    sweep, _ = thermo.sweep_table(_rows(v, np.array([1.0, 3.0, 9.0]), np.array([1.0, 2.0, 4.0])))
    sweep["nu"] = 0.86 + np.array([0.0, 1e-13, -1e-13])
    fig = paper.fig4_temperatures(sweep)
    assert [ax.get_title() for ax in fig.axes if ax.get_title()] == ["ν = 0.86"]


def test_model_temperature_for_every_du2_definition():
    """Each definition's T_m uses its own dU2 and its own U for c_v: with U = T_g^2 every
    c_v is 2 T_g, so T_m = sqrt(dU2 / (2 T_g)) for the sqrt_ratio form, by hand."""
    v = np.array([0.1, 1.0, 10.0])
    T_g = np.array([1.0, 2.0, 4.0])
    rows = _rows(v, T_g**2, T_g)
    scale = {"comoving": 1.0, "lab": 4.0, "system": 9.0}
    for du2, k in scale.items():
        rows[f"dU2_{du2}"], rows[f"dU2_{du2}_err"] = k * T_g, 0.01 * k * T_g
        rows[f"U_{du2}"], rows[f"U_{du2}_err"] = T_g**2, 0.01 * T_g**2
    by_du2 = thermo.model_temperature_by_du2(rows, {"tm_form": "sqrt_ratio"})
    assert list(by_du2["v_wall"]) == list(v)
    for du2, k in scale.items():
        np.testing.assert_allclose(by_du2[f"T_m_{du2}"], np.sqrt(k * T_g / (2 * T_g)), rtol=1e-9)
        assert np.all(by_du2[f"T_m_{du2}_err"] > 0)
    # the configured definition's T_m is the same number as the sweep table's
    sweep, _ = thermo.sweep_table(thermo.with_du2(rows, "lab"))
    np.testing.assert_allclose(sweep["T_m"], by_du2["T_m_lab"], rtol=0, atol=0)
