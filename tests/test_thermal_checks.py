"""Exact checks of the effective temperatures with real LAMMPS runs: an elastic,
frictionless disk fluid in a Langevin bath at T, weakly sheared in the Lees-Edwards box, through
the project's response template and estimators (simulation.thermal_check, a minute or two).

Measured (seed 1, 200 disks, nu = 0.5, T = 100, gamma_dot = 0.5, bath time 0.1 tau, strain
40): T_k = 1.002 T, T_GK = 0.92(7) T, T_rho = 1.07(6) T, T_ER = 1.02(8) T (D of the
field-free run, mu at f = 0.2 T/d_m); with 800 disks and strain 20: 0.999, 0.94(8), 1.06(3),
1.08(5).
"""

from __future__ import annotations

import pytest

from simulation import thermal_check

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def temperatures(tmp_path_factory):
    fluid = thermal_check.ThermalFluid()
    table = thermal_check.check(fluid, tmp_path_factory.mktemp("thermal"))
    return table.set_index("quantity")


def test_the_kinetic_temperature_is_the_bath_temperature(temperatures):
    assert abs(temperatures.loc["T_k", "ratio"] - 1.0) < 0.02


@pytest.mark.parametrize("member", ["T_GK", "T_rho", "T_ER"])
def test_every_member_gives_the_bath_temperature_within_ten_percent(temperatures, member):
    row = temperatures.loc[member]
    assert abs(row["ratio"] - 1.0) < 0.10, row.to_dict()
    # and the check is not passed by an error bar wider than the tolerance
    assert row["ratio_err"] < 0.10
