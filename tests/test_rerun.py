"""An edit reruns exactly what it affects (the digests the rules pass as ``params``).

The project (code, rules, templates, configs) is copied into a scratch directory, the tiny
study is run there once, and each test edits a file *of the copy*, dry-runs Snakemake and
checks which jobs it plans, and why:

- ``in.shear.lmp``  -> shear and ramp (the ramp includes it) and everything downstream;
- ``in.prepare.lmp`` -> every job;
- ``analysis/*.py``  -> the rules whose script uses the module (its import closure) and what
  depends on their outputs, no LAMMPS: a module of the one pass reruns the analysis of every
  run and everything after it; a figure family (``figures/*.py``) the figures only;
  ``distributions.py`` the distribution table and its figure; ``snapshot.py`` the snapshots;
- a config value: an analysis setting -> the post-processing only; the contact model ->
  every job; one sweep's strain -> that sweep's runs and what depends on them;
- touching a file, or undoing an edit, -> nothing.

``PYTHONPATH`` points at the copy (and Snakemake runs with the copy as its working
directory), so ``import analysis`` / ``import simulation`` -- and with them the digests and
the template directory -- resolve to the copy, not to the editable install of the repository.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

import pytest
import yaml
from conftest import REPO_ROOT, TINY_CONFIG, snakemake_command

pytestmark = pytest.mark.slow

# What the copy needs to run the workflow (tracked or not yet tracked; "profiles" only if
# present); results, .git and .venv are left behind.
COPIED = [
    "analysis",
    "simulation",
    "workflow",
    "lammps_inputs",
    "config",
    "tests/configs",
    "Snakefile",
    "profiles",
]
MARKER = "# test_rerun.py: edit"

LAMMPS_RULES = {"prepare", "shear", "ramp"}
POST_RULES = {
    "analyze",
    "aggregate_steady",
    "aggregate_sweeps",
    "aggregate_ramp",
    "energy_distributions",
    "aggregate_response",
    "figure",
    "snapshot",
}
#: Writes results/<study>/config.json: reruns on a config change only.
CONFIG_RULES = {"study_config"}
PARAMS_CHANGED = "Params have changed since last execution"
INPUT_UPDATED = "Input files updated by another job"
NOTHING = "Nothing to be done"


@dataclass
class Study:
    root: Path
    env: dict
    full: dict[str, int]  # job counts of the complete run

    def snakemake(self, *args: str) -> str:
        """Run the copy's Snakefile in the copy; return stdout + stderr."""
        cmd, _ = snakemake_command(
            self.root,
            "--cores",
            "2",
            "--configfile",
            str(self.root / TINY_CONFIG.relative_to(REPO_ROOT)),
            *args,
            repo=self.root,
        )
        proc = subprocess.run(cmd, cwd=self.root, env=self.env, capture_output=True, text=True)
        out = proc.stdout + proc.stderr
        assert proc.returncode == 0, f"snakemake {' '.join(args)} failed:\n{out[-6000:]}"
        return out

    def dry_run(self, *args: str) -> str:
        return self.snakemake("-n", *args)


def job_stats(out: str) -> dict[str, int]:
    """The ``Job stats:`` table Snakemake prints (rule -> job count), without ``total``."""
    lines = out.splitlines()
    starts = [i for i, line in enumerate(lines) if line.strip() == "Job stats:"]
    assert starts, f"no 'Job stats:' table in:\n{out[-4000:]}"
    counts: dict[str, int] = {}
    total = None
    for line in lines[starts[0] + 1 :]:
        parts = line.split()
        if not parts or set(line.strip()) <= {"-", " "} or parts == ["job", "count"]:
            if counts or total is not None:
                break
            continue
        assert len(parts) == 2 and parts[1].isdigit(), f"unexpected Job stats line {line!r}"
        if parts[0] == "total":
            total = int(parts[1])
            break
        counts[parts[0]] = int(parts[1])
    assert total == sum(counts.values()), f"Job stats do not add up:\n{out[-4000:]}"
    return counts


_RULE_RE = re.compile(r"^(?:local)?rule (\w+):\s*$")


def job_reasons(out: str) -> list[tuple[str, str]]:
    """(rule, reason) of every job block of a dry run."""
    jobs: list[list[str]] = []
    for line in out.splitlines():
        m = _RULE_RE.match(line)
        if m:
            jobs.append([m.group(1), ""])
        elif jobs and line.strip().startswith("reason:") and not jobs[-1][1]:
            jobs[-1][1] = line.strip()[len("reason:") :].strip()
    return [(rule, reason) for rule, reason in jobs]


def planned(out: str) -> dict[str, int]:
    """Job counts of a dry run, cross-checked against its job blocks."""
    counts = job_stats(out)
    blocks: dict[str, int] = {}
    for rule, _ in job_reasons(out):
        blocks[rule] = blocks.get(rule, 0) + 1
    assert blocks == counts, f"job blocks {blocks} != Job stats {counts}"
    return counts


def reasons_of(out: str, rule: str) -> list[str]:
    return [reason for r, reason in job_reasons(out) if r == rule]


def edited_in_repo() -> list[Path]:
    """Files of the real repository carrying this test's edit (there must be none)."""
    files = [*(REPO_ROOT / "lammps_inputs").glob("*.lmp"), *(REPO_ROOT / "analysis").glob("*.py")]
    return [f for f in files if MARKER in f.read_text()]


@pytest.fixture(scope="module")
def study(tmp_path_factory) -> Study:
    """The tiny study run to completion by Snakemake in a copy of the project."""
    root = tmp_path_factory.mktemp("rerun") / "project"
    for name in COPIED:
        src, dst = REPO_ROOT / name, root / name
        if not src.exists():
            assert name == "profiles", f"{src} is missing"
        elif src.is_dir():
            shutil.copytree(
                src,
                dst,
                ignore=shutil.ignore_patterns("__pycache__", "*.pyc", ".ipynb_checkpoints"),
            )
        else:
            dst.parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, dst)
    env = dict(
        os.environ,
        PYTHONPATH=str(root),
        PATH=f"{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}",
    )
    s = Study(root, env, {})
    s.full = job_stats(s.snakemake())
    yield s
    # every edit of the module undone (byte for byte, checked by ``edited``): together they
    # plan nothing (one dry run for all of them; test_undone_edit_plans_nothing checks one
    # edit on its own)
    out = s.dry_run()
    assert NOTHING in out, f"the undone edits still plan jobs:\n{job_stats(out)}"
    # the edits were made in the copy only (other files of the repository may legitimately
    # change meanwhile, so look for this test's own edit)
    assert not edited_in_repo()


@contextmanager
def edited(study: Study, relpath: str, line: str = MARKER + "\n"):
    """Append ``line`` to a file of the copy; afterwards restore its exact content (the
    digests are of contents, so the undone edit plans nothing: checked once per edit in
    test_undone_edit_plans_nothing and for all edits together when the module ends)."""
    path = study.root / relpath
    original = path.read_bytes()
    path.write_bytes(original + (b"" if original.endswith(b"\n") else b"\n") + line.encode())
    try:
        yield path
    finally:
        path.write_bytes(original)
    assert path.read_bytes() == original


def test_undone_edit_plans_nothing(study):
    """An edited template and analysis module, restored to their exact content, plan
    nothing: the digests are of the contents, not of the times."""
    for relpath in ("lammps_inputs/contact_model.lmp", "analysis/frame/energies.py"):
        with edited(study, relpath):
            assert NOTHING not in study.dry_run()
        out = study.dry_run()
        assert NOTHING in out, f"reverting {relpath} still plans jobs:\n{job_stats(out)}"


def test_copy_imports_resolve_to_the_copy(study):
    code = (
        "import analysis, simulation.config, simulation.provenance as p; "
        "print(analysis.__file__); print(simulation.config.__file__); "
        "print(p.__file__); print(simulation.config.template_dir({'lammps': "
        "{'templates': 'lammps_inputs'}}))"
    )
    # in the copy (where Snakemake and its jobs run) and elsewhere: PYTHONPATH, not the
    # working directory, is what beats the editable install
    for cwd in (study.root, study.root.parent):
        proc = subprocess.run(
            [sys.executable, "-c", code],
            cwd=cwd,
            env=study.env,
            capture_output=True,
            text=True,
            check=True,
        )
        paths = [Path(p) for p in proc.stdout.split()]
        assert len(paths) == 4, proc.stdout
        for p in paths:
            assert p.is_relative_to(study.root), f"{p} is not in the copy {study.root} ({cwd=})"


def test_complete_run_has_every_stage(study):
    assert set(study.full) == LAMMPS_RULES | POST_RULES | CONFIG_RULES | {"all"}, study.full
    assert study.full["all"] == 1
    assert NOTHING in study.dry_run()


def test_shear_template_edit_reruns_shear_ramp_and_downstream(study):
    with edited(study, "lammps_inputs/in.shear.lmp"):
        out = study.dry_run()
        expected = {r: n for r, n in study.full.items() if r not in {"prepare", *CONFIG_RULES}}
        assert planned(out) == expected
        # both LAMMPS stages carry the digest themselves (the ramp template includes
        # in.shear.lmp); downstream jobs follow from their updated inputs
        for reason in reasons_of(out, "ramp"):
            assert PARAMS_CHANGED in reason
        shear = reasons_of(out, "shear")
        assert any(PARAMS_CHANGED in r for r in shear)
        assert all(PARAMS_CHANGED in r or INPUT_UPDATED in r for r in shear)
        for rule in POST_RULES:
            assert all(INPUT_UPDATED in r or PARAMS_CHANGED in r for r in reasons_of(out, rule))


def test_prepare_template_edit_reruns_everything(study):
    with edited(study, "lammps_inputs/in.prepare.lmp"):
        out = study.dry_run()
        assert planned(out) == {r: n for r, n in study.full.items() if r not in CONFIG_RULES}
        for reason in reasons_of(out, "prepare"):
            assert PARAMS_CHANGED in reason


def test_ramp_template_edit_reruns_only_the_ramp_chain(study):
    with edited(study, "lammps_inputs/in.ramp.lmp"):
        out = study.dry_run()
        counts = planned(out)
        assert "prepare" not in counts and "shear" not in counts, counts
        assert counts["ramp"] == study.full["ramp"]
        assert counts["analyze"] == study.full["ramp"]
        assert counts["aggregate_ramp"] == 1
        assert {"aggregate_steady", "aggregate_sweeps", "energy_distributions"}.isdisjoint(counts)
        for reason in reasons_of(out, "ramp"):
            assert PARAMS_CHANGED in reason


def test_analysis_edit_reruns_postprocessing_only(study):
    """A module of the one pass (the energies) reruns the analysis of every run, by its own
    digest, and everything downstream of it; no LAMMPS."""
    with edited(study, "analysis/frame/energies.py"):
        out = study.dry_run()
        skipped = LAMMPS_RULES | CONFIG_RULES
        expected = {rule: n for rule, n in study.full.items() if rule not in skipped}
        assert planned(out) == expected
        for reason in reasons_of(out, "analyze"):
            assert PARAMS_CHANGED in reason, reason
        for rule in POST_RULES - {"analyze"}:
            for reason in reasons_of(out, rule):
                assert PARAMS_CHANGED in reason or INPUT_UPDATED in reason, (rule, reason)


@pytest.mark.parametrize(
    "module, rules",
    [
        # the aggregates' scripts use the energies (through the system summary)
        ("analysis/frame/energies.py", ["aggregate_steady", "aggregate_sweeps", "aggregate_ramp"]),
        ("analysis/figures/paper.py", ["figure"]),
    ],
)
def test_analysis_edit_reruns_each_postprocessing_rule_by_its_own_params(study, module, rules):
    # In the full dry run the aggregates and figures are planned because their inputs are
    # (re)made; allowing only these rules shows that their own ``inputs`` digest reruns them.
    with edited(study, module):
        out = study.dry_run("--allowed-rules", *rules)
        counts = planned(out)
        for rule in rules:
            assert counts.get(rule) == study.full[rule], counts
            for reason in reasons_of(out, rule):
                assert PARAMS_CHANGED in reason, (rule, reason)
        assert set(counts) <= set(rules) | {"all"}, counts


#: The study tables the energy_distributions rule writes.
DISTRIBUTION_TABLES = (
    "energy_distributions",
    "energy_moments",
    "velocity_distributions",
    "scaled_energy_distributions",
    "force_distributions",
    "distribution_shapes",
)


def _figures_reading(tables) -> int:
    """How many figure jobs read one of the aggregate ``tables``."""
    from analysis.figures.study_figures import STUDY_FIGURES

    return sum(bool(set(tables) & set(f.tables)) for f in STUDY_FIGURES.values())


@pytest.mark.parametrize(
    "module, expected",
    [
        # a figure module: the figures, nothing else (the snapshots are drawn by their own module)
        ("analysis/figures/flow.py", lambda full: {"figure": full["figure"], "all": 1}),
        # the distributions across runs: that table and the figures drawn from it
        (
            "analysis/study/distributions.py",
            lambda full: {
                "energy_distributions": 1,
                "figure": _figures_reading(DISTRIBUTION_TABLES),
                "all": 1,
            },
        ),
        # the snapshot drawing: the snapshots only (their frames come from the analysis pass)
        ("analysis/figures/snapshot.py", lambda full: {"snapshot": full["snapshot"], "all": 1}),
    ],
)
def test_module_edit_reruns_what_uses_it_only(study, module, expected):
    """An edit reruns what it affects at the granularity of the rule."""
    with edited(study, module):
        out = study.dry_run()
        assert planned(out) == expected(study.full), job_stats(out)


def test_touching_files_plans_nothing(study):
    paths = [
        study.root / "lammps_inputs" / name
        for name in ("in.prepare.lmp", "in.shear.lmp", "in.ramp.lmp")
    ]
    paths += sorted((study.root / "analysis").glob("*.py"))
    for path in paths:
        st = path.stat()
        os.utime(path, ns=(st.st_atime_ns, st.st_mtime_ns + 3_600 * 10**9))
    out = study.dry_run()
    assert NOTHING in out, f"touching files plans jobs:\n{job_stats(out)}"


@contextmanager
def overlay(study: Study, text: str):
    """A second config file layered over the tiny config (Snakemake merges them key by key)."""
    path = study.root / "overlay.yaml"
    path.write_text(text)
    try:
        yield ("--configfile", str(study.root / TINY_CONFIG.relative_to(REPO_ROOT)), str(path))
    finally:
        path.unlink()
    assert NOTHING in study.dry_run(), "removing the overlay still plans jobs"


def test_lines_shifted_in_the_rules_plan_nothing(study):
    """Comment lines added to common.smk (included before every stage's rules) shift the
    lines of the rules after it. Snakemake's own `code` trigger would read that as changed
    code of every script rule and rerun all of LAMMPS; the default profile leaves that
    trigger out, and the digests (params) see no change."""
    with edited(study, "workflow/rules/common.smk", "\n# a comment\n# and another\n\n"):
        out = study.dry_run()
        assert NOTHING in out, job_stats(out)


def test_analysis_setting_edit_reruns_postprocessing_only(study):
    with overlay(study, "analysis:\n  cell_width: 1.0\n") as args:
        out = study.dry_run(*args)
        expected = {rule: n for rule, n in study.full.items() if rule not in LAMMPS_RULES}
        assert planned(out) == expected


def test_contact_model_edit_reruns_everything(study):
    with overlay(study, "contact:\n  mu: 0.4\n") as args:
        assert planned(study.dry_run(*args)) == study.full


def test_sweep_edit_reruns_that_sweep_only(study):
    cfg = yaml.safe_load(TINY_CONFIG.read_text())
    sweep = dict(cfg["sweeps"][0], strain=0.4)
    with overlay(study, yaml.safe_dump({"sweeps": [sweep]})) as args:
        counts = planned(study.dry_run(*args))
        assert counts["shear"] == len(sweep["v_wall"]), counts
        assert counts["analyze"] == len(sweep["v_wall"]), counts
        assert {"prepare", "ramp", "aggregate_steady", "aggregate_ramp"}.isdisjoint(counts)
        assert counts["aggregate_sweeps"] == 1
