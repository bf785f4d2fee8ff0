"""The simulation stages: prepare a packing, shear it, shear it while compressing (ramp).

Each stage turns a validated config into LAMMPS variables with
:mod:`simulation.params`, runs a template with :mod:`simulation.lammps_runner`
in its run directory and writes ``meta.json`` last (atomically), so a run
directory with a ``meta.json`` is complete and one without it is not
(:mod:`analysis.core.rundir`).

A shear run starts from a *start state*: a prepared packing at rest, or the
final state of another shear run at the same nu and seed (a rung of a
continuation ladder, where each slower speed continues from the next faster
one).  ``meta.json`` holds every parameter a later stage or the analysis
needs; the analysis reads k_n, geometry and sampling from it, never from its
own defaults.

A shear run is put together from small parts: :func:`shear_variables` (what
LAMMPS is given), :func:`run_key` (what the run is, for resuming),
:func:`start_or_resume` (a fresh start or the newest usable checkpoint),
:func:`execute` (LAMMPS, then the dump merge) and :func:`shear_meta`.
"""

from __future__ import annotations

import hashlib
import math
from dataclasses import dataclass, field
from pathlib import Path

from analysis.core import meta_schema, rundir, tables
from analysis.core.cells import LEES_EDWARDS, WALLS
from analysis.core.rundir import (
    ATOMS_DUMP,
    CONTACTS_DUMP,
    FINAL_RESTART,
    LOG,
    STRESS_SERIES,
    read_meta,
)
from analysis.core.runmeta import ResponseRecord

from . import checkpoints, params, study
from .config import contact_model, template_dir, template_name
from .lammps_runner import included_templates, read_summary, run_lammps, template_variables

SUMMARY = "summary.txt"


def _sha256(path: str | Path) -> str:
    digest = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def _contact_vars(contact, skin: float) -> dict:
    """LAMMPS variables of the contact law (:meth:`ContactModel.lammps_variables`) and skin."""
    return {**contact.lammps_variables(), "skin": float(skin)}


def _lammps_kwargs(cfg: dict, parallel: bool) -> dict:
    lm = cfg["lammps"]
    return {
        "executable": lm["executable"],
        "launcher": lm["launcher"],
        "ranks": lm["ranks"] if parallel else 1,
        "log_file": LOG,
        "progress_interval": lm["progress_interval"],
    }


# --------------------------------------------------------------------------
# prepare
# --------------------------------------------------------------------------
def _template_dir_variable(cfg: dict, template: str) -> dict:
    """``template_dir`` for a template that declares it (for its includes), else nothing.

    Passed like every declared variable; :func:`run_lammps` points it at the staged copies.
    """
    if "template_dir" in template_variables(template_dir(cfg) / template):
        return {"template_dir": str(template_dir(cfg))}
    return {}


def prepare_variables(
    cfg: dict, nu: float, seed: int
) -> tuple[dict, params.ContactModel | params.HertzContact, params.Packing]:
    """LAMMPS variables of ``in.prepare.lmp`` for one packing."""
    system = cfg["system"]
    contact = contact_model(cfg)
    pk = params.packing(system, nu, cfg["dimension"])
    d_small, d_large = params.bidisperse_diameters(system["bidisperse_ratio"])
    relax_steps = int(round(cfg["prepare"]["relax_time"] / contact.dt))
    variables = {
        "dimension": pk.dimension,
        "n_flow": pk.n_flow,
        "L_x": pk.L_x,
        "n_wall": pk.n_wall,
        "size_dist": system["size_distribution"],
        "poly": float(system["polydispersity"]),
        "d_small": d_small,
        "d_large": d_large,
        "density": params.particle_density(pk.dimension),
        "lattice_a": pk.lattice_a,
        "n_col": pk.n_col,
        "n_row": pk.n_row,
        "n_lay": pk.n_lay,
        "L_z": pk.L_z,
        "seed": int(seed),
        "T_init": float(system["initial_temperature"]),
        **_contact_vars(contact, cfg["contact"]["skin"]),
        "nu": float(nu),
        "v_compress": float(cfg["prepare"]["compression_speed"]),
        "relax_steps": relax_steps,
        "drag": float(cfg["prepare"]["quench_drag"]),
        "thermo_every": max(1, relax_steps // 10),
        "restart_file": rundir.PACKING_RESTART,
        "snapshot_file": rundir.PACKING_SNAPSHOT,
        "summary_file": SUMMARY,
    }
    if cfg["geometry"] == LEES_EDWARDS:
        del variables["n_wall"]  # a periodic box: no wall rows
    variables.update(_template_dir_variable(cfg, template_name(cfg, "prepare")))
    return variables, contact, pk


def prepare(cfg: dict, nu: float, seed: int, run_dir: str | Path) -> dict:
    """Build and compress one packing; returns its meta dict.

    Parameters
    ----------
    cfg : dict
        Validated config.
    nu : float
        Target volume fraction, in (0, 0.92).
    seed : int
        Random seed for diameters and initial velocities.
    run_dir : path
        Output directory (created).
    """
    variables, contact, pk = prepare_variables(cfg, nu, seed)
    (Path(run_dir) / rundir.META).unlink(missing_ok=True)  # incomplete until it ends
    version = run_lammps(
        template_dir(cfg) / template_name(cfg, "prepare"),
        variables,
        run_dir,
        **_lammps_kwargs(cfg, parallel=False),
    )
    summary = read_summary(Path(run_dir) / SUMMARY)
    if summary["n_flow_final"] != pk.n_flow:
        raise RuntimeError(
            f"{run_dir}: {summary['n_flow_final']} flow disks after prepare, expected {pk.n_flow}"
        )
    meta = {
        "protocol": "prepare",
        **contact.meta(),
        "n_flow": pk.n_flow,
        **_geometry_meta(cfg, pk, summary),
        "dimension": pk.dimension,
        "L_x": pk.L_x,
        "L_z": pk.L_z,
        "H": summary["H"],
        "nu": summary["nu"],
        "nu_target": float(nu),
        "A_flow": summary["A_flow"],
        "y_bottom": summary["y_bottom"],
        "y_top": summary["y_top"],
        "size_distribution": cfg["system"]["size_distribution"],
        "polydispersity": cfg["system"]["polydispersity"],
        "seed": int(seed),
        "lammps_version": version,
        "n_compress_steps": summary["n_compress_steps"],
        "relax_steps": variables["relax_steps"],
        "files": {
            "restart": rundir.PACKING_RESTART,
            "snapshot": rundir.PACKING_SNAPSHOT,
            "log": LOG,
        },
        "lammps_variables": variables,
    }
    return rundir.write_meta(run_dir, meta)


def _geometry_meta(cfg: dict, pk: params.Packing, summary: dict) -> dict:
    """The geometry of a packing: its wall rows, or (Lees-Edwards) none and the box height."""
    if cfg["geometry"] == LEES_EDWARDS:
        # no walls: the analysis takes the box height L_y as the gap H (also in meta "H")
        return {"geometry": LEES_EDWARDS, "n_wall": 0, "d_wall": 0.0, "L_y": summary["L_y"]}
    return {"geometry": WALLS, "n_wall": pk.n_wall, "d_wall": summary["d_wall"]}


# --------------------------------------------------------------------------
# shear and ramp
# --------------------------------------------------------------------------
@dataclass(frozen=True)
class ShearSpec:
    """What a shear-like run does, whatever its protocol.

    Attributes
    ----------
    protocol : str
        Label stored in meta.json (``steady``, ``sweep``, ``ramp``).
    v_wall : float
        Top-wall speed along x [d_m/tau].
    strain : float
        Requested strain ``v t / H``.
    max_time, min_time : float
        Cap and floor on the simulated time [tau].
    nu_end : float
        Volume fraction reached at the end by moving the top wall down (ramp); 0 = fixed gap.
    template : str
        Template file name in the config's template directory.
    variables : dict
        LAMMPS variables of the protocol beyond the shear's (the colour field's).
    meta : dict
        Entries of the run's meta.json beyond the shear's (the colour field's).
    power : float or None
        Power target: the largest ``detectable_drift`` (relative drift of U or T_g found with
        80 % probability) at which the run stops; None = one chunk of ``strain``.
    max_strain : float or None
        Cap on the strain of a run with a power target.
    """

    protocol: str
    v_wall: float
    strain: float
    max_time: float
    min_time: float = 0.0
    nu_end: float = 0.0
    template: str = "in.shear.lmp"
    variables: dict = field(default_factory=dict)
    meta: dict = field(default_factory=dict)
    power: float | None = None
    max_strain: float | None = None


def start_restart(start_meta: dict, start_dir: str | Path) -> Path:
    """The restart a run starts from: a packing's, or the final state of a shear run."""
    files = start_meta["files"]
    name = files["restart"] if start_meta["protocol"] == "prepare" else files.get("final_restart")
    if not name:
        raise ValueError(
            f"{start_dir}: a {start_meta['protocol']} run with no final restart "
            "cannot start another run"
        )
    return (Path(start_dir) / name).resolve()


def shear_variables(
    cfg: dict, spec: ShearSpec, start_meta: dict, start_file: Path
) -> tuple[dict, params.RunLength, params.ContactModel | params.HertzContact]:
    """LAMMPS variables of a shear or ramp run, its length and the contact model.

    The dump names and ``resume_file`` are left to :func:`start_or_resume`.
    """
    contact = contact_model(cfg)
    out = cfg["output"]
    length = params.run_length(
        contact,
        spec.v_wall,
        start_meta["H"],
        spec.strain,
        spec.max_time,
        out["frames"],
        out["min_sample_tc"],
        spec.min_time,
    )
    checkpoint_every = 0
    if out["checkpoints"] > 0:
        checkpoint_every = length.sample_every * max(1, length.n_frames // out["checkpoints"])
    vy_wall = 0.0
    if spec.nu_end:
        vy_wall = params.ramp_wall_speed(
            start_meta["A_flow"],
            start_meta["L_x"] * start_meta.get("L_z", 1.0),  # the wall area in 3D
            start_meta["H"],
            spec.nu_end,
            length.n_steps * contact.dt,
        )
    variables = {
        "restart_file": str(start_file),
        "dimension": _dimension(start_meta),
        **_contact_vars(contact, cfg["contact"]["skin"]),
        "v_wall": float(spec.v_wall),
        "vy_wall": vy_wall,
        "n_steps": length.n_steps,
        "sample_every": length.sample_every,
        "thermo_every": length.sample_every,
        "checkpoint_every": checkpoint_every,
        "checkpoint_file": checkpoints.checkpoint_pattern(),
        "final_restart": FINAL_RESTART,
        "summary_file": SUMMARY,
    }
    if start_meta.get("geometry") == LEES_EDWARDS:
        # the affine profile the start state already carries (none at rest)
        variables["v_start"] = 0.0 if start_meta["protocol"] == "prepare" else start_meta["v_wall"]
    declared = template_variables(template_dir(cfg) / spec.template)
    if "colour_field" in declared:  # the Lees-Edwards shear: no colour field unless asked for
        variables["colour_field"] = 0
    variables.update(_template_dir_variable(cfg, spec.template))
    variables.update(spec.variables)
    if writes_stress_series(variables) and checkpoint_every > 0:
        # a resumed fix ave/time writes its first row a whole row after the checkpoint, so a
        # checkpoint between two rows would leave a gap in the merged series
        step = math.lcm(length.sample_every, int(variables["stress_every"]))
        variables["checkpoint_every"] = step * max(1, round(checkpoint_every / step))
    return variables, length, contact


def run_key(template_path: Path, variables: dict, start_file: Path) -> dict:
    """What a run is: its variables, its template texts and its start state.

    A checkpoint written under another key (a run whose config, template or
    start state changed after a crash) is never continued.
    """
    sources = [template_path, *included_templates(template_path)]
    return {
        "variables": variables,
        "start_sha256": _sha256(start_file),
        "templates_sha256": [_sha256(p) for p in sources],
    }


def start_or_resume(
    run_dir: Path, sample_every: int, key: dict, stress_series: bool = False
) -> tuple[list[dict], dict]:
    """Resume a killed run from its newest usable checkpoint, else prepare a fresh start.

    ``stress_series``: the run writes the stress series (its segments are named too).

    Returns
    -------
    segments : list of dict
        The dump segments so far, the new one last (recorded in the run directory).
    variables : dict
        ``resume_file``, ``atoms_dump``, ``contacts_dump`` (and ``stress_file``) for LAMMPS.
    """
    resume = checkpoints.choose_resume(run_dir, sample_every, key)
    if resume is None:
        checkpoints.clean(run_dir)
        checkpoints.write_run_key(run_dir, key)
        segments = [{"index": 0, "start": 0}]
    else:
        segments = checkpoints.kept_segments(run_dir)
        segments.append({"index": segments[-1]["index"] + 1, "start": resume[0]})
    checkpoints.write_segments(run_dir, segments)
    index = segments[-1]["index"]
    # log.lammps is the latest attempt's; a killed attempt's log is kept beside it
    if index > 0 and (run_dir / LOG).exists():
        (run_dir / LOG).replace(run_dir / f"log.part{index - 1}.lammps")
    return segments, {
        "resume_file": resume[1].name if resume else "none",
        **segment_variables(index, stress_series),
    }


def segment_variables(index: int, stress_series: bool) -> dict:
    """The output names of segment ``index`` of a run: its two dumps, and its stress series
    if it writes one (a run without passes no such name, so its variables stay as they were
    before the series existed)."""
    names = {
        "atoms_dump": checkpoints.segment_name("atoms", index),
        "contacts_dump": checkpoints.segment_name("contacts", index),
    }
    if stress_series:
        names["stress_file"] = checkpoints.series_segment_name(index)
    return names


def writes_stress_series(variables: dict) -> bool:
    """Whether a run with these LAMMPS variables writes the stress series."""
    return int(variables.get("stress_every", 0)) > 0


def execute(
    cfg: dict, template_path: Path, variables: dict, run_dir: Path, keep: bool = False
) -> tuple[str, dict]:
    """Run LAMMPS, merge the dump segments into the final dumps; (version, summary).

    ``keep`` leaves the segments and checkpoints for another chunk of the same run (the
    caller cleans up at the end); otherwise they are removed.
    """
    version = run_lammps(template_path, variables, run_dir, **_lammps_kwargs(cfg, parallel=True))
    summary = read_summary(run_dir / SUMMARY)
    for kind, name in (("atoms", ATOMS_DUMP), ("contacts", CONTACTS_DUMP)):
        checkpoints.merge(run_dir, kind, name, keep=keep)
    if writes_stress_series(variables):
        checkpoints.merge_series(run_dir, STRESS_SERIES, keep=keep)
    if not keep:
        checkpoints.clean(run_dir)
    return version, summary


#: Fields a shear run copies from its start state (packing or previous run).
_INHERITED = (
    "n_flow",
    "n_wall",
    "d_wall",
    "L_x",
    "A_flow",
    "seed",
    "size_distribution",
    "polydispersity",
    "H",
    "nu",
)


def shear_meta(
    cfg: dict,
    spec: ShearSpec,
    start_meta: dict,
    start_dir: Path,
    contact: params.ContactModel | params.HertzContact,
    length: params.RunLength,
    variables: dict,
    segments: list[dict],
    version: str,
    summary: dict,
) -> dict:
    """The ``meta.json`` of a finished shear or ramp run."""
    from_rest = start_meta["protocol"] == "prepare"
    return {
        "protocol": spec.protocol,
        **contact.meta(),
        **{k: start_meta[k] for k in _INHERITED},
        "dimension": _dimension(start_meta),
        "L_z": float(meta_schema.default("L_z", start_meta)),
        "nu_end": summary["nu_final"],
        "H_end": summary["H_final"],
        "vy_wall": variables["vy_wall"],
        "v_wall": float(spec.v_wall),
        **_shear_geometry_meta(start_meta, spec),
        "v_star": float(spec.v_wall) / contact.v_star_unit,
        "n_steps": length.n_steps,
        "sample_every": length.sample_every,
        "n_frames": length.n_frames + 1,
        "strain": length.strain,
        "time": length.n_steps * contact.dt,
        "capped_by_time": length.capped,
        "strain_requested": float(spec.strain),
        "max_time": float(spec.max_time),
        "min_time": float(spec.min_time),
        # the ladder: where this run started and how much shear the packing had seen before
        "start": "rest" if from_rest else "ladder",
        "predecessor": None if from_rest else str(start_dir),
        "strain_before": 0.0
        if from_rest
        else float(meta_schema.default("strain_before", start_meta)) + float(start_meta["strain"]),
        "packing": str(start_dir) if from_rest else start_meta["packing"],
        "checkpoint_every": variables["checkpoint_every"],
        "resumed_at_steps": [s["start"] for s in segments[1:]],
        "ranks": cfg["lammps"]["ranks"],
        "lammps_version": version,
        "files": {
            "atoms": ATOMS_DUMP,
            "contacts": CONTACTS_DUMP,
            "log": LOG,
            "final_restart": FINAL_RESTART,
            **({"stress": STRESS_SERIES} if writes_stress_series(variables) else {}),
        },
        "lammps_variables": variables,
    }


def _dimension(start_meta: dict) -> int:
    """The dimension of a run's start state (packings made before 3D existed are 2D)."""
    return int(meta_schema.default("dimension", start_meta))


def _shear_geometry_meta(start_meta: dict, spec: ShearSpec) -> dict:
    """Geometry of a shear run; Lees-Edwards: gamma_dot and L_y, with v_wall = gamma_dot L_y."""
    geometry = meta_schema.default("geometry", start_meta)
    if geometry != LEES_EDWARDS:
        return {"geometry": geometry}
    L_y = float(start_meta["L_y"])
    return {
        "geometry": geometry,
        "L_y": L_y,
        "gamma_dot": params.shear_rate(float(spec.v_wall), L_y),
    }


def run_shear_spec(cfg: dict, spec: ShearSpec, start_dir: str | Path, run_dir: str | Path) -> dict:
    """Run ``spec`` from the start state in ``start_dir``; returns the run's meta dict.

    With a power target (``spec.power``) the run is sheared in chunks of the requested
    strain, each continuing from the previous chunk's final state, until the stationarity
    test on everything run so far detects a drift of at most ``spec.power`` in U and T_g
    (``detectable_drift``) or the next chunk would pass ``spec.max_strain``
    (:func:`power_check`).
    """
    run_dir, start_dir = Path(run_dir), Path(start_dir)
    run_dir.mkdir(parents=True, exist_ok=True)
    (run_dir / rundir.META).unlink(
        missing_ok=True
    )  # a rerun's directory is incomplete until it ends
    start_meta = read_meta(start_dir)
    start_file = start_restart(start_meta, start_dir)
    variables, length, contact = shear_variables(cfg, spec, start_meta, start_file)
    template_path = template_dir(cfg) / spec.template
    key = run_key(template_path, variables, start_file)
    if spec.power is not None:
        key["power"] = {"target": spec.power, "max_strain": spec.max_strain}
    segments, dump_vars = start_or_resume(
        run_dir, length.sample_every, key, writes_stress_series(variables)
    )
    variables.update(dump_vars)
    # a killed later chunk resumes with that chunk's last step, not the first chunk's
    target = checkpoints.read_target_steps(run_dir) if len(segments) > 1 else None
    variables["n_steps"], chunks = target or (length.n_steps, [])
    while True:
        checkpoints.write_target_steps(run_dir, variables["n_steps"], chunks)
        version, summary = execute(cfg, template_path, variables, run_dir, keep=True)
        if spec.power is None:
            break
        run_length = length.scaled(variables["n_steps"] // length.n_steps)
        meta = shear_meta(
            cfg,
            spec,
            start_meta,
            start_dir,
            contact,
            run_length,
            variables,
            segments,
            version,
            summary,
        )
        check = power_check(meta, run_dir, cfg["analysis"])
        chunks.append(check)
        # the cap counts requested strain: a chunk's steps round its strain up a little
        done = variables["n_steps"] // length.n_steps
        if check["detectable_drift"] <= spec.power or (done + 1) * spec.strain > spec.max_strain * (
            1.0 + 1e-9
        ):
            break
        # the next chunk: continue from this one's final state, dumping a new segment
        step = variables["n_steps"]
        resume = checkpoints.continuation_checkpoint(run_dir, FINAL_RESTART, step)
        segments.append({"index": segments[-1]["index"] + 1, "start": step})
        checkpoints.write_segments(run_dir, segments)
        index = segments[-1]["index"]
        variables.update(
            {
                "resume_file": resume.name,
                **segment_variables(index, writes_stress_series(variables)),
                "n_steps": step + length.n_steps,
            }
        )
    checkpoints.clean(run_dir)
    run_length = length.scaled(variables["n_steps"] // length.n_steps)
    meta = shear_meta(
        cfg, spec, start_meta, start_dir, contact, run_length, variables, segments, version, summary
    )
    if spec.power is not None:
        meta["power"] = {
            "target": float(spec.power),
            "max_strain": float(spec.max_strain),
            "met": bool(chunks[-1]["detectable_drift"] <= spec.power),
            "chunks": chunks,
        }
    meta.update(spec.meta)
    return rundir.write_meta(run_dir, meta)


def power_check(meta: dict, run_dir: Path, settings: dict) -> dict:
    """The stationarity test on everything a run has dumped so far (its merged dumps and the
    meta it would have now): the strain run and ``detectable_drift`` (the relative drift in U
    or T_g found with 80 % probability), ``steady`` and the number of windows."""
    from analysis.core import runmeta
    from analysis.runpass import per_run

    row = per_run.cells_and_system(runmeta.RunMeta.from_dict(meta, run_dir), settings)[1].iloc[0]
    return {
        "strain": float(meta["strain"]),
        "n_windows": int(row["n_windows"]),
        "detectable_drift": float(row["detectable_drift"]),
        "steady": bool(row["steady"]),
    }


def shear(
    cfg: dict,
    start_dir: str | Path,
    run_dir: str | Path,
    v_wall: float,
    strain: float,
    max_time: float,
    protocol: str = "shear",
    min_time: float = 0.0,
    power: float | None = None,
    max_strain: float | None = None,
) -> dict:
    """Shear at constant top-wall speed from a packing or a previous run; returns its meta dict.

    Parameters
    ----------
    cfg : dict
        Validated config.
    start_dir : path
        A finished :func:`prepare` run (start from rest) or a finished shear
        run at the same nu and seed (continue from its final state).
    run_dir : path
        Output directory.
    v_wall : float
        Top-wall speed [d_m/tau].
    strain, max_time : float
        Requested strain and the cap on simulated time [tau].
    protocol : str
        Label stored in meta.json (``steady`` or ``sweep``).
    min_time : float
        Floor on the simulated time [tau].
    power, max_strain : float or None
        Power target and strain cap (:class:`ShearSpec`); None: one run of ``strain``.
    """
    spec = ShearSpec(
        protocol,
        float(v_wall),
        float(strain),
        float(max_time),
        float(min_time),
        template=template_name(cfg, "shear"),
        power=None if power is None else float(power),
        max_strain=None if max_strain is None else float(max_strain),
    )
    return run_shear_spec(cfg, spec, start_dir, run_dir)


def ramp(
    cfg: dict, packing_dir: str | Path, run_dir: str | Path, v_wall: float | None = None
) -> dict:
    """Shear at ``v_wall`` (default: the first of ``ramp.v_wall``) while compressing from the
    packing's nu to ``ramp.nu_end`` (over :func:`simulation.study.ramp_time`); returns meta."""
    r = cfg["ramp"]
    v_wall = study.ramp_speeds(cfg)[0] if v_wall is None else float(v_wall)
    time = study.ramp_time(cfg, v_wall)
    strain = v_wall * time / read_meta(packing_dir)["H"]
    spec = ShearSpec(
        "ramp",
        v_wall,
        strain,
        time,
        nu_end=float(r["nu_end"]),
        template=template_name(cfg, "ramp"),
    )
    return run_shear_spec(cfg, spec, packing_dir, run_dir)


def response(
    cfg: dict, run: study.ResponseRun, source_dir: str | Path, run_dir: str | Path
) -> dict:
    """Continue a finished Lees-Edwards run with the colour field of the Einstein relation.

    The force on a + disk is ``f = run.force_per_pressure * P * d_m``, ``P`` the pressure the
    analysis measured in the source run (its ``system.csv``), so the amplitude follows the
    state's own force scale; the run keeps the source's speed and samples
    ``response.frames`` frames.  Returns the run's meta dict, with a ``response`` entry
    (force, amplitude, source pressure, heavy tracers, longest lag and start of the fit
    range in strain).

    Raises
    ------
    ValueError
        If the source run has no analysed pressure.
    """
    source_dir = Path(source_dir)
    system = tables.read_table(source_dir / rundir.SYSTEM_TABLE).iloc[0]
    pressure = float(system["P"])
    if not pressure > 0:
        raise ValueError(f"{source_dir}: no positive pressure P in system.csv, got {pressure}")
    rs = cfg["response"]
    force = run.force_per_pressure * pressure * params.D_MEAN
    contact = contact_model(cfg)
    stress_every, stress_sample_every = params.stress_sampling(
        contact.dt, contact.t_c, float(rs["stress_every_tc"])
    )
    colour = {
        "colour_field": 1,
        "colour_force": force,
        "heavy_fraction": float(rs["heavy_fraction"]),
        "heavy_mass_ratio": float(rs["heavy_mass_ratio"]),
        "stress_every": stress_every,
        "stress_sample_every": stress_sample_every,
    }
    record = ResponseRecord(
        force=force,
        force_per_pressure=run.force_per_pressure,
        P_source=pressure,
        source=str(source_dir),
        heavy_fraction=colour["heavy_fraction"],
        heavy_mass_ratio=colour["heavy_mass_ratio"],
        max_lag_strain=float(rs["max_lag_strain"]),
        fit_from_strain=float(rs["fit_from_strain"]),
        stress_every=stress_every,
        stress_sample_every=stress_sample_every,
    )
    info = {"response": record.to_dict()}
    spec = ShearSpec(
        "response",
        float(run.v_wall),
        float(run.strain),
        float(run.max_time),
        template=template_name(cfg, "response"),
        variables=colour,
        meta=info,
    )
    # the displacement statistics need denser sampling than a steady run
    sampled = {**cfg, "output": {**cfg["output"], "frames": int(rs["frames"])}}
    return run_shear_spec(sampled, spec, source_dir, run_dir)
