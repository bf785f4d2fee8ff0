"""A finished run's ``meta.json``, typed: read once, passed everywhere.

:class:`RunMeta` holds the values the analysis needs with their units, parsed
once from the file the simulation stages wrote last (:mod:`analysis.core.rundir`);
:class:`RunLayout` adds what follows from the analysis settings (the cell grid,
the windows and which of them are transient), computed once per run.  Every
analysis function takes these instead of the raw dict, so a key is parsed in
one place and a misspelt key is an ``AttributeError``, not a silent default.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from types import MappingProxyType
from typing import Mapping

from . import cells, contact_law, meta_schema, rundir
from . import dimension as dimension_
from .settings import AnalysisSettings, resolve

#: Protocols of a shear run (``meta["protocol"]``); a packing (``prepare``) has no dumps to
#: analyse.
SHEAR_PROTOCOLS = ("steady", "sweep", "ramp", "response")


@dataclass(frozen=True)
class PowerRecord:
    """How a run continued to a power target ended (``meta["power"]``).

    Attributes
    ----------
    target : float
        The largest detectable relative drift of U and T_g asked for.
    max_strain : float
        The cap on the run's strain.
    met : bool
        Whether the last check met the target (False: the cap was reached first).
    chunks : int
        Chunks of strain run (checks made).
    """

    target: float
    max_strain: float
    met: bool
    chunks: int

    @classmethod
    def from_dict(cls, power: Mapping) -> "PowerRecord":
        return cls(
            float(power["target"]),
            float(power["max_strain"]),
            bool(power["met"]),
            len(power["chunks"]),
        )


@dataclass(frozen=True)
class ResponseRecord:
    """The colour field of a response run (``meta["response"]``): written by the simulation
    stage through :meth:`to_dict` and read back by :meth:`from_dict`, one schema for both.

    Attributes
    ----------
    force : float
        Force on a tracer of colour +1 along x [m_d d_m/tau^2].
    force_per_pressure : float
        ``force / (P_source d_m)``: the amplitude in units of the state's force scale.
    P_source : float
        Pressure the analysis measured in the source run [m_d/tau^2 in 2D].
    source : str
        The run this one continues.
    heavy_fraction, heavy_mass_ratio : float
        Share of the tracers made heavier, and by how much.
    max_lag_strain, fit_from_strain : float
        Longest lag of the displacement statistics and the start of the fit range [strain].
    stress_every, stress_sample_every : int or None
        Steps between rows of the stress series and between the samples a row averages
        (None: a run without a series).
    """

    force: float
    force_per_pressure: float
    P_source: float
    source: str
    heavy_fraction: float
    heavy_mass_ratio: float
    max_lag_strain: float
    fit_from_strain: float
    stress_every: int | None = None
    stress_sample_every: int | None = None

    @classmethod
    def from_dict(cls, response: Mapping) -> "ResponseRecord":
        """The record of a ``meta.json``'s ``response`` entry (KeyError names a missing key)."""
        series = response.get("stress_every")
        return cls(
            force=float(response["force"]),
            force_per_pressure=float(response["force_per_pressure"]),
            P_source=float(response["P_source"]),
            source=str(response["source"]),
            heavy_fraction=float(response["heavy_fraction"]),
            heavy_mass_ratio=float(response["heavy_mass_ratio"]),
            max_lag_strain=float(response["max_lag_strain"]),
            fit_from_strain=float(response["fit_from_strain"]),
            stress_every=None if series is None else int(series),
            stress_sample_every=(None if series is None else int(response["stress_sample_every"])),
        )

    def to_dict(self) -> dict:
        """The ``response`` entry of ``meta.json`` (the stress-series keys only if set)."""
        out = dataclasses.asdict(self)
        if self.stress_every is None:
            del out["stress_every"], out["stress_sample_every"]
        return out


@dataclass(frozen=True, eq=False)
class RunMeta:
    """The parameters of one finished shear or ramp run (its ``meta.json``).

    Attributes
    ----------
    run_dir : Path
        The run directory the file was read from.
    protocol : str
        ``steady``, ``sweep``, ``ramp`` or ``response`` (a run continued with the colour
        field of the Einstein relation).
    geometry : str
        ``walls`` or ``lees_edwards`` (:data:`analysis.core.cells.WALLS`, ``LEES_EDWARDS``).
    nu : float
        Volume fraction of the prepared packing.
    seed : int
        Seed of the packing.
    n_flow : int
        Number of flow disks.
    contact : ContactLaw
        The elastic part of the contact law (``contact_law``: linear springs with ``k_n``
        [m_d/tau^2], or Hertz with ``E_eff``; :mod:`analysis.core.contact_law`).
    dt : float
        Time step [tau].
    L_x : float
        Periodic length along x [d_m].
    dimension : int
        2 (disks; a ``meta.json`` without the key) or 3 (spheres, :mod:`analysis.core.dimension`).
    L_z : float
        Periodic depth along z of a 3D run [d_m]; NaN in 2D.
    H, H_end : float
        Gap at the start and at the end of the run [d_m] (the box height ``L_y`` in the
        Lees-Edwards geometry).
    d_wall : float
        Wall-disk diameter [d_m]; NaN in the Lees-Edwards geometry (no walls).
    v_wall, vy_wall : float
        Top-wall (Lees-Edwards: image) velocity along x and y [d_m/tau].
    v_star : float
        ``v_wall`` over the law's speed unit (``d_m sqrt(k_n/m_d)`` for linear springs);
        NaN if the run does not record it.
    sample_every : int
        Steps between frames of the dumps.
    n_frames : int
        Frames in each dump (step 0 included).
    strain : float
        Shear strain the run covered.
    start : str
        ``rest`` (from the packing) or ``ladder`` (from a faster run's final state).
    strain_before : float
        Shear the packing had seen before this run.
    atoms_file, contacts_file : str
        Dump names inside ``run_dir``.
    response : ResponseRecord or None
        The colour field of a response run; None for any other run.
    raw : Mapping
        The whole file, read-only (provenance: LAMMPS version, variables, ...).
    power : PowerRecord or None
        The power target of a run continued in chunks of strain until it met it; None for a
        run of one chunk.
    stress_file : str or None
        The stress series inside ``run_dir`` (a response run, :mod:`analysis.stats.green_kubo`);
        None for a run without one.
    """

    run_dir: Path
    protocol: str
    geometry: str
    nu: float
    seed: int
    n_flow: int
    contact: contact_law.ContactLaw
    dt: float
    L_x: float
    H: float
    H_end: float
    d_wall: float
    v_wall: float
    vy_wall: float
    v_star: float
    sample_every: int
    n_frames: int
    strain: float
    start: str
    strain_before: float
    atoms_file: str
    contacts_file: str
    response: ResponseRecord | None = field(repr=False)
    raw: Mapping = field(repr=False)
    dimension: int = 2
    L_z: float = math.nan
    power: PowerRecord | None = None
    stress_file: str | None = None

    @classmethod
    def read(cls, run_dir: str | Path) -> "RunMeta":
        """Read ``run_dir/meta.json`` (:func:`analysis.core.rundir.read_meta`).

        Raises
        ------
        analysis.core.rundir.IncompleteRun
            If the run has no ``meta.json``.
        ValueError
            If it is not a shear or ramp run, or a key the analysis needs is missing
            (naming the file and the key).
        """
        return cls.from_dict(rundir.read_meta(run_dir), run_dir)

    @classmethod
    def from_dict(cls, meta: Mapping, run_dir: str | Path) -> "RunMeta":
        """A :class:`RunMeta` from a ``meta.json`` already parsed (see :meth:`read`)."""
        where = Path(run_dir) / rundir.META
        try:
            protocol = str(meta["protocol"])
            if protocol not in SHEAR_PROTOCOLS:
                raise ValueError(
                    f"{where}: protocol {protocol!r} is not a shear run {SHEAR_PROTOCOLS}"
                )
            geometry = str(meta_schema.default("geometry", meta))
            walls = geometry != cells.LEES_EDWARDS
            dim = dimension_.check(meta_schema.default("dimension", meta))
            return cls(
                run_dir=Path(run_dir),
                protocol=protocol,
                geometry=geometry,
                nu=float(meta["nu"]),
                seed=int(meta["seed"]),
                n_flow=int(meta["n_flow"]),
                contact=contact_law.from_meta(meta),
                dt=float(meta["dt"]),
                L_x=float(meta["L_x"]),
                H=float(meta["H"]),
                H_end=float(meta_schema.default("H_end", meta)),
                d_wall=float(meta["d_wall"]) if walls else math.nan,
                v_wall=float(meta["v_wall"]),
                vy_wall=float(meta_schema.default("vy_wall", meta)),
                v_star=float(meta_schema.default("v_star", meta)),
                sample_every=int(meta["sample_every"]),
                n_frames=int(meta["n_frames"]),
                strain=float(meta["strain"]),
                start=str(meta_schema.default("start", meta)),
                strain_before=float(meta_schema.default("strain_before", meta)),
                atoms_file=str(meta["files"]["atoms"]),
                contacts_file=str(meta["files"]["contacts"]),
                response=(
                    ResponseRecord.from_dict(meta["response"]) if "response" in meta else None
                ),
                raw=MappingProxyType(dict(meta)),
                dimension=dim,
                L_z=float(meta["L_z"]) if dim == 3 else math.nan,
                power=PowerRecord.from_dict(meta["power"]) if meta.get("power") else None,
                stress_file=meta["files"].get("stress"),
            )
        except KeyError as err:
            raise ValueError(f"{where}: no key {err.args[0]!r}") from None

    def replace(self, **changes) -> "RunMeta":
        """A copy with some values changed (e.g. a run directory moved)."""
        return dataclasses.replace(self, **changes)

    @property
    def is_lees_edwards(self) -> bool:
        """Bulk shear in a periodic box rather than between walls."""
        return self.geometry == cells.LEES_EDWARDS

    @property
    def H_min(self) -> float:
        """Smallest gap of the run [d_m] (a ramp closes it): sets the number of strips."""
        return min(self.H, self.H_end)

    @property
    def cross_section(self) -> float:
        """Length (2D) or area (3D) of a plane of constant y: ``L_x`` or ``L_x L_z`` [d_m^(D-1)];
        a cell's measure is it times the cell's height."""
        return self.L_x if self.dimension == 2 else self.L_x * self.L_z

    @property
    def atoms_path(self) -> Path:
        """The per-atom dump."""
        return self.run_dir / self.atoms_file

    @property
    def contacts_path(self) -> Path:
        """The per-contact dump."""
        return self.run_dir / self.contacts_file

    def layout(self, settings: AnalysisSettings | dict | None = None) -> "RunLayout":
        """Cells and windows of this run under ``settings`` (:class:`RunLayout`)."""
        return RunLayout(self, resolve(settings))


@dataclass(frozen=True, eq=False)
class RunLayout:
    """How a run is cut into cells and windows: a :class:`RunMeta` under the analysis settings.

    Windows hold ``window_frames`` consecutive frames counted from the first frame of
    the run (an incomplete trailing window is dropped).  The transient is the first
    ``transient_fraction`` of the frames of a steady or sweep run; a window with any
    frame in it is transient.  A ramp has no transient.
    """

    meta: RunMeta
    settings: AnalysisSettings

    @cached_property
    def grid(self) -> cells.CellGrid:
        """The run's cells: strips from the smallest gap of the run, ``x_bins`` along x."""
        cfg = self.settings
        return cells.CellGrid(
            cells.n_strips(self.meta.H_min, cfg.cell_width), cfg.x_bins, self.meta.L_x
        )

    @cached_property
    def beta(self) -> float:
        """The rotational weight of ``T_k`` (``I = beta m r^2``): the settings' ``beta`` for
        disks; for spheres :data:`analysis.core.dimension.INERTIA_SPHERE`.

        Raises
        ------
        ValueError
            For a 3D run with a ``beta`` other than the default (the disk's 1/2): the
            setting is a 2D one, and a sphere's weight is fixed by its inertia.
        """
        beta = self.settings.beta
        if self.meta.dimension == 2:
            return beta
        if beta != AnalysisSettings.beta:
            raise ValueError(
                f"{self.meta.run_dir}: analysis.beta = {beta} is a 2D setting (disks); a 3D "
                f"run's T_k uses the sphere's I = {dimension_.INERTIA_SPHERE} m r^2"
            )
        return dimension_.INERTIA_SPHERE

    @cached_property
    def windows(self) -> list[range]:
        """Every complete window of frames, from the first frame of the run."""
        return cells.windows(self.meta.n_frames, 0, self.settings.window_frames)

    @cached_property
    def n_transient(self) -> int:
        """Leading windows that hold a frame of the transient (0 for a ramp).

        Raises
        ------
        ValueError
            If no complete window is left after the transient.
        """
        cfg, n_frames = self.settings, self.meta.n_frames
        if self.meta.protocol == "ramp":
            return 0
        skip = cells.n_transient(n_frames, cfg.transient_fraction)
        n_skip = -(-skip // cfg.window_frames)
        if n_frames // cfg.window_frames <= n_skip:
            raise ValueError(
                f"{self.meta.run_dir}: {n_frames} frames with {skip} discarded leave no "
                f"complete window of {cfg.window_frames} frames; lower "
                "analysis.window_frames or transient_fraction"
            )
        return n_skip

    @property
    def analysed(self) -> list[range]:
        """The windows analysed: the transient ones dropped."""
        return self.windows[self.n_transient :]
