"""Run control of the granular-temperature workflow: config and schema, the parameter model,
the run plan, the LAMMPS stages, checkpoints and provenance digests.

It drives LAMMPS and may import :mod:`analysis` (the run-directory contract, the dump
scanner); :mod:`analysis` never imports it.

Modules: ``config`` (schema validation), ``params`` (every derived number), ``study`` (the
run plan), ``runs`` (prepare, shear, ramp), ``lammps_runner``, ``checkpoints`` (resume),
``provenance`` (what an edit reruns), ``cost`` (steps per run), ``rulelog``,
``reproduce`` (command line of the reproduction report).
"""
