"""granular-temperature: LAMMPS-driven study of elastic energy, energy fluctuations and
temperature in sheared dense 2D granular packings (after Kondic & Behringer).

Modules: ``params`` (every derived number), ``config`` (schema validation), ``runs`` and
``lammps_runner`` (the LAMMPS stages), ``checkpoints`` (resume), ``readers``, ``contacts``,
``cells``, ``energies``, ``tables`` (per-run analysis), ``thermo`` (sweep fits, c_v, T_m),
``distributions``, ``estimates``, ``aggregate``, ``figures``, ``reproduction``, ``study``.
"""
