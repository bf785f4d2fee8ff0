"""granular-temperature analysis: post-processing of finished runs (after Kondic & Behringer).

It reads dumps and ``meta.json`` only; it starts no process, parses no YAML and reads no
schema (run control is the sibling package :mod:`simulation`).

Modules: ``rundir`` (the run-directory contract, the atomic writer), ``settings`` (analysis
settings and defaults), ``readers``, ``contacts``, ``cells``, ``energies``, ``mechanics``
(contact forces, relative velocities, dissipated power), ``stress`` (stress tensor, wall
loads, contact virial), ``budget`` (energy budget), ``heat`` (flux of fluctuation energy),
``tables`` (per-run analysis), ``stationarity`` (steady-state test), ``thermo`` (sweep fits,
c_v, T_m), ``distributions``, ``estimates``, ``aggregate``, ``figures``, ``profiles``
(strip profiles from the dumps), ``snapshot`` (packing and force-chain pictures),
``reproduction``.
"""
