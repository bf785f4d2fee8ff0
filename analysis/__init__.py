"""granular-temperature analysis: post-processing of finished runs (after Kondic & Behringer).

It reads dumps and ``meta.json`` only; it starts no process, parses no YAML and reads no
schema (run control is the sibling package :mod:`simulation`).

Subpackages, one per layer, from the top (a module imports from its own subpackage and those
below it, never from above: the import-linter contracts of ``pyproject.toml``,
docs/analysis.md *Layers*):

- :mod:`analysis.figures`: the study figures by family, each registered with the tables it
  is drawn from; snapshots and the animation; figure files; figures across studies;
- :mod:`analysis.study`: a study's tables across runs, sweep fits, claims and verdicts,
  robustness, the effective temperatures compared, the report's generated blocks;
- :mod:`analysis.runpass`: the one pass over a run (:mod:`analysis.runpass.stream`) and its
  observers; the workflow's per-run analysis (:mod:`analysis.runpass.per_run`);
- :mod:`analysis.frame`: the physics of one frame (contacts, mechanics, stress, energies,
  the energy budget, the heat flux, the gap);
- :mod:`analysis.dumps`: reading and pairing a run's LAMMPS dumps;
- :mod:`analysis.core`: a run's files and definitions (the run directory, ``meta.json``
  typed, the settings, the table format, the cell grid, the contact law, the dimension);
- :mod:`analysis.stats`: numerics that know nothing of runs (stationarity, fits, verdicts,
  the response-temperature estimators).

The ``__init__`` modules import nothing, so a script depends on the modules it uses alone.
"""
