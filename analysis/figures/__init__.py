"""The figures of a study, drawn from its aggregate tables (matplotlib, no pyplot).

Each figure function takes tidy DataFrames (as the workflow's aggregate rules write them) and
returns a :class:`matplotlib.figure.Figure`; :func:`analysis.figures.figure_files.save` writes it.
Energies are per particle in ``m_d (d_m/tau)^2``; Figs. 1 and 2 scale them by ``v^2`` as the
paper does (the mean disk mass is 1, so the paper's further scaling by the mean mass is
implicit).  The figures are plain ``Figure`` objects: importing these modules sets no
backend and registers nothing with pyplot, so a notebook's matplotlib setup is left alone.
The tables of 3D runs (spheres) have the same columns, so every figure draws them alike.

By family, one module each: :mod:`.paper` (the paper's Figs. 1-4 and the band width),
:mod:`.distributions`, :mod:`.flow` (E_e/T_k against R_E, the rheology, the
inertial-number scaling, the heat profiles) and :mod:`.temperatures` (the effective
temperatures); :mod:`.common` holds what they share.  Each study figure declares its tables
with :func:`.registry.study_figure`; :data:`.study_figures.STUDY_FIGURES` lists them.
This ``__init__`` imports nothing, so that a script using one module (the snapshots, the
file writer) depends on that module alone (the workflow's rerun digests).
"""
