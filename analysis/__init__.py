"""granular-temperature analysis: post-processing of finished runs (after Kondic & Behringer).

It reads dumps and ``meta.json`` only; it starts no process, parses no YAML and reads no
schema (run control is the sibling package :mod:`simulation`).

Modules: ``rundir`` (the run-directory contract, the atomic writer), ``settings`` (analysis
settings and defaults), ``readers``, ``contacts``, ``cells``, ``energies``, ``tables``
(per-run analysis), ``stationarity`` (steady-state test), ``thermo`` (sweep fits, c_v, T_m),
``distributions``, ``estimates``, ``aggregate``, ``figures``, ``reproduction``.
"""
