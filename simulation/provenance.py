"""Content digests of what a rule's result depends on, so an edit reruns exactly what it affects.

The rules pass these digests as Snakemake ``params``; Snakemake records a job's
params with its outputs and reruns the job when they change (its ``params``
rerun trigger), and then every job downstream of it.  Digests are of file
*contents*, so touching a file without changing it reruns nothing, and an edit
that is undone reruns nothing either.

- a LAMMPS stage depends on its template and the templates it includes, and on the
  config values it is run with (:func:`prepare_inputs`, :func:`shear_inputs`,
  :func:`ramp_inputs`);
- an analysis rule depends on the modules of the ``analysis`` package its script imports,
  directly or through other modules of the package (:func:`analysis_modules`, found by
  reading the imports, subpackages included), and on the analysis settings
  (:func:`analysis_inputs`): editing a figure module reruns the figures, editing what the
  one pass over a run uses reruns the analysis of every run.

Edits of ``simulation/`` itself are not tracked: use ``--forcerun`` for what they change.
"""

from __future__ import annotations

import ast
import dataclasses
import hashlib
import json
from pathlib import Path

import analysis

from . import params, runs, study
from .config import template_dir, template_name
from .lammps_runner import included_templates


def digest(paths, root: str | Path | None = None) -> str:
    """SHA-256 over the names and contents of ``paths`` (in the order given).

    A file's name is its path relative to ``root`` if given (so that files of the same name
    in different directories are told apart), else its base name.
    """
    h = hashlib.sha256()
    for path in paths:
        path = Path(path)
        name = str(path.relative_to(root)) if root is not None else path.name
        h.update(name.encode() + b"\0" + path.read_bytes() + b"\0")
    return h.hexdigest()


def template_digest(cfg: dict, name: str) -> str:
    """Digest of the template ``name`` of the config's template directory and every file it
    includes (nested includes too)."""
    template = template_dir(cfg) / name
    return digest([template, *included_templates(template)])


def _module_file(package_dir: Path, dotted: str) -> Path | None:
    """File of module ``analysis.<dotted>``: ``<dotted>.py`` or ``<dotted>/__init__.py``."""
    base = package_dir.joinpath(*dotted.split(".")) if dotted else package_dir
    for path in (base.with_suffix(".py"), base / "__init__.py"):
        if path.is_file():
            return path
    return None


def _imported_modules(path: Path, package: str, current: str) -> set[str]:
    """Modules of ``package`` that the file ``path`` (module ``current``, dotted within the
    package, "" for the package itself) imports, as dotted names within the package."""
    found = set()
    here = current.split(".") if current else []
    if path.name != "__init__.py":
        here = here[:-1]  # a module's relative imports start from its package
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = here[: len(here) - (node.level - 1)]
                stem = ".".join(base + ([node.module] if node.module else []))
            elif node.module and (node.module == package or node.module.startswith(package + ".")):
                stem = node.module[len(package) + 1 :]
            else:
                continue
            # `from x import y`: y may be a module of x or a name defined in x
            names = [f"{package}.{stem}".rstrip(".")]
            names += [f"{package}.{stem}.{a.name}".replace("..", ".") for a in node.names]
        else:
            continue
        for name in names:
            if name == package or name.startswith(package + "."):
                found.add(name[len(package) + 1 :])
    return found


def analysis_modules(script: str | Path) -> list[Path]:
    """The files of the ``analysis`` package that ``script`` uses: those it imports, and those
    they import, to the end (subpackages included), with the package's ``__init__.py``.

    Imports are read from the source (:mod:`ast`), so nothing is executed; a name imported
    from a module (``from .tables import read_table``) counts that module.
    """
    package_dir = Path(analysis.__file__).parent
    package = analysis.__name__
    seen: dict[str, Path] = {"": package_dir / "__init__.py"}
    todo = [(Path(script), "<script>")]
    while todo:
        path, current = todo.pop()
        context = "" if current == "<script>" else current
        for dotted in _imported_modules(path, package, context):
            # importing a.b.c runs the packages a and a.b first
            parts = dotted.split(".")
            for k in range(1, len(parts) + 1):
                name = ".".join(parts[:k])
                if name in seen:
                    continue
                module = _module_file(package_dir, name)
                if module is not None:
                    seen[name] = module
                    todo.append((module, name))
    return sorted(set(seen.values()))


def analysis_code_digest(script: str | Path) -> str:
    """Digest of the ``analysis`` modules ``script`` uses (:func:`analysis_modules`)."""
    # names relative to the package: a subpackage's module is told from a namesake
    return digest(analysis_modules(script), root=Path(analysis.__file__).parent)


def _digest_of(*parts) -> str:
    """SHA-256 of JSON-serialised ``parts`` (keys sorted), for config sections and run specs."""
    text = json.dumps(parts, sort_keys=True, default=repr)
    return hashlib.sha256(text.encode()).hexdigest()


def prepare_inputs(cfg: dict, nu: float, seed: int) -> str:
    """What a packing depends on: its template and every LAMMPS variable it is given."""
    variables, _, _ = runs.prepare_variables(cfg, nu, seed)
    # where the templates are is no input of a packing (their texts are, in template_digest):
    # a moved project reruns nothing
    variables.pop("template_dir", None)
    return _digest_of(template_digest(cfg, template_name(cfg, "prepare")), variables)


#: Fields of a run left out of its digest when None (not set), so that a run that sets none
#: of them keeps the digest it had before the field existed.
UNSET_FIELDS = ("geometry", "power", "max_strain")


def _run_spec(run) -> dict:
    """A run's fields (the ladder above it nested) for its digest; a field of
    :data:`UNSET_FIELDS` that is None (a ``geometry`` of None: the study's; no power target) is
    left out at every level, so that runs that set none of them keep their digests."""

    def strip(node):
        if isinstance(node, dict):
            return {k: strip(v) for k, v in node.items() if not (k in UNSET_FIELDS and v is None)}
        return node

    return strip(dataclasses.asdict(run))


def shear_inputs(cfg: dict, run: study.ShearRun) -> str:
    """What a shear run depends on beyond its start state: template, run spec (with the whole
    ladder above it), contact model and sampling (``cfg``: the run's, :func:`study.run_config`)."""
    return _digest_of(
        template_digest(cfg, template_name(cfg, "shear")),
        _run_spec(run),
        params.law_section(cfg["contact"]),
        cfg["output"],
    )


def response_inputs(cfg: dict, run: study.ResponseRun) -> str:
    """What a response run depends on beyond its source run: templates (the colour field's
    included), run spec, contact model, sampling and the response section."""
    return _digest_of(
        template_digest(cfg, template_name(cfg, "response")),
        _run_spec(run),
        params.law_section(cfg["contact"]),
        cfg["output"],
        cfg["response"],
    )


def ramp_inputs(cfg: dict, v_wall: float | None = None) -> str:
    """What the ramp at ``v_wall`` depends on beyond its packing: templates, ramp section,
    contact, sampling.  With a list of ramp speeds the section holds this ramp's speed and
    duration in place of the list, so that adding a speed reruns no other ramp (with one
    speed the section is digested as written)."""
    section = cfg["ramp"]
    if isinstance(section["v_wall"], list):
        if v_wall is None:
            raise ValueError("ramp.v_wall is a list: ramp_inputs needs the ramp's own v_wall")
        section = {**section, "v_wall": float(v_wall), "time": study.ramp_time(cfg, v_wall)}
    return _digest_of(
        template_digest(cfg, template_name(cfg, "ramp")),
        section,
        params.law_section(cfg["contact"]),
        cfg["output"],
    )


def analysis_inputs(cfg: dict, script: str | Path) -> str:
    """What a post-processing result depends on: the analysis code its rule's ``script`` uses
    (:func:`analysis_code_digest`) and the analysis settings."""
    return _digest_of(analysis_code_digest(script), cfg["analysis"])
