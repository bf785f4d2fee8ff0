"""Content digests of what a rule's result depends on, so an edit reruns exactly what it affects.

The rules pass these digests as Snakemake ``params``; Snakemake records a job's
params with its outputs and reruns the job when they change (its ``params``
rerun trigger), and then every job downstream of it.  Digests are of file
*contents*, so touching a file without changing it reruns nothing, and an edit
that is undone reruns nothing either.

- a LAMMPS stage depends on its template and the templates it includes, and on the
  config values it is run with (:func:`prepare_inputs`, :func:`shear_inputs`,
  :func:`ramp_inputs`);
- an analysis rule depends on the code of the ``analysis`` package and on the analysis
  settings (:func:`analysis_inputs`).

Edits of ``simulation/`` itself are not tracked: use ``--forcerun`` for what they change.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
from pathlib import Path

import analysis

from . import runs, study
from .config import template_dir, template_name
from .lammps_runner import included_templates


def digest(paths) -> str:
    """SHA-256 over the names and contents of ``paths`` (in the order given)."""
    h = hashlib.sha256()
    for path in paths:
        path = Path(path)
        h.update(path.name.encode() + b"\0" + path.read_bytes() + b"\0")
    return h.hexdigest()


def template_digest(cfg: dict, name: str) -> str:
    """Digest of the template ``name`` of the config's template directory and its includes."""
    template = template_dir(cfg) / name
    return digest([template, *included_templates(template)])


def analysis_code_digest() -> str:
    """Digest of every module of the ``analysis`` package (the post-processing code)."""
    package = Path(analysis.__file__).parent
    return digest(sorted(package.glob("*.py")))


def _digest_of(*parts) -> str:
    """SHA-256 of JSON-serialised ``parts`` (keys sorted), for config sections and run specs."""
    text = json.dumps(parts, sort_keys=True, default=repr)
    return hashlib.sha256(text.encode()).hexdigest()


def prepare_inputs(cfg: dict, nu: float, seed: int) -> str:
    """What a packing depends on: its template and every LAMMPS variable it is given."""
    variables, _, _ = runs.prepare_variables(cfg, nu, seed)
    return _digest_of(template_digest(cfg, template_name(cfg, "prepare")), variables)


def shear_inputs(cfg: dict, run: study.ShearRun) -> str:
    """What a shear run depends on beyond its start state: template, run spec (with the whole
    ladder above it), contact model and sampling."""
    return _digest_of(
        template_digest(cfg, template_name(cfg, "shear")),
        dataclasses.asdict(run),
        cfg["contact"],
        cfg["output"],
    )


def ramp_inputs(cfg: dict) -> str:
    """What the ramp depends on beyond its packing: templates, ramp section, contact, sampling."""
    return _digest_of(
        template_digest(cfg, template_name(cfg, "ramp")), cfg["ramp"], cfg["contact"], cfg["output"]
    )


def analysis_inputs(cfg: dict) -> str:
    """What a post-processing result depends on: the analysis code and the analysis settings."""
    return _digest_of(analysis_code_digest(), cfg["analysis"])
