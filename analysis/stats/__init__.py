"""Numerics that know nothing of runs: stationarity and its calibrated null model, fits of
shapes, verdicts, means over seeds and blocks, the ln v model, the band width, and the
estimators of the response temperatures (Einstein relation, Green-Kubo, kinetic).
"""
