"""Content digests of what a rule's result depends on, so an edit reruns exactly what it affects.

The rules pass these digests as Snakemake ``params``; Snakemake records a job's
params with its outputs and reruns the job when they change (its ``params``
rerun trigger), and then every job downstream of it.  Digests are of file
*contents*, so touching a file without changing it reruns nothing, and an edit
that is undone reruns nothing either.

- a LAMMPS stage depends on its template and the templates it includes;
- an analysis rule depends on the code of the ``analysis`` package.
"""

from __future__ import annotations

import hashlib
from pathlib import Path

import analysis

from .config import template_dir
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
