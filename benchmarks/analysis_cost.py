#!/usr/bin/env python
"""Analysis cost against run length: python benchmarks/analysis_cost.py [--frames 100 500]

Makes one 300-disk run (nu = 0.83, v = 1, 20 tau) per requested frame count
(config/config.yaml with output.frames = N), then times the readers alone and
``tables.analyze_run`` (numpy and MDAnalysis back ends), and reports frames/s,
contacts/s, the tracemalloc peak during the analysis (to show memory does not
grow with frames), the peak RSS, and analysis time / LAMMPS time.
"""

from __future__ import annotations

import argparse
import json
import tempfile
import time
import tracemalloc
from pathlib import Path

from analysis import readers, rundir, tables
from simulation import config
from simulation import runs as stages

REPO = Path(__file__).resolve().parent.parent


def make_run(work: Path, frames: int) -> tuple[Path, float]:
    cfg = config.load_config(REPO / "config" / "config.yaml")
    cfg["system"].update(n_flow=300, wall_length=20.0)
    cfg["output"].update(frames=frames, min_sample_tc=1.0, checkpoints=0)
    pack = work / "pack083"
    if not (pack / rundir.META).exists():
        stages.prepare(cfg, 0.83, 1, pack)
    run = work / f"run{frames}"
    t0 = time.perf_counter()
    stages.shear(cfg, pack, run, v_wall=1.0, strain=100.0, max_time=20.0, protocol="steady")
    return run, time.perf_counter() - t0


def measure(run: Path, lammps_s: float, backend: str) -> dict:
    cfg = config.section_defaults("analysis")
    n_contacts = sum(cf.n_contacts for cf in readers.iter_contact_frames(run / "contacts.dump.gz"))
    t0 = time.perf_counter()
    n_frames = sum(1 for _ in readers.iter_atom_frames(run / "atoms.dump.gz", backend))
    atoms_s = time.perf_counter() - t0
    tracemalloc.start()
    tables.analyze_run(run, cfg, backend=backend)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    t0 = time.perf_counter()
    tables.analyze_run(run, cfg, backend=backend)
    analyze_s = time.perf_counter() - t0
    return {
        "frames": n_frames,
        "backend": backend,
        "contacts": n_contacts,
        "atoms_read_s": round(atoms_s, 3),
        "analyze_s": round(analyze_s, 3),
        "frames_per_s": round(n_frames / analyze_s),
        "contacts_per_s": round(n_contacts / analyze_s),
        "tracemalloc_peak_MB": round(peak / 2**20, 2),
        "lammps_s": round(lammps_s, 2),
        "analysis_over_lammps": round(analyze_s / lammps_s, 4),
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--frames", type=int, nargs="+", default=[100, 500])
    args = ap.parse_args()
    with tempfile.TemporaryDirectory(prefix="gt-analysis-cost-") as tmp:
        for frames in args.frames:
            run, lammps_s = make_run(Path(tmp), frames)
            for backend in ("numpy", "mdanalysis"):
                print(json.dumps(measure(run, lammps_s, backend)), flush=True)


if __name__ == "__main__":
    main()
