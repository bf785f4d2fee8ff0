"""The run plan of a study: which packings, shear runs and ramps a config asks for.

Kept free of Snakemake so it can be tested and used from notebooks; the rules in
``workflow/rules`` only turn these lists into paths.  Paths name their
parameters, e.g. ``steady/nu~0.86/v~1/seed~1``.
"""

from __future__ import annotations

from dataclasses import dataclass

#: Figures the workflow draws (basename under results/<study>/figures/) and the
#: aggregate tables each one is drawn from.
FIGURE_INPUTS = {
    "fig1_profiles": ("ramp_profiles",),
    "fig2_timeseries": ("steady_timeseries",),
    "fig3_tg_vs_u": ("sweep", "sweep_fits"),
    "fig4_temperatures": ("sweep",),
    "energy_distributions": ("energy_distributions",),
    "velocity_distributions": ("velocity_distributions", "distribution_shapes"),
    "scaled_energy_distributions": ("scaled_energy_distributions", "force_distributions"),
    "force_distributions": ("force_distributions", "distribution_shapes"),
    "elastic_kinetic_ratio": ("steady_runs", "sweep_runs"),
    "rheology": ("steady_runs", "sweep_runs"),
    "inertial_number_scaling": ("steady_runs", "sweep_runs"),
    "heat_profiles": ("heat_profiles",),
    "effective_temperatures": ("effective_temperatures",),
}
FIGURES = tuple(FIGURE_INPUTS)
#: Aggregate tables (basename under results/<study>/tables/).
TABLES = (
    "steady_runs",
    "steady_timeseries",
    "heat_profiles",
    "sweep_runs",
    "sweep",
    "sweep_fits",
    "ramp_profiles",
    "energy_distributions",
    "energy_moments",
    "velocity_distributions",
    "scaled_energy_distributions",
    "force_distributions",
    "distribution_shapes",
    "response_runs",
    "effective_temperatures",
)


def fmt(value: float) -> str:
    """Number as it appears in a path: shortest general form (0.8, 0.01, 10, 1e-05)."""
    return f"{float(value):g}"


@dataclass(frozen=True)
class ShearRun:
    """One shear run at fixed nu: ``protocol`` is ``steady`` or ``sweep``.

    ``previous`` is the run whose final state this one continues from (the
    next faster speed of a ladder), or None to start from the packing at rest.
    """

    protocol: str
    nu: float
    v_wall: float
    seed: int
    strain: float
    max_time: float
    min_time: float = 0.0
    previous: "ShearRun | None" = None

    @property
    def path(self) -> str:
        return f"{self.protocol}/nu~{fmt(self.nu)}/v~{fmt(self.v_wall)}/seed~{self.seed}"

    @property
    def start(self) -> str:
        """``rest`` (from the packing) or ``ladder`` (from the previous run's final state)."""
        return "rest" if self.previous is None else "ladder"

    @property
    def start_path(self) -> str:
        """Relative directory of the start state: the packing or the previous run."""
        return packing_path(self.nu, self.seed) if self.previous is None else self.previous.path


@dataclass(frozen=True)
class RampRun:
    """The shear-while-compressing run from ``nu_start`` to ``nu_end``."""

    nu_start: float
    nu_end: float
    v_wall: float
    seed: int

    @property
    def path(self) -> str:
        return (
            f"ramp/nu~{fmt(self.nu_start)}-{fmt(self.nu_end)}/v~{fmt(self.v_wall)}/seed~{self.seed}"
        )


@dataclass(frozen=True)
class ResponseRun:
    """A steady or sweep run continued with the colour field of the Einstein relation.

    ``force_per_pressure`` is the amplitude f / (P d_m), P the pressure measured in
    ``source``; the run keeps the source's speed.
    """

    source: ShearRun
    force_per_pressure: float
    strain: float
    max_time: float

    @property
    def min_time(self) -> float:
        """No floor on the time: a response run's length is set by its strain (and cap)."""
        return 0.0

    @property
    def path(self) -> str:
        s = self.source
        return (
            f"response/nu~{fmt(s.nu)}/v~{fmt(s.v_wall)}/f~{fmt(self.force_per_pressure)}"
            f"/seed~{s.seed}"
        )

    @property
    def nu(self) -> float:
        return self.source.nu

    @property
    def v_wall(self) -> float:
        return self.source.v_wall

    @property
    def seed(self) -> int:
        return self.source.seed


@dataclass(frozen=True)
class Plan:
    """Every run of a study."""

    steady: tuple[ShearRun, ...]
    sweeps: tuple[ShearRun, ...]
    ramps: tuple[RampRun, ...]
    responses: tuple[ResponseRun, ...] = ()

    @property
    def shear_runs(self) -> tuple[ShearRun, ...]:
        return self.steady + self.sweeps

    def packings(self) -> list[tuple[float, int]]:
        """(nu, seed) of every packing any run starts from, in order, no repeats."""
        wanted = [(r.nu, r.seed) for r in self.shear_runs] + [
            (r.nu_start, r.seed) for r in self.ramps
        ]
        return list(dict.fromkeys(wanted))

    def find_shear(self, protocol: str, nu: str, v_wall: str, seed: str) -> ShearRun:
        """The run whose path fields (as strings, e.g. from wildcards) match.

        Raises
        ------
        KeyError
            If the config asks for no such run.
        """
        for run in self.shear_runs:
            if (run.protocol, fmt(run.nu), fmt(run.v_wall), run.seed) == (
                protocol,
                nu,
                v_wall,
                int(seed),
            ):
                return run
        raise KeyError(f"no {protocol} run at nu={nu}, v={v_wall}, seed={seed} in the config")

    def find_response(self, nu: str, v_wall: str, force: str, seed: str) -> ResponseRun:
        """The response run whose path fields (as strings) match.

        Raises
        ------
        KeyError
            If the config asks for no such run.
        """
        for run in self.responses:
            fields = (fmt(run.nu), fmt(run.v_wall), fmt(run.force_per_pressure), run.seed)
            if fields == (nu, v_wall, force, int(seed)):
                return run
        raise KeyError(f"no response run at nu={nu}, v={v_wall}, f={force}, seed={seed}")


def plan(cfg: dict) -> Plan:
    """The runs a validated config asks for."""
    seeds = cfg["seeds"]
    st = cfg["steady"]
    steady = tuple(
        ShearRun("steady", nu, st["v_wall"], s, st["strain"], st["max_time"], st["min_time"])
        for nu in st["nu"]
        for s in seeds
    )
    sweeps = tuple(
        run for sw in cfg["sweeps"] for s in sw.get("seeds", seeds) for run in sweep_runs(sw, s)
    )
    r = cfg["ramp"]
    ramps = (
        tuple(RampRun(r["nu_start"], r["nu_end"], r["v_wall"], s) for s in seeds)
        if r["enabled"]
        else ()
    )
    sources = steady if cfg["response"]["source"] == "steady" else sweeps
    return Plan(steady, sweeps, ramps, response_runs(cfg, sources))


def response_runs(cfg: dict, sources) -> tuple[ResponseRun, ...]:
    """The colour-field continuations of ``sources``, one per force amplitude (none unless
    ``response.enabled``)."""
    rs = cfg["response"]
    if not rs["enabled"]:
        return ()
    return tuple(
        ResponseRun(src, f, rs["strain"], rs["max_time"]) for src in sources for f in rs["force"]
    )


def sweep_runs(sweep: dict, seed: int) -> list[ShearRun]:
    """The runs of one sweep (config section ``sweeps[i]``) for one seed, fastest first.

    With ``start: ladder`` the fastest speed starts from the packing at rest and
    every slower one continues from the final state of the next faster one, as a
    rheometer steps its speed down; with ``start: rest`` every run starts from rest.
    """
    runs: list[ShearRun] = []
    for v in sorted(sweep["v_wall"], reverse=True):
        previous = runs[-1] if sweep["start"] == "ladder" and runs else None
        runs.append(
            ShearRun(
                "sweep",
                sweep["nu"],
                v,
                seed,
                sweep["strain"],
                sweep["max_time"],
                sweep["min_time"],
                previous,
            )
        )
    return runs


def packing_path(nu: float, seed: int) -> str:
    """Relative directory of the packing at ``nu`` and ``seed``."""
    return f"prepare/nu~{fmt(nu)}/seed~{seed}"
