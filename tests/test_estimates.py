"""The introduction's R_E estimate reproduces the paper's quoted range."""

import numpy as np
import pytest

from analysis.estimates import elastic_kinetic_ratio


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
