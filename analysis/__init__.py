"""granular-temperature analysis: post-processing of finished runs (after Kondic & Behringer).

It reads dumps and ``meta.json`` only; it starts no process, parses no YAML and reads no
schema (run control is the sibling package :mod:`simulation`).

Modules, by layer (a module imports from its own layer and those below it, never from
above: the import-linter contracts of ``pyproject.toml``, docs/analysis.md *Layers*):

- pictures: the subpackage ``figures`` (one module per family of study figures, each
  registered with the tables it is drawn from), ``across``, ``snapshot`` (packing and
  force-chain pictures), ``figure_files``;
- a study: ``report_blocks`` (the report's generated tables), ``reproduction``, ``claims``,
  ``robustness``, ``aggregate``, ``distributions``, ``effective`` (T_ER against T_k, T_g,
  T_m), ``einstein_linear`` (T_ER in its linear regime), ``temperature_comparison`` (every
  temperature at the same states), ``thermo`` (sweep fits, c_v, T_m),
  ``density_fluctuations`` (T_rho from sub-box counts), ``studytables``;
- the one pass over a run: ``runpass`` (every observer: the workflow's analysis of a run),
  ``summary`` (the system row), ``windows`` (the cell-window table), ``histograms``,
  ``fluctuations``, ``profiles``, ``snapshot_data``, ``tracers`` (the Einstein-relation
  displacements), ``stream`` (frames, windows, ``run_pass`` and its observers);
- one frame: ``budget``, ``heat``, ``stress``, ``mechanics``, ``contacts``, ``gap`` (the
  gap and the flow's area), ``energies``;
- the dumps: ``readers``;
- a run's files: ``runmeta`` (``RunMeta``, a run's meta.json typed; ``RunLayout``, its cells
  and windows), ``cells``, ``settings``, ``tables`` (the CSV format), ``rundir`` (the
  run-directory contract, the atomic writer), ``contact_law``;
- numerics: ``stationarity``, ``drift_null``, ``estimates`` (R_E), ``band``, ``shapes``,
  ``einstein`` (Einstein-relation estimators), ``displacements`` (tracer displacements by
  block of origins), ``means`` (means over seeds and blocks, the linear-response test),
  ``kinetic`` (the species' kinetic temperatures), ``green_kubo``, ``lnv_model``,
  ``verdicts``, ``dimension`` (disks and spheres: inertia, grain measures).
"""
