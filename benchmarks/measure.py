"""The benchmark's measurements: every section's runs and timings, as plain dicts.

Used by ``benchmarks/benchmark.py`` (the command line), whose results
``benchmarks/publish.py`` renders; the parallel runs are in ``benchmarks/parallel.py``.

- :func:`run_parallel`: the ``parallel`` section (``benchmarks/parallel.py``);
- :func:`run_shear`: the workflow's shear input against the bare input, and the cost growth
  with N;
- :func:`run_analysis`: the analysis throughput, its peak memory and its share of the
  simulation, and (:func:`compare_analysis`) the workflow's analysis of given runs against a
  baseline revision's;
- :func:`snakemake_cores`, :func:`study_time`: scheduling and whole studies;
- :func:`run_backends`: the analysis against run length with the numpy and MDAnalysis
  per-atom parsers, the readers alone and the traced memory.

Every analysis timing runs in a child process of its own, so that its peak RSS is its own and
a baseline revision's code can be imported in place of this one's.
"""

from __future__ import annotations

import json
import os
import shutil
import statistics
import subprocess
import sys
import tarfile
import time
from pathlib import Path

import parallel
import yaml

from analysis.core import rundir
from analysis.core.runmeta import RunMeta
from simulation import config, params, runs
from simulation.progress import LOOP_RE

REPO = Path(__file__).resolve().parent.parent


def child_json(code: str, args, cwd: Path, env: dict | None = None) -> dict:
    """Run ``code`` in a child Python with ``args``; the JSON of its last line of output.

    Raises
    ------
    RuntimeError
        If the child fails, with its standard error.
    """
    cmd = [sys.executable, "-c", code, *map(str, args)]
    done = subprocess.run(cmd, capture_output=True, text=True, cwd=cwd, env=env)
    if done.returncode:
        raise RuntimeError(f"child {list(map(str, args))} failed:\n{done.stderr}")
    return json.loads(done.stdout.strip().splitlines()[-1])


def bench_cfg(n_flow: int, wall_length: float, frames: int) -> dict:
    """The quick study's config with another system size and frame count, no checkpoints."""
    cfg = config.load_config(REPO / "config" / "config.yaml")
    cfg["system"]["n_flow"] = n_flow
    cfg["system"]["wall_length"] = wall_length
    cfg["output"]["frames"] = frames
    cfg["output"]["checkpoints"] = 0
    return cfg


def loop_seconds(run_dir: Path) -> float:
    """The LAMMPS loop seconds of a run: the sum of the ``Loop time of`` lines of its log."""
    return sum(float(m[0]) for m in LOOP_RE.findall((Path(run_dir) / rundir.LOG).read_text()))


def shear_vs_bare(work: Path, n_flow: int, wall_length: float, n_steps_time: float) -> dict:
    """Workflow shear stage against the bare input on the same packing (nu = 0.86), serial."""
    cfg = bench_cfg(n_flow, wall_length, frames=100)
    pack = work / f"pack_{n_flow}"
    if not (pack / rundir.META).exists():
        runs.prepare(cfg, 0.86, 1, pack)
    run_dir = work / f"shear_{n_flow}"
    shutil.rmtree(run_dir, ignore_errors=True)
    t0 = time.perf_counter()
    meta = runs.shear(cfg, pack, run_dir, 1.0, strain=1e9, max_time=n_steps_time, protocol="steady")
    wall_shear = time.perf_counter() - t0
    workflow = parallel.parse_log((run_dir / rundir.LOG).read_text())
    bare = parallel.bare_run(
        work / f"bare_{n_flow}", cfg, pack, meta["n_steps"], before=parallel.TEMPLATE_GRID
    )
    return {
        "n_flow": n_flow,
        "n_steps": meta["n_steps"],
        "frames": meta["n_frames"],
        "workflow_atom_steps_per_s": workflow["atom_steps_per_s"],
        "bare_atom_steps_per_s": bare["atom_steps_per_s"],
        "ratio": workflow["atom_steps_per_s"] / bare["atom_steps_per_s"],
        "stage_ratio": bare["loop_s"] / wall_shear,
        "shear_wall_s": wall_shear,
        "run_dir": run_dir,
    }


#: A child process that times the workflow's analysis of one run with the code it imports
#: (this project's, or a baseline revision's when started in that revision's tree), and
#: prints one JSON line: seconds in all and per rule, passes over each dump, frames read,
#: peak RSS.  argv: revision (``after``: this code; ``before``: the baseline's), run
#: directory, config file, output directory.  The imports come before the clock starts.
#: A pass over a dump is a call of ``readers.iter_atom_frames`` / ``iter_contact_frames``,
#: through which every reader of both revisions goes.
WORKFLOW_ANALYSIS = r"""
import json, resource, sys, time
from pathlib import Path
try:
    from analysis.dumps import readers
except ImportError:  # a baseline revision: the flat package of before the layers
    from analysis import readers
from simulation import config

revision, run_dir, config_file, out = sys.argv[1], Path(sys.argv[2]), *sys.argv[3:5]
out = Path(out)
settings = config.load_config(config_file)["analysis"]
counts = {"atom_passes": 0, "contact_passes": 0, "frames_read": 0}

def counted(iterate, key):
    def wrapper(*args, **kwargs):
        counts[key] += 1
        for item in iterate(*args, **kwargs):
            counts["frames_read"] += key == "atom_passes"
            yield item
    return wrapper

readers.iter_atom_frames = counted(readers.iter_atom_frames, "atom_passes")
readers.iter_contact_frames = counted(readers.iter_contact_frames, "contact_passes")
steps = {}
if revision == "before":
    # the rules analyze, energy_distributions and snapshot of the baseline
    from analysis import distributions, figures, snapshot, tables
    t0 = time.perf_counter()
    cells, system = tables.analyze_run(run_dir, settings)
    tables.write_table(cells, out / "cells.csv")
    tables.write_table(system, out / "system.csv")
    steps["analyze"] = time.perf_counter() - t0
    t1 = time.perf_counter()
    hist, moments = distributions.energy_distributions(run_dir, settings)
    tables.write_table(hist, out / "energy_distributions.csv")
    tables.write_table(moments, out / "energy_moments.csv")
    steps["energy_distributions"] = time.perf_counter() - t1
    t1 = time.perf_counter()
    fig = snapshot.run_snapshot(run_dir, settings, snapshot.DEFAULT_QUANTITY)
    figures.save(fig, out / "snapshot.png")
    steps["snapshot"] = time.perf_counter() - t1
else:
    # the rules analyze and snapshot: every per-run result into the run directory, then
    # the snapshot from the frames the pass kept
    from analysis.figures import figure_files, snapshot
    from analysis.runpass import per_run
    t0 = time.perf_counter()
    per_run.write_results(per_run.analyze(run_dir, settings))
    steps["analyze"] = time.perf_counter() - t0
    t1 = time.perf_counter()
    fig = snapshot.saved_snapshot(run_dir, snapshot.DEFAULT_QUANTITY)
    figure_files.save(fig, out / "snapshot.png")
    steps["snapshot"] = time.perf_counter() - t1
seconds = time.perf_counter() - t0
rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
print(json.dumps({"seconds": seconds, "steps": steps, "peak_rss_mb": rss, **counts}))
"""


def revision_tree(work: Path, revision: str) -> Path:
    """The project's files at ``revision`` (``git archive``), unpacked into ``work``.

    An archive rather than a ``git worktree``: the repository's own state is not touched.
    """
    tree = work / f"revision_{revision}"
    if not tree.exists():
        archive = work / f"revision_{revision}.tar"
        subprocess.run(
            ["git", "-C", str(REPO), "archive", "--format=tar", "-o", str(archive), revision],
            check=True,
        )
        with tarfile.open(archive) as tar:
            tar.extractall(tree, filter="data")
        archive.unlink()
    return tree


def study_config(run_dir: Path) -> str:
    """The config file (name in ``config/``) of the study a workflow run belongs to.

    A run of ``results/<study>/...`` comes from the packing ``results/<study>/prepare/...``
    (``meta.json``), and the config whose ``study`` is ``<study>`` made it.
    """
    study = Path(RunMeta.read(run_dir).raw["packing"]).parts[1]
    for path in sorted((REPO / "config").glob("*.yaml")):
        if (yaml.safe_load(path.read_text()) or {}).get("study") == study:
            return path.name
    raise SystemExit(f"{run_dir}: no config/*.yaml has `study: {study}`")


def workflow_analysis(tree: Path, revision: str, run_dir: Path, config_name: str, out: Path):
    """One timing of :data:`WORKFLOW_ANALYSIS` with the code of ``tree``."""
    out.mkdir(parents=True, exist_ok=True)
    args = [revision, run_dir, tree / "config" / config_name, out]
    return child_json(WORKFLOW_ANALYSIS, args, tree, tree_env(tree))


def tree_env(tree: Path) -> dict:
    """The environment of a child that imports the project from ``tree``."""
    # the tree's packages first: they shadow this project's editable install
    return dict(os.environ, PYTHONPATH=str(tree), MPLBACKEND="Agg")


def compare_analysis(
    work: Path, run_dirs, baseline: str | None, repeats: int, after: str | None = None
) -> list[dict]:
    """The workflow's analysis of each run, this code (``after``) against ``baseline``'s.

    ``after`` is what the rules analyze and snapshot do now, with the working tree's code or
    that of revision ``after``; ``before`` what the baseline's rules analyze,
    energy_distributions and snapshot did.  Each run is copied into ``work``
    first (the analysis writes its results beside the dumps).  The two are interleaved,
    ``repeats`` rounds with alternating order; seconds are medians over the rounds and the
    speedup is the median of the per-round ratios.  The share of the simulation is the
    analysis seconds over the run's LAMMPS loop seconds (:func:`loop_seconds`).
    """
    revisions = {"after": revision_tree(work, after) if after else REPO}
    if baseline:
        revisions["before"] = revision_tree(work, baseline)
    rows = []
    for k, source in enumerate(run_dirs):
        run_dir = work / f"analysed_{k}"
        shutil.rmtree(run_dir, ignore_errors=True)
        shutil.copytree(source, run_dir)
        config_name = study_config(run_dir)
        meta = RunMeta.read(run_dir)
        rounds = []
        for r in range(repeats):
            order = list(revisions) if r % 2 == 0 else list(revisions)[::-1]
            rounds.append(
                {
                    rev: workflow_analysis(
                        revisions[rev], rev, run_dir, config_name, work / f"out_{k}_{rev}"
                    )
                    for rev in order
                }
            )
        sim_s = loop_seconds(run_dir)
        row = {
            "run": str(source),
            "config": config_name,
            "protocol": meta.protocol,
            "n_flow": meta.n_flow,
            "nu": meta.nu,
            "v_wall": meta.v_wall,
            "seed": meta.seed,
            "frames": meta.n_frames,
            "loop_s": sim_s,
        }
        for rev in revisions:
            times = [rnd[rev]["seconds"] for rnd in rounds]
            row[rev] = {
                **rounds[-1][rev],
                "seconds_all": times,
                "seconds": statistics.median(times),
                "share": statistics.median(times) / sim_s,
            }
        if baseline:
            ratios = [rnd["before"]["seconds"] / rnd["after"]["seconds"] for rnd in rounds]
            row["speedup_all"] = ratios
            row["speedup"] = statistics.median(ratios)
        print("analysis of", source, json.dumps(row, default=str), flush=True)
        rows.append(row)
    return rows


#: A child process that times :func:`analysis.runpass.per_run.analyze` and ``write_results`` on one
#: run (argv: run directory, analysis settings as JSON, output directory) and prints one JSON
#: line: seconds, contact records, peak RSS.
THROUGHPUT = r"""
import json, resource, sys, time
try:
    from analysis.core.runmeta import RunMeta
    from analysis.dumps import readers
    from analysis.runpass import per_run
except ImportError:  # a baseline revision: the flat package of before the layers
    from analysis import readers, runpass as per_run
    from analysis.runmeta import RunMeta
settings = json.loads(sys.argv[2])
t0 = time.perf_counter()
per_run.write_results(per_run.analyze(sys.argv[1], settings), sys.argv[3])
dt = time.perf_counter() - t0
contacts = RunMeta.read(sys.argv[1]).contacts_path
n_contacts = sum(f.n_contacts for f in readers.iter_contact_frames(contacts))
print(json.dumps({"seconds": dt, "contacts": n_contacts,
                  "peak_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024}))
"""


def analysis_cost(run_dir: Path, cfg: dict, tree: Path = REPO) -> dict:
    """Analysis of one run: time, contacts/s, frames/s, peak memory (in a child process that
    imports the project from ``tree``), and its share of the simulation (over the LAMMPS loop
    seconds, :func:`loop_seconds`)."""
    out = run_dir / "analysis"
    out.mkdir(exist_ok=True)
    args = [run_dir, json.dumps(cfg["analysis"]), out]
    res = child_json(THROUGHPUT, args, tree, tree_env(tree))
    frames = RunMeta.read(run_dir).n_frames
    res.update(
        frames=frames,
        contacts_per_s=res["contacts"] / res["seconds"],
        frames_per_s=frames / res["seconds"],
        analysis_over_simulation=res["seconds"] / loop_seconds(run_dir),
    )
    return res


def dump_heavy_run(work: Path, n_flow: int, wall_length: float, frames: int) -> Path:
    """A run with many frames (one per contact time) for the analysis throughput."""
    cfg = bench_cfg(n_flow, wall_length, frames=frames)
    cfg["output"]["min_sample_tc"] = 1.0
    contact = config.contact_model(cfg)
    every = -(-contact.t_c // contact.dt)
    pack = work / f"pack_{n_flow}"
    if not (pack / rundir.META).exists():
        runs.prepare(cfg, 0.86, 1, pack)
    run_dir = work / f"dump_heavy_{n_flow}"
    shutil.rmtree(run_dir, ignore_errors=True)
    runs.shear(
        cfg, pack, run_dir, 1.0, strain=1e9, max_time=frames * every * contact.dt, protocol="steady"
    )
    return run_dir


def snakemake_cores(work: Path) -> dict:
    """Wall time of a small sweep with --cores 1 and --cores 2."""
    cfg_path = work / "sweep.yaml"
    cfg_path.write_text(
        "study: bench\nsystem: {n_flow: 200, wall_length: 16.0}\n"
        "steady: {nu: [0.80, 0.86], strain: 0.5, max_time: 5.0}\n"
        "sweeps:\n  - {nu: 0.86, v_wall: [0.1, 1.0, 10.0], strain: 0.5, max_time: 5.0}\n"
        "ramp: {time: 5.0}\noutput: {frames: 30}\n"
    )
    times = {}
    for cores in (1, 2):
        wd = work / f"smk_{cores}"
        shutil.rmtree(wd, ignore_errors=True)
        times[cores] = snakemake_time(cfg_path, wd, cores)
    return {"cores1_s": times[1], "cores2_s": times[2], "speedup": times[1] / times[2]}


def snakemake_time(configfile: Path, directory: Path, cores: int) -> float:
    """Wall seconds of the workflow on ``configfile`` in ``directory``."""
    env = dict(os.environ, PATH=f"{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}")
    t0 = time.perf_counter()
    subprocess.run(
        [
            sys.executable,
            "-m",
            "snakemake",
            "--cores",
            str(cores),
            "--quiet",
            "--snakefile",
            str(REPO / "Snakefile"),
            "--directory",
            str(directory),
            "--configfile",
            str(configfile),
        ],
        check=True,
        cwd=REPO,
        env=env,
        stdout=subprocess.DEVNULL,
    )
    return time.perf_counter() - t0


def study_time(configfile: str, work: Path) -> float:
    """Wall seconds of a whole study (``snakemake --cores 2``)."""
    return snakemake_time(REPO / configfile, work / Path(configfile).stem, 2)


def paper_packing(work: Path, packing: str | None) -> tuple[dict, Path]:
    """The paper's config and its 2000-disk packing at nu = 0.86, seed 1 (made unless given)."""
    cfg = config.load_config(REPO / "config" / "paper.yaml")
    cfg["output"]["checkpoints"] = 0
    if packing:
        return cfg, Path(packing)
    pack = work / "paper_pack"
    if not (pack / rundir.META).exists():
        runs.prepare(cfg, 0.86, 1, pack)
    return cfg, pack


def paper_sampling(cfg: dict, packing: Path, max_time: float) -> dict:
    """``cfg`` with the frames that give a ``max_time`` run the paper's steady-run sampling."""
    contact = config.contact_model(cfg)
    st, out = cfg["steady"], cfg["output"]
    steady = params.run_length(
        contact,
        st["v_wall"],
        rundir.read_meta(packing)["H"],
        st["strain"],
        st["max_time"],
        out["frames"],
        out["min_sample_tc"],
        st["min_time"],
    )
    frames = max(2, int(max_time / contact.dt) // steady.sample_every)
    return {**cfg, "output": dict(out, frames=frames)}


def run_parallel(work: Path, args) -> dict:
    """The ``parallel`` section (``benchmarks/parallel.py``)."""
    cfg, pack = paper_packing(work, args.packing)
    length = rundir.read_meta(pack)["L_x"]
    decomp = parallel.decompositions(work / "decomp", cfg, pack, args.atom_steps, args.repeats)
    sizes = parallel.sizes(work / "sizes", cfg, pack, args.replicate, args.atom_steps, args.repeats)
    flow = paper_sampling(cfg, pack, args.workflow_time)
    stage = parallel.workflow_speedup(work / "stage", flow, pack, args.workflow_time, args.repeats)
    scaling = {
        k: parallel.strong_scaling(rows[parallel.MPI2], k * length) for k, rows in sizes.items()
    }
    n_flow = rundir.read_meta(pack)["n_flow"]
    return {
        "n_flow": n_flow,
        "decompositions": decomp,
        "sizes": sizes,
        "workflow": stage,
        "workflow_frames": flow["output"]["frames"],
        "strong_scaling": scaling,
        "repeats": args.repeats,
    }


def run_shear(work: Path, args) -> dict:
    """The ``shear`` section: the dense system serial, then the cost growth with N."""
    wall = args.n_flow / 40.0  # keeps the paper's aspect ratio (2000 disks, 50 d_m)
    serial = shear_vs_bare(work, args.n_flow, wall, args.time)
    print("serial", serial, flush=True)
    scaling = []
    for n in args.scaling:
        r = serial if n == args.n_flow else shear_vs_bare(work, n, n / 40.0, args.time / 4)
        scaling.append((n, r["workflow_atom_steps_per_s"], r["bare_atom_steps_per_s"]))
        print("scaling", n, r["workflow_atom_steps_per_s"], r["bare_atom_steps_per_s"], flush=True)
    return {"serial": serial, "scaling": scaling}


#: The systems of the ``laws`` section: contact law, dimension, system keys and nu, each jammed
#: (where a step costs most) with about 1000 particles, walls.  Linear-spring spheres jam near
#: nu = 0.64, Hertz-Mindlin ones near 0.58 (docs/physics.md).
LAW_SYSTEMS = (
    ("hooke", 2, {"n_flow": 1000, "wall_length": 25.0}, 0.86),
    ("hertz", 2, {"n_flow": 1000, "wall_length": 25.0}, 0.86),
    ("hooke", 3, {"n_flow": 1000, "wall_length": 8.0, "box_depth": 8.0}, 0.66),
    ("hertz", 3, {"n_flow": 1000, "wall_length": 8.0, "box_depth": 8.0}, 0.62),
)


def run_laws(work: Path, args) -> dict:
    """The ``laws`` section: the serial shear throughput of each contact law and dimension
    (:data:`LAW_SYSTEMS`), each relative to the first (2D linear springs); the cost model's
    ``simulation.cost.RELATIVE_RATE`` holds these ratios."""
    rows = []
    for law, dimension, system, nu in LAW_SYSTEMS:
        cfg = config.validate(
            {
                "study": "bench_laws",
                "dimension": dimension,
                "system": system,
                "contact": {"model": law},
                "output": {"frames": 20, "checkpoints": 0},
                "steady": {"nu": [nu], "v_wall": 1.0},
                "ramp": {"enabled": False},  # its default volume fractions are the disks'
            }
        )
        pack, run_dir = work / f"laws_{law}_{dimension}d", work / f"laws_{law}_{dimension}d_run"
        if not (pack / rundir.META).exists():
            runs.prepare(cfg, nu, 1, pack)
        shutil.rmtree(run_dir, ignore_errors=True)
        runs.shear(cfg, pack, run_dir, 1.0, strain=1e9, max_time=args.laws_time, protocol="steady")
        log = parallel.parse_log((run_dir / rundir.LOG).read_text())
        rows.append(
            {
                "law": law,
                "dimension": dimension,
                "nu": nu,
                "n_flow": system["n_flow"],
                "steps": log["steps"],
                "dt": config.contact_model(cfg).dt,
                "atom_steps_per_s": log["steps"] * system["n_flow"] / log["loop_s"],
            }
        )
        print("laws", rows[-1], flush=True)
    for row in rows:
        row["relative"] = row["atom_steps_per_s"] / rows[0]["atom_steps_per_s"]
    return {"systems": rows}


def run_analysis(work: Path, args, shear: dict | None) -> dict:
    """The ``analysis`` section: the given runs against the baseline first (before the
    section's own LAMMPS runs load the machine), then the throughput."""
    out = {}
    tree = revision_tree(work, args.after) if args.after else REPO
    if args.run:
        out["workflow"] = compare_analysis(
            work, args.run, args.baseline, args.analysis_repeats, args.after
        )
        out["baseline"], out["after"] = args.baseline, args.after
        out["repeats"] = args.analysis_repeats
    wall = args.n_flow / 40.0
    serial = shear["serial"] if shear else shear_vs_bare(work, args.n_flow, wall, args.time)
    # the ratio: a production-like run (100 frames); the throughput: >= 1e7 contact records
    out["cost"] = analysis_cost(serial["run_dir"], bench_cfg(args.n_flow, wall, 100), tree)
    print("analysis", out["cost"], flush=True)
    heavy_dir = dump_heavy_run(work, args.n_flow, wall, args.heavy_frames)
    heavy_cfg = bench_cfg(args.n_flow, wall, args.heavy_frames)
    out["heavy"] = analysis_cost(heavy_dir, heavy_cfg, tree)
    print("analysis (dump-heavy)", out["heavy"], flush=True)
    return out


#: The system of the per-atom parser comparison: disks, wall length [d_m], volume fraction,
#: wall speed [d_m/tau], simulated time [tau].
BACKEND_RUN = {"n_flow": 300, "wall_length": 20.0, "nu": 0.83, "v_wall": 1.0, "time": 20.0}


def backend_run(work: Path, frames: int) -> tuple[Path, float]:
    """One :data:`BACKEND_RUN` with ``frames`` frames; (run dir, LAMMPS loop seconds)."""
    cfg = config.load_config(REPO / "config" / "config.yaml")
    cfg["system"].update(n_flow=BACKEND_RUN["n_flow"], wall_length=BACKEND_RUN["wall_length"])
    cfg["output"].update(frames=frames, min_sample_tc=1.0, checkpoints=0)
    pack = work / "backend_pack"
    if not (pack / rundir.META).exists():
        runs.prepare(cfg, BACKEND_RUN["nu"], 1, pack)
    run_dir = work / f"backend_{frames}"
    shutil.rmtree(run_dir, ignore_errors=True)
    runs.shear(
        cfg,
        pack,
        run_dir,
        v_wall=BACKEND_RUN["v_wall"],
        strain=1e9,
        max_time=BACKEND_RUN["time"],
        protocol="steady",
    )
    return run_dir, loop_seconds(run_dir)


#: A child process that times the readers alone and :func:`analysis.runpass.per_run.analyze`
#: with one per-atom parser (argv: run directory, backend) and prints one JSON line: frames, contact
#: records, seconds of the atoms dump read and of the analysis, the tracemalloc peak of the
#: analysis (a first analysis traced, a second timed) and the peak RSS.
BACKEND_COST = r"""
import json, resource, sys, time, tracemalloc
try:
    from analysis.core.runmeta import RunMeta
    from analysis.dumps import readers
    from analysis.runpass import per_run
except ImportError:  # a baseline revision: the flat package of before the layers
    from analysis import readers, runpass as per_run
    from analysis.runmeta import RunMeta
from simulation import config
run_dir, backend = sys.argv[1], sys.argv[2]
meta = RunMeta.read(run_dir)
settings = config.section_defaults("analysis")
n_contacts = sum(cf.n_contacts for cf in readers.iter_contact_frames(meta.contacts_path))
t0 = time.perf_counter()
n_frames = sum(1 for _ in readers.iter_atom_frames(meta.atoms_path, backend))
atoms_s = time.perf_counter() - t0
tracemalloc.start()
per_run.analyze(run_dir, settings, backend=backend)
peak = tracemalloc.get_traced_memory()[1]
tracemalloc.stop()
t0 = time.perf_counter()
per_run.analyze(run_dir, settings, backend=backend)
analyze_s = time.perf_counter() - t0
print(json.dumps({"frames": n_frames, "contacts": n_contacts, "atoms_read_s": atoms_s,
                  "analyze_s": analyze_s, "tracemalloc_peak_mb": peak / 2**20,
                  "peak_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024}))
"""


def backend_cost(run_dir: Path, lammps_s: float, backend: str) -> dict:
    """:data:`BACKEND_COST` of one run and parser, with frames/s, contacts/s and the share of
    the LAMMPS loop."""
    res = child_json(BACKEND_COST, [run_dir, backend], REPO)
    return {
        "backend": backend,
        **res,
        "frames_per_s": res["frames"] / res["analyze_s"],
        "contacts_per_s": res["contacts"] / res["analyze_s"],
        "lammps_s": lammps_s,
        "analysis_over_lammps": res["analyze_s"] / lammps_s,
    }


def run_backends(work: Path, args) -> list[dict]:
    """The ``backends`` section: one :data:`BACKEND_RUN` per ``--frames``, both parsers."""
    rows = []
    for frames in args.frames:
        run_dir, lammps_s = backend_run(work, frames)
        for backend in ("numpy", "mdanalysis"):
            rows.append(backend_cost(run_dir, lammps_s, backend))
            print(json.dumps(rows[-1]), flush=True)
    return rows
