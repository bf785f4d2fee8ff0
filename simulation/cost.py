"""The cost model of a study: steps per run, before anything runs.

A shear run of strain ``s`` at wall speed ``v`` across a gap ``H`` lasts
``t = s H / v`` (within ``[min_time, max_time]``) and takes ``t / dt`` steps,
so its cost is ``n_flow * s * H / (v * dt)`` atom-steps: slow speeds and wide
gaps dominate.  A ladder is one chain of runs (each rung waits for the next
faster one), so the longest chain bounds the wall time from below however many
cores there are.  ``python -m simulation.cost config/paper.yaml`` prints the
table, the total, the longest chain and a greedy schedule of the runs on
``--cores`` (:func:`makespan`), also with every run on 2 MPI ranks when
``--mpi-speedup`` gives their measured speed; ``--rate`` is the measured LAMMPS
throughput in atom-steps per second per core (``docs/performance.md``).
"""

from __future__ import annotations

import argparse

import pandas as pd

from . import params, study
from .config import load_config

#: Serial gran/hooke throughput measured on the benchmark machine [atom-steps/s]
#: (docs/performance.md); pass --rate for another machine.
DEFAULT_RATE = 1.2e7


def run_costs(cfg: dict) -> pd.DataFrame:
    """One row per shear run of a validated config: length in time, steps and atom-steps.

    The gap is the nominal one of the packing (``params.packing``), which the
    prepared packing matches to within the drawn disk sizes.
    """
    contact = params.ContactModel.from_config(cfg["contact"])
    out = cfg["output"]
    rows = []
    for run in study.plan(cfg).shear_runs:
        H = params.packing(cfg["system"], run.nu).H_nominal
        length = params.run_length(
            contact,
            run.v_wall,
            H,
            run.strain,
            run.max_time,
            out["frames"],
            out["min_sample_tc"],
            run.min_time,
        )
        chain = run
        while chain.previous is not None:
            chain = chain.previous
        rows.append(
            {
                "path": run.path,
                "nu": run.nu,
                "v_wall": run.v_wall,
                "seed": run.seed,
                "start": run.start,
                "chain": chain.path,
                "previous": run.previous.path if run.previous else None,
                "H": H,
                "strain": length.strain,
                "time": length.n_steps * contact.dt,
                "steps": length.n_steps,
                "atom_steps": length.n_steps * cfg["system"]["n_flow"],
            }
        )
    return pd.DataFrame(rows)


def summary(costs: pd.DataFrame, rate: float = DEFAULT_RATE, cores: int = 2) -> dict:
    """Total core-seconds, the longest chain and a wall-time estimate on ``cores`` cores."""
    if costs.empty:
        return {"runs": 0, "core_seconds": 0.0, "longest_chain_s": 0.0, "wall_estimate_s": 0.0}
    per_chain = costs.groupby("chain")["atom_steps"].sum() / rate
    total = float(costs["atom_steps"].sum() / rate)
    return {
        "runs": len(costs),
        "core_seconds": total,
        "longest_chain": per_chain.idxmax(),
        "longest_chain_s": float(per_chain.max()),
        "wall_estimate_s": max(total / cores, float(per_chain.max())),
    }


def makespan(costs: pd.DataFrame, rate: float, cores: int, ranks: int = 1, speedup: float = 1.0):
    """Wall time of the shear runs on ``cores`` cores, each run on ``ranks`` ranks [s].

    A greedy list schedule, as a workflow manager would run the plan: whenever ``ranks``
    cores are free, the ready run with the longest remaining chain below it starts (a rung
    is ready once the next faster rung has finished).  ``speedup`` is the measured speed of a
    ``ranks``-rank run against a serial one.  This ordering is the best a greedy scheduler
    does; Snakemake, which does not look at chain lengths, can only be slower.
    """
    if costs.empty:
        return 0.0
    seconds = costs.set_index("path")["atom_steps"] / rate / (speedup if ranks > 1 else 1.0)
    previous = costs.set_index("path")["previous"]
    below = {}  # wall time of a run and every run that waits for it (its chain's rest)
    for path in reversed(costs["path"].tolist()):  # a ladder lists its rungs fastest first
        below[path] = seconds[path] + max(
            (below[c] for c in previous.index[previous == path]), default=0.0
        )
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
    ap.add_argument("config", help="study config (YAML)")
    ap.add_argument(
        "--rate", type=float, default=DEFAULT_RATE, help="LAMMPS throughput per core [atom-steps/s]"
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
    costs = run_costs(load_config(args.config))
    with pd.option_context("display.width", 200, "display.max_rows", 500):
        print(costs.drop(columns=["chain", "previous"]).to_string(index=False, float_format="%.4g"))
    s = summary(costs, args.rate, args.cores)
    print(
        f"\n{s['runs']} shear runs, {s['core_seconds'] / 60:.1f} core-minutes at "
        f"{args.rate:.3g} atom-steps/s; longest chain {s.get('longest_chain', '-')}: "
        f"{s['longest_chain_s'] / 60:.1f} min; at least {s['wall_estimate_s'] / 60:.1f} min "
        f"on {args.cores} cores (shear runs only)"
    )
    serial = makespan(costs, args.rate, args.cores)
    print(f"greedy schedule, serial runs: {serial / 60:.1f} min on {args.cores} cores")
    if args.mpi_speedup:
        parallel = makespan(costs, args.rate, args.cores, ranks=2, speedup=args.mpi_speedup)
        print(
            f"greedy schedule, every run on 2 ranks ({args.mpi_speedup:g}x): "
            f"{parallel / 60:.1f} min on {args.cores} cores"
        )


if __name__ == "__main__":
    main()
