"""The one pass over a run: the stream of frames and windows with its observers, and the
workflow's per-run analysis (:mod:`analysis.runpass.per_run`); draws nothing.
"""
