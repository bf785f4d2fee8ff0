"""Exact checks of the effective temperatures on a fluid of known temperature.

``python -m simulation.thermal_check OUT_DIR [--n-flow 200] [--strain 40] [--table out.csv]``

A fluid of elastic, frictionless disks (``e_n = 1``, ``mu = 0``: the contacts conserve
energy) in a Langevin bath at ``T`` (``lammps_inputs/langevin_bath.lmp``, on the velocity
relative to the affine flow), weakly sheared in the Lees-Edwards box, is in (or, at a weak
rate, next to) equilibrium at ``T``.  Every effective temperature the project measures must
give ``T`` there, through the same templates and estimators as the granular runs:

* ``T_GK`` (:mod:`analysis.stats.green_kubo`) of the field-free run at ``nu``;
* ``T_rho = Gamma_inf <a> dP/dnu`` (:mod:`analysis.study.density_fluctuations`),
  ``Gamma_inf`` of the field-free run at ``nu``, ``dP/dnu`` the central difference of the
  pressures of runs at ``nu -/+ d_nu``;
* ``T_ER = D_0 / mu`` (:mod:`analysis.stats.einstein`): D of the field-free run, mu of a run with a
  colour field ``f = field T / d_m``;
* ``T_k`` of the field-free run (the kinetic temperature; the bath's by construction).

Each run starts from its packing, is brought to the bath temperature by an equilibration
run (``EQUILIBRATION_TIME``, many bath times) and then measured.  Units: the project's (k_B
= 1, m_d, d_m, tau); T in m_d (d_m/tau)^2.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
from dataclasses import dataclass
from pathlib import Path

import pandas as pd
import yaml

from analysis.core import tables
from analysis.core.runmeta import RunMeta
from analysis.runpass import per_run
from analysis.stats import green_kubo
from analysis.study import density_fluctuations

from . import config, params, runs

#: Simulated time of the equilibration run before each measurement [tau].
EQUILIBRATION_TIME = 5.0
#: Longest lag of the displacement statistics [strain]; the fit starts at half of it.
MAX_LAG_STRAIN = 2.0


@dataclass(frozen=True)
class ThermalFluid:
    """The fluid of the exact checks and its runs.

    Attributes
    ----------
    T : float
        Bath temperature [m_d (d_m/tau)^2]: the disks are hard-disk-like (a head-on impact at
        the thermal speed overlaps by about ``sqrt(T m/(2 k_n))``, 1.6 % of d_m at 100).
    nu, d_nu : float
        Volume fraction of the measured state, and the step to its neighbours (dP/dnu).
    n_flow : int
        Disks; the box is ``16 sqrt(n_flow/200)`` d_m wide.
    gamma_dot : float
        Shear rate [1/tau]: weak, a few percent of the inverse collision time.
    bath_damp : float
        Damping time of the bath [tau]: ten times the mean free time, short enough that the
        stress correlation has no long hydrodynamic tail (with 1 tau the tail carries a tenth
        of the integral and the plateau rule cuts it).
    strain : float
        Strain of each measurement run at ``nu`` (a quarter of it at the neighbours).
    field : float
        Colour force in units of ``T / d_m`` (weak: D rises by a few percent at 0.2).
    seed : int
        Packing and bath seed.
    """

    T: float = 100.0
    nu: float = 0.5
    d_nu: float = 0.04
    n_flow: int = 200
    gamma_dot: float = 0.5
    bath_damp: float = 0.1
    strain: float = 40.0
    field: float = 0.2
    seed: int = 1

    def config(self) -> dict:
        """The validated study config of the fluid's runs."""
        return config.validate(
            {
                "study": "thermal_check",
                "geometry": "lees_edwards",
                "seeds": [self.seed],
                "system": {
                    "n_flow": self.n_flow,
                    "wall_length": 16.0 * math.sqrt(self.n_flow / 200.0),
                },
                "contact": {"e_n": 1.0, "mu": 0.0},
                "output": {"frames": 400, "min_sample_tc": 5.0},
                "steady": {"nu": [self.nu]},
                "ramp": {"enabled": False},
            },
            check_templates=False,
        )


def _spec(fluid: ThermalFluid, cfg: dict, H: float, strain: float, force: float) -> runs.ShearSpec:
    """A response-template run of the fluid: bath on, colour force ``force``, stress series."""
    contact = config.contact_model(cfg)
    every, sample = params.stress_sampling(contact.dt, contact.t_c, 1.0)
    variables = {
        "colour_field": 1,
        "colour_force": force,
        "heavy_fraction": 0.0,
        "heavy_mass_ratio": 1.0,
        "stress_every": every,
        "stress_sample_every": sample,
        "bath_T": fluid.T,
        "bath_damp": fluid.bath_damp,
        "bath_seed": fluid.seed,
    }
    # the displacement statistics over lags of strain 1 to 2 (2 to 4 tau at the default rate),
    # shorter in a run too short for ten such origins (the neighbours, measured for P only)
    max_lag = min(MAX_LAG_STRAIN, strain / 10.0)
    info = {
        "response": {
            "force": force,
            "force_per_pressure": 0.0 if force == 0 else math.nan,
            "P_source": math.nan,
            "source": "thermal bath",
            "heavy_fraction": 0.0,
            "heavy_mass_ratio": 1.0,
            "max_lag_strain": max_lag,
            "fit_from_strain": max_lag / 2.0,
            "stress_every": every,
            "stress_sample_every": sample,
        }
    }
    time = strain / fluid.gamma_dot
    return runs.ShearSpec(
        "response",
        fluid.gamma_dot * H,
        strain,
        time * 1.001,
        template="in.le_response.lmp",
        variables=variables,
        meta=info,
    )


def run_state(fluid: ThermalFluid, nu: float, strain: float, force: float, base: Path) -> Path:
    """Prepare, equilibrate and measure one state; the measurement's run directory (a run
    already finished is kept)."""
    cfg = fluid.config()
    tag = f"nu~{nu:g}/f~{force:g}"
    packing, eq, run = base / tag / "packing", base / tag / "equilibrate", base / tag / "run"
    if not (packing / "meta.json").exists():
        runs.prepare(cfg, nu, fluid.seed, packing)
    H = runs.read_meta(packing)["H"]
    if not (eq / "meta.json").exists():
        runs.run_shear_spec(
            cfg, _spec(fluid, cfg, H, EQUILIBRATION_TIME * fluid.gamma_dot, force), packing, eq
        )
    if not (run / "meta.json").exists():
        runs.run_shear_spec(cfg, _spec(fluid, cfg, H, strain, force), eq, run)
    return run


def check(fluid: ThermalFluid, base: str | Path) -> pd.DataFrame:
    """Run the states of the checks and measure every temperature.

    Returns
    -------
    DataFrame
        One row per temperature: ``quantity``, ``value``, ``err``, ``T`` (the bath's),
        ``ratio`` (value / T) and ``ratio_err``.
    """
    base = Path(base)
    centre = run_state(fluid, fluid.nu, fluid.strain, 0.0, base)
    field = run_state(fluid, fluid.nu, fluid.strain, fluid.field * fluid.T, base)
    sides = [
        run_state(fluid, fluid.nu + s * fluid.d_nu, fluid.strain / 4, 0.0, base) for s in (-1, 1)
    ]
    settings = fluid.config()["analysis"]
    systems = {p: per_run.analyze(p, settings) for p in (centre, field)}
    # the neighbours give their pressure only: the cell table and the system row
    pressures = [per_run.analyze_run(p, settings)[1].iloc[0] for p in sides]
    meta = RunMeta.read(centre)
    gk = green_kubo.run_green_kubo(meta).iloc[0]
    density = density_fluctuations.run_number_fluctuations(meta).iloc[-1]
    dP_dnu = (pressures[1]["P"] - pressures[0]["P"]) / (2 * fluid.d_nu)
    dP_err = math.hypot(*(float(p["P_err"]) for p in pressures)) / (2 * fluid.d_nu)
    T_rho = density_fluctuations.density_temperature(density["Gamma"], density["mean_area"], dP_dnu)
    T_rho_err = abs(T_rho) * math.hypot(
        density["Gamma_err"] / density["Gamma"], dP_err / dP_dnu if dP_dnu else 0.0
    )
    free = systems[centre]["einstein"]
    free = free[free["species"] == "all"].iloc[0]
    pulled = systems[field]["einstein"]
    pulled = pulled[pulled["species"] == "all"].iloc[0]
    T_ER = free["D"] / pulled["mu"]
    T_ER_err = abs(T_ER) * math.hypot(free["D_err"] / free["D"], pulled["mu_err"] / pulled["mu"])
    system = systems[centre]["system"].iloc[0]
    rows = [
        ("T_k", system["T_k"], math.nan),
        ("T_GK", gk["T_GK"], gk["T_GK_err"]),
        ("T_rho", T_rho, T_rho_err),
        ("T_ER", T_ER, T_ER_err),
    ]
    out = pd.DataFrame(rows, columns=["quantity", "value", "err"])
    out["T"] = fluid.T
    out["ratio"] = out["value"] / fluid.T
    out["ratio_err"] = out["err"] / fluid.T
    for key, value in dataclasses.asdict(fluid).items():
        out[key] = value
    return out


def main(argv=None) -> None:
    """Parse the command line, run the checks, print (and optionally write) the table."""
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("out", type=Path, help="directory of the runs (kept: a rerun reuses them)")
    defaults = ThermalFluid()
    ap.add_argument("--n-flow", type=int, default=defaults.n_flow)
    ap.add_argument("--strain", type=float, default=defaults.strain)
    ap.add_argument("--bath-damp", type=float, default=defaults.bath_damp)
    ap.add_argument("--table", type=Path, help="also write the table here (CSV)")
    args = ap.parse_args(argv)
    fluid = dataclasses.replace(
        defaults, n_flow=args.n_flow, strain=args.strain, bath_damp=args.bath_damp
    )
    table = check(fluid, args.out)
    print(
        yaml.safe_dump(
            table[["quantity", "value", "err", "ratio", "ratio_err"]].to_dict("records"),
            sort_keys=False,
        )
    )
    if args.table:
        tables.write_table(table, args.table)


if __name__ == "__main__":
    main()
