"""granular-temperature analysis: post-processing of finished runs (after Kondic & Behringer).

It reads dumps and ``meta.json`` only; it starts no process, parses no YAML and reads no
schema (run control is the sibling package :mod:`simulation`).

Modules, by job:

- a run's files: ``rundir`` (the run-directory contract, the atomic writer), ``runmeta``
  (``RunMeta``, a run's meta.json typed; ``RunLayout``, its cells and windows), ``settings``
  (analysis settings and defaults), ``readers`` (dump parsing), ``tables`` (the CSV format),
  ``dimension`` (disks of 2D runs and spheres of 3D runs: inertia, grain measures);
- per frame: ``contacts``, ``contact_law`` (elastic force and energy of linear springs and
  Hertz contacts), ``cells``, ``energies``, ``mechanics`` (contact forces, relative
  velocities, dissipated power), ``stress`` (stress tensor, wall loads, contact virial),
  ``budget`` (energy budget), ``heat`` (flux of fluctuation energy);
- the one pass over a run: ``stream`` (frames, windows, ``run_pass`` and its observers),
  ``windows`` (the cell-window table), ``summary`` (the system row), ``histograms`` (energy
  histograms), ``fluctuations`` (velocity and force histograms), ``profiles`` (velocity
  profile, gap profiles), ``snapshot_data`` (the frames a snapshot draws), ``tracers`` (the
  Einstein-relation displacements), ``runpass`` (every observer: the workflow's analysis of
  a run);
- a study: ``stationarity`` (steady-state test), ``thermo`` (sweep fits, c_v, T_m),
  ``estimates`` (R_E), ``aggregate``, ``distributions``, ``shapes`` (distribution shapes),
  ``displacements`` (tracer displacements by block of origins), ``einstein``
  (Einstein-relation estimators), ``kinetic`` (the species' kinetic temperatures),
  ``means`` (means over seeds and blocks, the linear-response test), ``effective`` (T_ER against T_k, T_g, T_m),
  ``einstein_linear`` (T_ER in its linear regime), ``green_kubo`` (T_GK of a stress series),
  ``density_fluctuations`` (T_rho from sub-box counts), ``temperature_comparison`` (every
  temperature at the same states), ``drift_null``, ``lnv_model``, ``verdicts``,
  ``robustness``, ``studytables``, ``claims``, ``reproduction``;
- pictures: the subpackage ``figures`` (one module per family of study figures, each
  figure registered with the tables it is drawn from), ``figure_files``, ``snapshot``
  (packing and force-chain pictures).
"""
