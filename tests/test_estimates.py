"""The introduction's R_E estimate reproduces the paper's quoted range."""

import math

import numpy as np
import pytest

from analysis.core import estimates
from analysis.core.estimates import elastic_kinetic_ratio


def test_photoelastic_range_from_the_paper():
    E_y, P, rho = 5e6, 160.0, 1.2e3  # Pa, Pa, kg/m^3 (1.2 g/cm^3)
    v = np.logspace(np.log10(6e-4), np.log10(2e-2), 20)
    R = elastic_kinetic_ratio(P, E_y, rho, v, C=1.0)
    assert np.all((R >= 0.3) & (R <= 4e2))
    assert R[-1] == pytest.approx(0.336, rel=0.01)  # v = 2e-2 m/s
    assert R[0] == pytest.approx(373.3, rel=0.01)  # v = 6e-4 m/s
    assert np.all(np.diff(R) < 0)  # faster -> kinetic dominates


def test_scalings():
    base = elastic_kinetic_ratio(1.0, 1.0, 1.0, 1.0)
    assert base == 1.0
    assert elastic_kinetic_ratio(8.0, 1.0, 1.0, 1.0) == pytest.approx(8.0 ** (5 / 3))
    assert elastic_kinetic_ratio(1.0, 1.0, 1.0, 2.0, C=3.0) == pytest.approx(0.75)


def test_the_papers_R_E_arithmetic():
    """The introduction's two cases with C = 1: Howell's photoelastic disks (E_y = 5 MPa,
    P ~ 160 Pa, rho = 1.2 g/cm^3, v = 6e-4 ... 2e-2 m/s) give 0.3 <= R_E <= 4e2, and glass
    spheres (E_y 5000x larger, rho ~ 2 g/cm^3, P at the base of a 10 cm column) give
    R_E ~ 1 at a few mm/s."""
    howell = elastic_kinetic_ratio(160.0, 5e6, 1200.0, np.array([2e-2, 6e-4]))
    assert howell[0] == pytest.approx(0.33, rel=0.02)
    assert howell[1] == pytest.approx(370.0, rel=0.02)
    column = 2000.0 * 9.81 * 0.1  # rho g h [Pa]
    glass = elastic_kinetic_ratio(column, 5000 * 5e6, 2000.0, np.array([2e-3, 5e-3]))
    assert 0.5 < glass[1] < 1.0 < glass[0] < 5.0


def test_power_law_fit_by_hand():
    x = np.array([1.0, 4.0, 16.0, 64.0, -1.0])  # the negative point is left out
    fit = estimates.power_law_fit(x, 2.0 * np.sqrt(np.abs(x)))
    assert fit["n"] == 4
    assert fit["slope_b"] == pytest.approx(0.5, rel=1e-12)
    assert fit["prefactor_A"] == pytest.approx(2.0, rel=1e-12)
    assert fit["x_at_y_eq_1"] == pytest.approx(0.25, rel=1e-12)  # 2 sqrt(x) = 1
    assert fit["rms_scatter_decades"] == pytest.approx(0.0, abs=1e-12)
    assert math.isnan(estimates.power_law_fit([1.0, 2.0], [1.0, 2.0])["slope_b"])
