"""The three simulation stages: prepare, shear, ramp.

Each function turns a validated config into LAMMPS variables with
:mod:`analysis.params`, runs the template with :mod:`analysis.lammps_runner`
in its run directory and writes ``meta.json`` last (atomically), so a run
directory with a ``meta.json`` is complete and one without it is not.

``meta.json`` holds every parameter a later stage or the analysis needs; the
analysis reads k_n, geometry and sampling from it, never from its own
defaults.
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

from . import checkpoints, params
from .config import template_dir
from .lammps_runner import (included_templates, read_summary, run_lammps, template_variables,
                            write_json_atomic)

META = "meta.json"
ATOMS_DUMP = "atoms.dump.gz"
CONTACTS_DUMP = "contacts.dump.gz"
RESTART = "prepared.restart"
SNAPSHOT = "prepared.atoms.gz"
SUMMARY = "summary.txt"
LOG = "log.lammps"


def read_meta(run_dir: str | Path) -> dict:
    """The ``meta.json`` of a finished run.

    Raises
    ------
    FileNotFoundError
        If the run has no ``meta.json`` (it did not finish).
    """
    path = Path(run_dir) / META
    if not path.exists():
        raise FileNotFoundError(f"{path}: no meta.json, the run did not finish")
    with open(path) as fh:
        return json.load(fh)


def _sha256(path: str | Path) -> str:
    digest = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def _contact_meta(contact: params.ContactModel) -> dict:
    return {"k_n": contact.k_n, "gamma_n": contact.gamma_n, "gamma_t": contact.gamma_t,
            "mu": contact.mu, "e_n": contact.e_n, "dt": contact.dt, "t_c": contact.t_c,
            "v_star_unit": contact.v_star_unit}


def _contact_vars(contact: params.ContactModel, skin: float) -> dict:
    return {"k_n": contact.k_n, "gamma_n": contact.gamma_n, "mu": contact.mu,
            "dt": contact.dt, "skin": float(skin)}


def _lammps_kwargs(cfg: dict, parallel: bool) -> dict:
    lm = cfg["lammps"]
    return {"executable": lm["executable"], "launcher": lm["launcher"],
            "ranks": lm["ranks"] if parallel else 1, "log_file": LOG}


def prepare_variables(cfg: dict, nu: float, seed: int) -> tuple[dict, params.ContactModel, params.Packing]:
    """LAMMPS variables of ``in.prepare.lmp`` for one packing."""
    system = cfg["system"]
    contact = params.ContactModel.from_config(cfg["contact"])
    pk = params.packing(system, nu)
    d_small, d_large = params.bidisperse_diameters(system["bidisperse_ratio"])
    relax_steps = int(round(cfg["prepare"]["relax_time"] / contact.dt))
    variables = {
        "n_flow": pk.n_flow, "L_x": pk.L_x, "n_wall": pk.n_wall,
        "size_dist": system["size_distribution"], "poly": float(system["polydispersity"]),
        "d_small": d_small, "d_large": d_large, "density": params.DISK_DENSITY,
        "lattice_a": pk.lattice_a, "n_col": pk.n_col, "n_row": pk.n_row,
        "seed": int(seed), "T_init": float(system["initial_temperature"]),
        **_contact_vars(contact, cfg["contact"]["skin"]),
        "nu": float(nu), "v_compress": float(cfg["prepare"]["compression_speed"]),
        "relax_steps": relax_steps, "drag": float(cfg["prepare"]["quench_drag"]),
        "thermo_every": max(1, relax_steps // 10),
        "restart_file": RESTART, "snapshot_file": SNAPSHOT, "summary_file": SUMMARY,
    }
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
    (Path(run_dir) / META).unlink(missing_ok=True)  # a rerun's directory is incomplete until it ends
    version = run_lammps(template_dir(cfg) / "in.prepare.lmp", variables, run_dir,
                         **_lammps_kwargs(cfg, parallel=False))
    summary = read_summary(Path(run_dir) / SUMMARY)
    if summary["n_flow_final"] != pk.n_flow:
        raise RuntimeError(f"{run_dir}: {summary['n_flow_final']} flow disks after prepare, "
                           f"expected {pk.n_flow}")
    meta = {
        "protocol": "prepare", **_contact_meta(contact),
        "n_flow": pk.n_flow, "n_wall": pk.n_wall, "d_wall": summary["d_wall"], "L_x": pk.L_x,
        "H": summary["H"], "nu": summary["nu"], "nu_target": float(nu),
        "A_flow": summary["A_flow"], "y_bottom": summary["y_bottom"], "y_top": summary["y_top"],
        "size_distribution": cfg["system"]["size_distribution"],
        "polydispersity": cfg["system"]["polydispersity"],
        "seed": int(seed), "lammps_version": version,
        "n_compress_steps": summary["n_compress_steps"], "relax_steps": variables["relax_steps"],
        "files": {"restart": RESTART, "snapshot": SNAPSHOT, "log": LOG},
        "lammps_variables": variables,
    }
    write_json_atomic(Path(run_dir) / META, meta)
    return meta


def _shear_like(cfg: dict, packing_dir: str | Path, run_dir: str | Path, v_wall: float,
                strain: float, max_time: float, protocol: str, nu_end: float = 0.0,
                template: str = "in.shear.lmp", min_time: float = 0.0) -> dict:
    run_dir = Path(run_dir)
    run_dir.mkdir(parents=True, exist_ok=True)
    (run_dir / META).unlink(missing_ok=True)  # a rerun's directory is incomplete until it ends
    pmeta = read_meta(packing_dir)
    contact = params.ContactModel.from_config(cfg["contact"])
    out = cfg["output"]
    length = params.run_length(contact, v_wall, pmeta["H"], strain, max_time,
                               out["frames"], out["min_sample_tc"], min_time)
    checkpoint_every = 0
    if out["checkpoints"] > 0:
        checkpoint_every = length.sample_every * max(1, length.n_frames // out["checkpoints"])
    vy_wall = 0.0
    if nu_end:
        vy_wall = params.ramp_wall_speed(pmeta["A_flow"], pmeta["L_x"], pmeta["H"], nu_end,
                                         length.n_steps * contact.dt)
    restart = (Path(packing_dir) / pmeta["files"]["restart"]).resolve()

    variables = {
        "restart_file": str(restart),
        **_contact_vars(contact, cfg["contact"]["skin"]),
        "v_wall": float(v_wall), "vy_wall": vy_wall, "n_steps": length.n_steps,
        "sample_every": length.sample_every, "thermo_every": length.sample_every,
        "checkpoint_every": checkpoint_every, "checkpoint_file": checkpoints.checkpoint_pattern(),
        "summary_file": SUMMARY,
    }
    template_path = template_dir(cfg) / template
    if "template_dir" in template_variables(template_path):
        # declared by in.ramp.lmp for its include; run_lammps points it at the staged copies
        variables["template_dir"] = str(template_dir(cfg))
    # what this run is: a checkpoint written under another config, template or packing
    # (a run edited after a crash) is never continued
    sources = [template_path, *included_templates(template_path)]
    run_key = {"variables": variables, "packing_sha256": _sha256(restart),
               "templates_sha256": [_sha256(p) for p in sources]}

    # resume a killed run from its newest usable checkpoint, else start afresh
    resume = checkpoints.choose_resume(run_dir, length.sample_every, run_key)
    if resume is None:
        checkpoints.clean(run_dir)
        checkpoints.write_run_key(run_dir, run_key)
        segments = [{"index": 0, "start": 0}]
    else:
        segments = checkpoints.kept_segments(run_dir)
        segments.append({"index": segments[-1]["index"] + 1, "start": resume[0]})
    checkpoints.write_segments(run_dir, segments)
    index = segments[-1]["index"]
    variables.update({
        "resume_file": resume[1].name if resume else "none",
        "atoms_dump": checkpoints.segment_name("atoms", index),
        "contacts_dump": checkpoints.segment_name("contacts", index),
    })
    # log.lammps is the latest attempt's; a killed attempt's log is kept beside it
    if index > 0 and (run_dir / LOG).exists():
        (run_dir / LOG).replace(run_dir / f"log.part{index - 1}.lammps")
    version = run_lammps(template_path, variables, run_dir, **_lammps_kwargs(cfg, parallel=True))
    summary = read_summary(run_dir / SUMMARY)
    for kind, name in (("atoms", ATOMS_DUMP), ("contacts", CONTACTS_DUMP)):
        checkpoints.merge(run_dir, kind, name)
    checkpoints.clean(run_dir)
    meta = {
        "protocol": protocol, **_contact_meta(contact),
        **{k: pmeta[k] for k in ("n_flow", "n_wall", "d_wall", "L_x", "A_flow", "seed",
                                 "size_distribution", "polydispersity")},
        "H": pmeta["H"], "nu": pmeta["nu"], "nu_end": summary["nu_final"],
        "H_end": summary["H_final"], "vy_wall": vy_wall,
        "v_wall": float(v_wall), "v_star": float(v_wall) / contact.v_star_unit,
        "n_steps": length.n_steps, "sample_every": length.sample_every,
        "n_frames": length.n_frames + 1, "strain": length.strain,
        "time": length.n_steps * contact.dt, "capped_by_time": length.capped,
        "strain_requested": float(strain), "max_time": float(max_time),
        "min_time": float(min_time),
        "checkpoint_every": checkpoint_every, "resumed_at_steps": [s["start"] for s in segments[1:]],
        "ranks": cfg["lammps"]["ranks"], "lammps_version": version,
        "packing": str(Path(packing_dir)),
        "files": {"atoms": ATOMS_DUMP, "contacts": CONTACTS_DUMP, "log": LOG},
        "lammps_variables": variables,
    }
    write_json_atomic(run_dir / META, meta)
    return meta


def shear(cfg: dict, packing_dir: str | Path, run_dir: str | Path, v_wall: float,
          strain: float, max_time: float, protocol: str = "shear", min_time: float = 0.0) -> dict:
    """Shear a prepared packing at constant top-wall speed; returns its meta dict.

    Parameters
    ----------
    cfg : dict
        Validated config.
    packing_dir : path
        Directory of a finished :func:`prepare` run.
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
    """
    return _shear_like(cfg, packing_dir, run_dir, v_wall, strain, max_time, protocol,
                       min_time=min_time)


def ramp(cfg: dict, packing_dir: str | Path, run_dir: str | Path) -> dict:
    """Shear while compressing from the packing's nu to ``ramp.nu_end``; returns meta."""
    r = cfg["ramp"]
    strain = r["v_wall"] * r["time"] / read_meta(packing_dir)["H"]
    return _shear_like(cfg, packing_dir, run_dir, r["v_wall"], strain, r["time"], "ramp",
                       nu_end=r["nu_end"], template="in.ramp.lmp")
