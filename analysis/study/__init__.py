"""A study: tables across runs, sweeps and their fits, claims and verdicts, robustness,
the effective temperatures compared, and the reproduction report's generated blocks.
"""
