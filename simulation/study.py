"""The run plan of a study: which packings, shear runs and ramps a config asks for.

Kept free of Snakemake so it can be tested and used from notebooks; the rules in
``workflow/rules`` only turn these lists into paths.  Paths name their
parameters, e.g. ``steady/nu~0.86/v~1/seed~1``.

**Geometry per protocol.**  The study's ``geometry`` is the default of every run; a steady
block, a sweep or the ramp may set its own (``geometry`` in its config section), so one study
holds walls and Lees-Edwards runs side by side.  A run in a geometry other than the study's
has it in its directory, ``<protocol>-<geometry>`` (e.g. ``sweep-lees_edwards/nu~0.86/...``,
its packing ``prepare-lees_edwards/...``); a run in the study's geometry keeps the plain
directory (and ``geometry`` None here), so a study that sets no per-protocol geometry has the
paths and run digests it always had.
"""

from __future__ import annotations

from dataclasses import dataclass

#: Aggregate tables (basename under results/<study>/tables/).
TABLES = (
    "steady_runs",
    "steady_timeseries",
    "heat_profiles",
    "sweep_runs",
    "sweep",
    "sweep_fits",
    "ramp_profiles",
    "ramp_timeseries",
    "energy_distributions",
    "energy_moments",
    "velocity_distributions",
    "scaled_energy_distributions",
    "force_distributions",
    "distribution_shapes",
    "response_runs",
    "effective_temperatures",
    "einstein_linear",
    "green_kubo",
    "green_kubo_states",
    "density_fluctuations",
    "temperature_comparison",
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
    #: The run's geometry where it is not the study's (module docstring), else None.
    geometry: str | None = None
    #: Power target (largest detectable drift of U and T_g, relative) and the strain cap of
    #: a run continued in chunks of ``strain`` until it meets it; None: one chunk.
    power: float | None = None
    max_strain: float | None = None

    @property
    def directory(self) -> str:
        """The protocol's directory: ``steady``, ``sweep`` or, in the other geometry,
        ``<protocol>-<geometry>``."""
        return geometry_directory(self.protocol, self.geometry)

    @property
    def path(self) -> str:
        return f"{self.directory}/nu~{fmt(self.nu)}/v~{fmt(self.v_wall)}/seed~{self.seed}"

    @property
    def start(self) -> str:
        """``rest`` (from the packing) or ``ladder`` (from the previous run's final state)."""
        return "rest" if self.previous is None else "ladder"

    @property
    def start_path(self) -> str:
        """Relative directory of the start state: the packing or the previous run."""
        if self.previous is None:
            return packing_path(self.nu, self.seed, self.geometry)
        return self.previous.path


@dataclass(frozen=True)
class RampRun:
    """The shear-while-compressing run from ``nu_start`` to ``nu_end``."""

    nu_start: float
    nu_end: float
    v_wall: float
    seed: int
    geometry: str | None = None

    @property
    def path(self) -> str:
        return (
            f"{geometry_directory('ramp', self.geometry)}/nu~{fmt(self.nu_start)}-"
            f"{fmt(self.nu_end)}/v~{fmt(self.v_wall)}/seed~{self.seed}"
        )

    @property
    def start_path(self) -> str:
        """Relative directory of the packing the ramp starts from."""
        return packing_path(self.nu_start, self.seed, self.geometry)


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
            f"{geometry_directory('response', s.geometry)}/nu~{fmt(s.nu)}/v~{fmt(s.v_wall)}"
            f"/f~{fmt(self.force_per_pressure)}/seed~{s.seed}"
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

    def packings(self) -> list[tuple[float, int, str | None]]:
        """(nu, seed, geometry) of every packing any run starts from, in order, no repeats
        (geometry None: the study's)."""
        wanted = [(r.nu, r.seed, r.geometry) for r in self.shear_runs] + [
            (r.nu_start, r.seed, r.geometry) for r in self.ramps
        ]
        return list(dict.fromkeys(wanted))

    def find_shear(self, directory: str, nu: str, v_wall: str, seed: str) -> ShearRun:
        """The run whose path fields (as strings, e.g. from wildcards) match; ``directory``
        is the protocol's (``sweep``, ``sweep-lees_edwards``, ...).

        Raises
        ------
        KeyError
            If the config asks for no such run.
        """
        for run in self.shear_runs:
            if (run.directory, fmt(run.nu), fmt(run.v_wall), run.seed) == (
                directory,
                nu,
                v_wall,
                int(seed),
            ):
                return run
        raise KeyError(f"no {directory} run at nu={nu}, v={v_wall}, seed={seed} in the config")

    def find_response(
        self, nu: str, v_wall: str, force: str, seed: str, directory: str = "response"
    ) -> ResponseRun:
        """The response run whose path fields (as strings) match.

        Raises
        ------
        KeyError
            If the config asks for no such run.
        """
        for run in self.responses:
            fields = (fmt(run.nu), fmt(run.v_wall), fmt(run.force_per_pressure), run.seed)
            here = geometry_directory("response", run.source.geometry)
            if fields == (nu, v_wall, force, int(seed)) and here == directory:
                return run
        raise KeyError(
            f"no {directory} run at nu={nu}, v={v_wall}, f={force}, seed={seed} in the config"
        )

    def find_ramp(self, directory: str, v_wall: str, seed: str) -> RampRun:
        """The ramp in ``directory`` (``ramp`` or ``ramp-<geometry>``) at the speed of the
        path's ``v~`` part (``v_wall``, as :func:`fmt` writes it) for ``seed``."""
        for run in self.ramps:
            here = geometry_directory("ramp", run.geometry) == directory
            if here and fmt(run.v_wall) == v_wall and run.seed == int(seed):
                return run
        raise KeyError(f"no {directory} run at v={v_wall} for seed={seed} in the config")


def ramp_speeds(cfg: dict) -> tuple[float, ...]:
    """The ramp's shear speeds [d_m/tau] (``ramp.v_wall``, one number or a list), the first
    being the one its profiles and figures take."""
    v = cfg["ramp"]["v_wall"]
    return tuple(float(s) for s in v) if isinstance(v, (list, tuple)) else (float(v),)


def ramp_time(cfg: dict, v_wall: float) -> float:
    """Duration [tau] of the ramp at ``v_wall``: ``ramp.time`` at the first speed, longer in
    proportion at a slower one, so that every ramp shears the same strain per unit of nu
    (the compression stays slow against the shear at every speed)."""
    return float(cfg["ramp"]["time"]) * ramp_speeds(cfg)[0] / float(v_wall)


def own_geometry(cfg: dict, section: dict) -> str | None:
    """The geometry a config section (steady, a sweep, the ramp) sets, None where it is the
    study's (unset, or set to the study's own)."""
    geometry = section.get("geometry")
    return None if geometry in (None, cfg["geometry"]) else geometry


def geometry_directory(protocol: str, geometry: str | None) -> str:
    """The directory of a protocol's runs: ``protocol``, or ``protocol-geometry`` for a
    geometry other than the study's (``geometry`` None: the study's)."""
    return protocol if geometry is None else f"{protocol}-{geometry}"


def directory_geometry(directory: str) -> str | None:
    """The geometry a protocol's directory names (:func:`geometry_directory`), None for the
    study's own."""
    _, _, geometry = directory.partition("-")
    return geometry or None


def run_config(cfg: dict, geometry: str | None) -> dict:
    """The config a run in ``geometry`` (None: the study's) is made with: the study's, with
    ``geometry`` replaced (templates, packing and meta follow from it)."""
    return cfg if geometry is None else {**cfg, "geometry": geometry}


def geometries(cfg: dict) -> set[str]:
    """Every geometry the study's runs use."""
    sections = [cfg["steady"], *cfg["sweeps"], cfg["ramp"]]
    return {cfg["geometry"]} | {g for s in sections if (g := own_geometry(cfg, s)) is not None}


def plan(cfg: dict) -> Plan:
    """The runs a validated config asks for."""
    seeds = cfg["seeds"]
    st = cfg["steady"]
    steady = tuple(
        ShearRun(
            "steady",
            nu,
            st["v_wall"],
            s,
            st["strain"],
            st["max_time"],
            st["min_time"],
            geometry=own_geometry(cfg, st),
            power=st.get("power"),
            max_strain=st.get("max_strain"),
        )
        for nu in st["nu"]
        for s in seeds
    )
    sweeps = tuple(
        run
        for sw in cfg["sweeps"]
        for s in sw.get("seeds", seeds)
        for run in sweep_runs(sw, s, own_geometry(cfg, sw))
    )
    r = cfg["ramp"]
    ramps = (
        tuple(
            RampRun(r["nu_start"], r["nu_end"], v, s, own_geometry(cfg, r))
            for v in ramp_speeds(cfg)
            for s in seeds
        )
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


def sweep_runs(sweep: dict, seed: int, geometry: str | None = None) -> list[ShearRun]:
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
                geometry,
                sweep.get("power"),
                sweep.get("max_strain"),
            )
        )
    return runs


def packing_path(nu: float, seed: int, geometry: str | None = None) -> str:
    """Relative directory of the packing at ``nu`` and ``seed`` (in ``geometry``, None: the
    study's)."""
    return f"{geometry_directory('prepare', geometry)}/nu~{fmt(nu)}/seed~{seed}"
