"""The cost model of a study: steps per run, before anything runs.

A shear run of strain ``s`` at wall speed ``v`` across a gap ``H`` lasts
``t = s H / v`` (within ``[min_time, max_time]``) and takes ``t / dt`` steps,
so its cost is ``n_flow * s * H / (v * dt)`` atom-steps: slow speeds and wide
gaps dominate.  A ladder is one chain of runs (each rung waits for the next
faster one), so the longest chain bounds the wall time from below however many
cores there are.  ``python -m simulation.cost config/paper.yaml`` prints the
table, the total, the longest chain and a greedy schedule of the runs on
``--cores`` (:func:`makespan`), also with every run on 2 MPI ranks when
``--mpi-speedup`` gives their measured speed.

Seconds come from a :class:`Throughput`: by default one LAMMPS rate for every run
(``--rate``, atom-steps per second per core) and, in the Lees-Edwards box, a cost per
time step that does not grow with the number of disks (three quarters of a 200-disk
step, :data:`GEOMETRY_STEP`), or, with ``--calibrate RESULTS``, the
rates a finished study measured on this machine (:func:`calibrate`): one per volume
fraction (a denser packing has more contacts per disk, and a step costs up to twice as
much) and the cost of writing a frame, which dominates the short, fast runs.
"""

from __future__ import annotations

import argparse
import math
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from analysis.core import rundir
from analysis.core.cells import LEES_EDWARDS, WALLS

from . import config, params, study
from .config import load_config
from .progress import LOOP_RE

#: Serial gran/hooke throughput of disks between walls measured on the benchmark machine
#: [atom-steps/s] (docs/performance.md); pass --rate, or --calibrate, for another machine.
DEFAULT_RATE = 1.2e7
#: Per geometry: the throughput relative to :data:`DEFAULT_RATE` of the part of a step that
#: grows with the number of flow disks, and the seconds of a step that do not.  Between walls
#: a step costs in proportion to the disks (200 disks at 1.2e7 atom-steps/s in the quick
#: study's calibration); in the Lees-Edwards box a step has a fixed part that dominates the
#: 200-disk runs: measured 2.2e4 steps/s at 200 disks (4.3e6 atom-steps/s, robust_mu_high
#: calibrated on its own runs) and 6.4e3 at 2000 (1.3e7, the bulk plateau study), which
#: 1.36 x 1.2e7 atom-steps/s plus 34 us per step reproduce.
GEOMETRY_STEP = {WALLS: (1.0, 0.0), LEES_EDWARDS: (1.36, 3.4e-5)}
#: Serial throughput of each (contact law, dimension) relative to :data:`DEFAULT_RATE`'s 2D
#: linear springs, at the jammed end of each dimension: ``python benchmarks/benchmark.py
#: --sections laws`` (docs/performance.md, *Contact laws and dimensions*).
RELATIVE_RATE = {("hooke", 2): 1.0, ("hertz", 2): 0.52, ("hooke", 3): 0.53, ("hertz", 3): 0.33}
#: Atom-steps per unit of a Snakemake job priority (:func:`job_priorities`).
PRIORITY_UNIT = 1e6
#: The ``protocol`` of the runs the cost model covers (``meta.json``).
SHEAR_PROTOCOLS = ("steady", "sweep")
#: Decimals a run's nu is rounded to, so that the runs of one volume fraction group together
#: (the nu in meta.json carries the packing's roundoff, e.g. 0.799999999999998).
NU_DECIMALS = 6


@dataclass(frozen=True)
class Throughput:
    """How fast serial shear runs go on one core.

    A run's LAMMPS loop lasts ``atom_steps / rate(nu) + steps * s_per_step + frames * n_flow
    * s_per_disk_frame`` seconds.  Between the volume fractions of ``rate_by_nu`` the time
    per atom-step (``1 / rate``) is interpolated linearly; beyond them it is held at the
    nearest one.

    Attributes
    ----------
    rate_by_nu : dict
        {volume fraction: atom-steps per second} (atom-steps counted over the flow disks).
    s_per_disk_frame : float
        Seconds of dumping one frame, per flow disk (atoms and contacts) [s].
    s_per_step : float
        Seconds of a time step that do not grow with the number of disks [s].
    """

    rate_by_nu: dict
    s_per_disk_frame: float = 0.0
    s_per_step: float = 0.0

    @classmethod
    def uniform(cls, rate: float, s_per_step: float = 0.0) -> Throughput:
        """One rate [atom-steps/s] for every run and a per-step cost [s], frames free."""
        if not rate > 0:
            raise ValueError(f"rate must be > 0 atom-steps/s, got {rate}")
        if not s_per_step >= 0:
            raise ValueError(f"the per-step cost must be >= 0 s, got {s_per_step}")
        return cls({0.0: float(rate)}, s_per_step=float(s_per_step))

    def describe(self) -> str:
        """The throughput in words, for the estimate's line."""
        if len(self.rate_by_nu) > 1 or self.s_per_disk_frame:
            return "the calibrated rates"
        (rate,) = self.rate_by_nu.values()
        step = f" + {self.s_per_step * 1e6:.3g} us per step" if self.s_per_step else ""
        return f"{rate:.3g} atom-steps/s{step}"

    def seconds(self, costs: pd.DataFrame) -> pd.Series:
        """Loop seconds of each run of ``costs`` (:func:`run_costs`'s columns)."""
        nus = sorted(self.rate_by_nu)
        per_atom_step = np.interp(
            costs["nu"].to_numpy(float), nus, [1.0 / self.rate_by_nu[nu] for nu in nus]
        )
        frames = costs["frames"] * costs["n_flow"] * self.s_per_disk_frame
        steps = costs["atom_steps"] / costs["n_flow"]
        return costs["atom_steps"] * per_atom_step + steps * self.s_per_step + frames


def _seconds(costs: pd.DataFrame, rate: float | Throughput) -> pd.Series:
    """Loop seconds of each run, indexed by its path."""
    if isinstance(rate, Throughput):
        seconds = rate.seconds(costs)
    else:
        seconds = costs["atom_steps"] / rate
    return pd.Series(seconds.to_numpy(float), index=costs["path"])


def measured_runs(results: str | Path) -> pd.DataFrame:
    """The serial shear runs finished under ``results`` (a study's results directory).

    One row per run directory with a ``meta.json`` of a shear protocol
    (:data:`SHEAR_PROTOCOLS`), one rank, and a LAMMPS log: path (relative to
    ``results``), nu, v_wall, n_flow, frames, steps, atom_steps and loop_s, the LAMMPS
    loop time summed over the log's runs.  A resumed run's log holds the steps since the
    resume, and its frames are counted in proportion.
    """
    results = Path(results)
    if not results.is_dir():
        raise FileNotFoundError(f"no results directory {results}")
    rows = []
    for meta_path in sorted(results.rglob(rundir.META)):
        run_dir = meta_path.parent
        meta = rundir.read_meta(run_dir)
        log_path = run_dir / rundir.LOG
        if meta.get("protocol") not in SHEAR_PROTOCOLS or meta.get("ranks", 1) != 1:
            continue
        if not log_path.exists():
            continue
        loops = LOOP_RE.findall(log_path.read_text(errors="replace"))
        seconds = sum(float(loop[0]) for loop in loops)
        steps = sum(int(loop[2]) for loop in loops)
        if steps == 0 or seconds <= 0:
            continue
        rows.append(
            {
                "path": run_dir.relative_to(results).as_posix(),
                "nu": round(float(meta["nu"]), NU_DECIMALS),
                "v_wall": meta["v_wall"],
                "n_flow": meta["n_flow"],
                "frames": meta["n_frames"] * steps / meta["n_steps"],
                "steps": steps,
                "atom_steps": steps * meta["n_flow"],
                "loop_s": seconds,
            }
        )
    return pd.DataFrame(rows)


def calibrate(measured: pd.DataFrame) -> Throughput:
    """The :class:`Throughput` that fits measured runs (:func:`measured_runs`) best.

    Least squares in the relative error of every run's loop time, with one time per
    atom-step for each volume fraction and one frame cost for all.  When the runs cannot
    separate the two (every run dumps at the same interval) or the fitted frame cost is
    negative (noise), the frames are taken as free and each volume fraction gets the rate
    of its runs together (their atom-steps over their seconds).
    """
    if measured.empty:
        raise ValueError("no finished serial shear runs to calibrate the cost model on")
    nus = sorted(measured["nu"].unique())
    design = np.zeros((len(measured), len(nus) + 1))
    for row, nu in enumerate(measured["nu"]):
        design[row, nus.index(nu)] = measured["atom_steps"].iloc[row]
    design[:, -1] = measured["frames"] * measured["n_flow"]
    weighted = design / measured["loop_s"].to_numpy(float)[:, None]
    # unit columns: atom-steps (1e8) and disk-frames (1e4) apart, the rank test would see
    # roundoff in the small column as independence
    scale = np.linalg.norm(weighted, axis=0)
    if np.all(scale > 0) and np.linalg.matrix_rank(weighted / scale) == design.shape[1]:
        coef, *_ = np.linalg.lstsq(weighted / scale, np.ones(len(measured)), rcond=None)
        coef = coef / scale
        if coef[-1] >= 0 and np.all(coef[:-1] > 0):
            return Throughput({nu: 1.0 / c for nu, c in zip(nus, coef[:-1])}, float(coef[-1]))
    totals = measured.groupby("nu")[["atom_steps", "loop_s"]].sum()
    return Throughput((totals["atom_steps"] / totals["loop_s"]).to_dict())


def run_costs(cfg: dict) -> pd.DataFrame:
    """One row per shear run of a validated config: length in time, steps and atom-steps.

    The gap is the nominal one of the packing (``params.packing``), which the
    prepared packing matches to within the drawn disk sizes.
    """
    contact = config.contact_model(cfg)
    out = cfg["output"]
    rows = []
    plan = study.plan(cfg)
    # a response run continues its source run: one more link of the source's chain, sampled
    # at response.frames
    runs = [(run, run.previous, out["frames"]) for run in plan.shear_runs]
    runs += [(r, r.source, cfg["response"]["frames"]) for r in plan.responses]
    for run, previous, frames in runs:
        H = params.packing(cfg["system"], run.nu, cfg["dimension"]).H_nominal
        length = params.run_length(
            contact,
            run.v_wall,
            H,
            run.strain,
            run.max_time,
            frames,
            out["min_sample_tc"],
            run.min_time,
        )
        chain = previous or run  # a shear run: its ladder's first rung is the chain's name
        while chain.previous is not None:
            chain = chain.previous
        rows.append(
            {
                "path": run.path,
                "nu": run.nu,
                "v_wall": run.v_wall,
                "seed": run.seed,
                "start": "ladder" if previous is not None else "rest",
                "chain": chain.path,
                "previous": previous.path if previous is not None else None,
                "H": H,
                "strain": length.strain,
                "time": length.n_steps * contact.dt,
                "steps": length.n_steps,
                "atom_steps": length.n_steps * cfg["system"]["n_flow"],
                "n_flow": cfg["system"]["n_flow"],
                "frames": length.n_frames,
                "max_chunks": max_chunks(run),
            }
        )
    return pd.DataFrame(rows)


def max_chunks(run) -> int:
    """Chunks of strain a run may take: 1, or for a run with a power target as many of its
    ``strain`` as fit in its ``max_strain`` (:func:`simulation.runs.run_shear_spec`)."""
    if getattr(run, "power", None) is None:
        return 1
    return max(1, math.floor(run.max_strain / run.strain * (1.0 + 1e-9)))


def capped_costs(costs: pd.DataFrame) -> pd.DataFrame:
    """:func:`run_costs` with every run with a power target at its strain cap (the most a
    study may cost; the expected cost is that of one chunk each)."""
    k = costs["max_chunks"] if "max_chunks" in costs else 1
    return costs.assign(
        strain=costs["strain"] * k,
        time=costs["time"] * k,
        steps=costs["steps"] * k,
        atom_steps=costs["atom_steps"] * k,
        frames=costs["frames"] * k,
    )


def default_rate(cfg: dict) -> float:
    """:data:`DEFAULT_RATE` for the config's contact law and dimension (:data:`RELATIVE_RATE`)
    [atom-steps/s]."""
    return DEFAULT_RATE * RELATIVE_RATE[(cfg["contact"]["model"], cfg["dimension"])]


def default_throughput(cfg: dict, rate: float | None = None) -> Throughput:
    """The benchmark machine's :class:`Throughput` for the config's geometry
    (:data:`GEOMETRY_STEP`), contact law and dimension (:func:`default_rate`), or with the
    given walls ``rate`` [atom-steps/s] in place of :func:`default_rate`."""
    relative, s_per_step = GEOMETRY_STEP[cfg["geometry"]]
    walls_rate = default_rate(cfg) if rate is None else rate
    return Throughput.uniform(walls_rate * relative, s_per_step=s_per_step)


def summary(costs: pd.DataFrame, rate: float | Throughput = DEFAULT_RATE, cores: int = 2) -> dict:
    """Total core-seconds, the longest chain and a wall-time estimate on ``cores`` cores.

    ``rate`` is atom-steps per second for every run, or a :class:`Throughput`.
    """
    if costs.empty:
        return {"runs": 0, "core_seconds": 0.0, "longest_chain_s": 0.0, "wall_estimate_s": 0.0}
    seconds = _seconds(costs, rate)
    per_chain = seconds.groupby(costs.set_index("path")["chain"]).sum()
    total = float(seconds.sum())
    return {
        "runs": len(costs),
        "core_seconds": total,
        "longest_chain": per_chain.idxmax(),
        "longest_chain_s": float(per_chain.max()),
        "wall_estimate_s": max(total / cores, float(per_chain.max())),
    }


def estimate_text(
    costs: pd.DataFrame,
    rate: float | Throughput = DEFAULT_RATE,
    cores: int | None = 2,
    rate_text: str | None = None,
) -> str:
    """One line with the :func:`summary` of ``costs`` (:func:`run_costs` of a config): the
    core-minutes, the longest chain and the wall time on ``cores`` cores.

    The workflow prints it when a study starts (``cores`` None, as under a cluster
    executor: no wall time); ``rate_text`` names the rate (default: ``rate`` in
    atom-steps/s).
    """
    s = summary(costs, rate, cores or 1)
    if rate_text is None:
        throughput = Throughput.uniform(rate) if isinstance(rate, float | int) else rate
        rate_text = throughput.describe()
    wall = f"; at least {s['wall_estimate_s'] / 60:.1f} min on {cores} cores" if cores else ""
    text = (
        f"{s['runs']} shear runs, {s['core_seconds'] / 60:.1f} core-minutes at "
        f"{rate_text}; longest chain {s.get('longest_chain', '-')}: "
        f"{s['longest_chain_s'] / 60:.1f} min{wall} (shear runs only)"
    )
    if "max_chunks" in costs and (costs["max_chunks"] > 1).any():
        cap = summary(capped_costs(costs), rate, cores or 1)
        n = int((costs["max_chunks"] > 1).sum())
        cap_wall = (
            f", at least {cap['wall_estimate_s'] / 60:.1f} min on {cores} cores" if cores else ""
        )
        text += (
            f"; that is with one chunk of strain each (the least it costs); if all {n} runs with "
            f"a power target run to their max_strain: {cap['core_seconds'] / 60:.1f} "
            f"core-minutes{cap_wall}"
        )
    return text


def chain_seconds(costs: pd.DataFrame, rate: float | Throughput) -> pd.Series:
    """Seconds of each run and of the longest chain of runs that wait for it, by path.

    The critical path below a run: its own seconds plus the largest ``chain_seconds`` of
    the runs that start from its final state (a ladder's next slower rung).  ``rate`` as in
    :func:`summary`; with ``rate = 1`` the values are atom-steps.
    """
    seconds = _seconds(costs, rate)
    previous = costs.set_index("path")["previous"]
    below = {}
    for path in reversed(costs["path"].tolist()):  # a ladder lists its rungs fastest first
        below[path] = seconds[path] + max(
            (below[c] for c in previous.index[previous == path]), default=0.0
        )
    return pd.Series(below).reindex(costs["path"])


def job_priorities(cfg: dict) -> dict[str, float]:
    """Snakemake priority of every shear run, ramp and packing of a config, by run path.

    The priority is the work of the longest chain a run starts (:func:`chain_seconds`), in
    millions of atom-steps (:data:`PRIORITY_UNIT`), so that of the runs ready at a time the
    scheduler starts the one with the most work waiting behind it: a ladder's slow rungs
    then do not trail alone on one core at the end of a study while the other idles.  A
    ramp is a chain of one run.  A packing (``prepare/...``) gets the largest priority of
    the runs that start from it: Snakemake does not pass a job's priority on to the jobs it
    waits for, and a packing left at priority 0 would start only once no run is ready,
    holding back the chains it starts.  Atom-steps, not seconds, so that the order needs no
    measured rate.
    """
    plan = study.plan(cfg)
    costs = run_costs(cfg)
    out = {}
    if not costs.empty:
        out = (chain_seconds(costs, 1.0) / PRIORITY_UNIT).to_dict()
    contact = config.contact_model(cfg)
    n_flow, output = cfg["system"]["n_flow"], cfg["output"]
    for run in plan.ramps:
        H = params.packing(cfg["system"], run.nu_start, cfg["dimension"]).H_nominal
        time = study.ramp_time(cfg, run.v_wall)
        length = params.run_length(
            contact,
            run.v_wall,
            H,
            run.v_wall * time / H,
            time,
            output["frames"],
            output["min_sample_tc"],
        )
        out[run.path] = length.n_steps * n_flow / PRIORITY_UNIT
    starts = [(r.start_path, r.path) for r in plan.shear_runs if r.previous is None]
    starts += [(r.start_path, r.path) for r in plan.ramps]
    for packing, run_path in starts:
        out[packing] = max(out.get(packing, 0.0), out[run_path])
    return out


def makespan(
    costs: pd.DataFrame,
    rate: float | Throughput,
    cores: int,
    ranks: int = 1,
    speedup: float = 1.0,
) -> float:
    """Wall time of the shear runs on ``cores`` cores, each run on ``ranks`` ranks [s].

    A greedy list schedule, as a workflow manager would run the plan: whenever ``ranks``
    cores are free, the ready run with the longest remaining chain below it starts (a rung
    is ready once the next faster rung has finished).  ``speedup`` is the measured speed of a
    ``ranks``-rank run against a serial one.  The workflow hands Snakemake this order as job
    priorities (:func:`job_priorities`); Snakemake's own bookkeeping between jobs and the
    analysis jobs beside the runs come on top.
    """
    if costs.empty:
        return 0.0
    factor = speedup if ranks > 1 else 1.0
    seconds = _seconds(costs, rate) / factor
    below = (chain_seconds(costs, rate) / factor).to_dict()
    previous = costs.set_index("path")["previous"]
    lanes = max(1, cores // ranks)
    now, running, done = 0.0, [], set()
    waiting = set(costs["path"])
    while waiting or running:
        ready = [p for p in waiting if pd.isna(previous[p]) or previous[p] in done]
        for path in sorted(ready, key=below.get, reverse=True)[: lanes - len(running)]:
            waiting.discard(path)
            running.append((now + seconds[path], path))
        running.sort()
        now, finished = running.pop(0)
        done.add(finished)
    return now


def main(argv=None) -> None:
    """Print the cost table of a config file."""
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument(
        "config",
        nargs="+",
        help="study config (YAML), and overlays laid over it as --configfile lays them",
    )
    ap.add_argument(
        "--rate",
        type=float,
        default=None,
        help="LAMMPS throughput per core between walls [atom-steps/s] (default: the benchmark "
        "machine's for the config's contact law and dimension; the Lees-Edwards box scales it "
        "and adds its cost per step, GEOMETRY_STEP)",
    )

    ap.add_argument(
        "--calibrate",
        nargs="+",
        metavar="RESULTS",
        help="results directories of finished studies (e.g. results/quick): fit the rates "
        "per volume fraction and the frame cost to their serial shear runs (replaces --rate)",
    )
    ap.add_argument("--cores", type=int, default=2)
    ap.add_argument(
        "--mpi-speedup",
        type=float,
        default=None,
        help="measured speed of a 2-rank run against a serial one (docs/performance.md): "
        "also print the wall time with every run on 2 ranks",
    )
    args = ap.parse_args(argv)
    try:
        cfg = load_config(*args.config)
    except config.ConfigError as exc:  # one line naming the file or the key, no traceback
        print(f"simulation.cost: {exc}", file=sys.stderr)
        raise SystemExit(1) from None
    costs = run_costs(cfg)
    with pd.option_context("display.width", 200, "display.max_rows", 500):
        print(costs.drop(columns=["chain", "previous"]).to_string(index=False, float_format="%.4g"))
    throughput = default_throughput(cfg, args.rate)
    if args.calibrate:
        measured = pd.concat([measured_runs(r) for r in args.calibrate], ignore_index=True)
        throughput = calibrate(measured)
        print(f"\ncalibrated on {len(measured)} serial shear runs of {' '.join(args.calibrate)}:")
        for nu, rate in sorted(throughput.rate_by_nu.items()):
            print(f"  nu = {nu:g}: {rate:.3g} atom-steps/s")
        print(f"  a frame: {throughput.s_per_disk_frame:.3g} s per flow disk")
        model = throughput.seconds(measured)
        print(
            f"  their loops: {measured['loop_s'].sum() / 60:.1f} core-min measured, "
            f"{model.sum() / 60:.1f} modelled (largest misfit of a run: "
            f"{(model / measured['loop_s'] - 1).abs().max():.0%})"
        )
    print("\n" + estimate_text(costs, throughput, args.cores))
    serial = makespan(costs, throughput, args.cores)
    print(f"greedy schedule, serial runs: {serial / 60:.1f} min on {args.cores} cores")
    if args.mpi_speedup:
        parallel = makespan(costs, throughput, args.cores, ranks=2, speedup=args.mpi_speedup)
        print(
            f"greedy schedule, every run on 2 ranks ({args.mpi_speedup:g}x): "
            f"{parallel / 60:.1f} min on {args.cores} cores"
        )


if __name__ == "__main__":
    main()
