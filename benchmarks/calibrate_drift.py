"""Calibration of the drift test: false-positive rate and power on series with a known answer.

Two sets of series, each tested as :func:`analysis.stats.stationarity.drift_test` tests a run's
windows (OLS slope against an equally spaced strain, ``|t|`` against the calibrated critical
value at the default level, 0.27 %):

synthetic
    Stationary AR(1) series ``x_i = phi x_(i-1) + e_i`` of ``n`` windows with Gaussian or
    skewed (exponential minus its mean) innovations, from another random stream than the
    calibration's.  Without drift the share flagged is the false-positive rate; with a
    linear drift of the reported detectable size (the drift found with 80 % probability,
    ``power_factor`` times the median error under the null model) it is the power.  The
    test the project used before (the OLS error inflated by the statistical inefficiency g
    of the residuals, ``|t| > 3``) is shown beside it.
resampled runs
    The window series of long steady runs of the project (``--runs``: run directories
    with a ``cells.csv``, e.g. the field-free response continuations, 200+ windows each),
    resampled by the moving-block bootstrap (Kunsch 1989: blocks of ``--block`` consecutive
    windows drawn at random, so the short-range correlation of the real series is kept)
    into series of ``n`` windows; each real series' own lag-1 correlation is printed.

``python benchmarks/calibrate_drift.py`` prints the tables; ``--write docs/analysis.md``
replaces the page's block between ``<!-- begin generated: drift-calibration -->`` and
``<!-- end generated: drift-calibration -->``.
"""

from __future__ import annotations

import argparse
import math
import re
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from analysis.core import rundir, tables  # noqa: E402
from analysis.runpass import per_run, summary  # noqa: E402
from analysis.stats import drift_null, equilibration, stationarity  # noqa: E402

#: Windows per series, lag-1 correlations and noises of the synthetic set.
N_WINDOWS = (6, 8, 12, 24)
CORRELATIONS = (0.0, 0.3, 0.5, 0.7, 0.9)
#: Series per synthetic cell for the new test (the 0.27 % rate to +-0.04 %) and for the old.
N_SERIES = 20_000
N_SERIES_OLD = 2_000
#: Quantities of the resampled runs (the power quantities of the verdict).
QUANTITIES = ("U", "T_g")
BLOCK_MARK = "drift-calibration"


def flagged(y: np.ndarray, critical: float) -> np.ndarray:
    """Rows of ``y`` whose drift is significant at ``critical`` (the drift test, vectorised)."""
    slope, se = drift_null.ols_slope_and_error(y)
    return np.abs(slope) >= critical * se


def rates(y: np.ndarray, cal: drift_null.DriftCalibration) -> tuple[float, float]:
    """False-positive rate of the series ``y`` (no drift) and the power against the reported
    detectable drift: ``power_factor`` times the median error of these series (each series'
    own error would make it circular)."""
    _, se = drift_null.ols_slope_and_error(y)
    d = cal.power_factor * float(np.median(se))
    n = y.shape[1]
    return float(flagged(y, cal.critical_t).mean()), float(
        flagged(y + d * np.arange(n), cal.critical_t).mean()
    )


def old_flagged(y: np.ndarray, sigma: float = 3.0) -> np.ndarray:
    """The earlier test: OLS error inflated by g of the residuals, ``|t| >= sigma``."""
    n = y.shape[1]
    slope, se = drift_null.ols_slope_and_error(y)
    dx = np.arange(n) - (n - 1) / 2.0
    resid = y - y.mean(axis=1, keepdims=True) - slope[:, None] * dx
    g = np.array([equilibration.statistical_inefficiency(r) for r in resid])
    return np.abs(slope) >= sigma * se * np.sqrt(g)


def synthetic_table(max_correlation: float, alpha: float, seed: int = 1) -> list[str]:
    """Markdown rows of the synthetic set."""
    rng = np.random.default_rng(seed)
    rows = [
        "| n | lag-1 corr. | noise | false positives | earlier test | power at detectable |",
        "|---|---|---|---|---|---|",
    ]
    for n in N_WINDOWS:
        cal = drift_null.calibration(n, max_correlation, alpha)
        for phi in CORRELATIONS:
            for noise in drift_null.NOISES:
                y = drift_null.ar1_noise(n, phi, N_SERIES, noise, rng)
                fpr, power = rates(y, cal)
                old = old_flagged(y[:N_SERIES_OLD]).mean()
                rows.append(
                    f"| {n} | {phi:g} | {noise} | {100 * fpr:.2f} % | {100 * old:.1f} % "
                    f"| {100 * power:.0f} % |"
                )
    return rows


def window_series(run_dir: Path, window_frames: int | None) -> dict[str, np.ndarray]:
    """Analysed per-window U and T_g of a run, in time order: from its ``cells.csv``, or
    with ``window_frames`` from a new pass over its dumps with windows of that many frames."""
    if window_frames is None:
        cells = tables.read_table(run_dir / rundir.CELLS_TABLE)
    else:
        cells, _ = per_run.analyze_run(run_dir, {"window_frames": window_frames})
    ts = summary.system_timeseries(cells)
    if "transient" in ts:
        ts = ts[~ts["transient"].astype(bool)]
    strain_per_window = float(np.median(np.diff(ts["strain"])))
    return {q: ts[q].to_numpy(dtype=float) for q in QUANTITIES}, strain_per_window


def block_resample(x: np.ndarray, n: int, block: int, size: int, rng) -> np.ndarray:
    """``size`` series of ``n`` windows from consecutive blocks of ``x`` (moving blocks)."""
    starts = rng.integers(0, x.size - block + 1, size=(size, math.ceil(n / block)))
    idx = (starts[:, :, None] + np.arange(block)).reshape(size, -1)[:, :n]
    return x[idx]


def resampled_table(
    runs: list[Path],
    max_correlation: float,
    alpha: float,
    block: int,
    window_frames: int | None,
    seed: int = 2,
) -> list[str]:
    """Markdown rows of the resampled runs."""
    rng = np.random.default_rng(seed)
    rows = [
        "| run | windows | strain/window | quantity | lag-1 corr. | n | false positives "
        "| power at detectable |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for run in runs:
        series, strain_per_window = window_series(run, window_frames)
        for q, x in series.items():
            corr = stationarity.lag1_correlation(x - x.mean())
            for n in N_WINDOWS:
                cal = drift_null.calibration(n, max_correlation, alpha)
                fpr, power = rates(block_resample(x, n, block, N_SERIES // 4, rng), cal)
                rows.append(
                    f"| {'/'.join(run.parts[-5:])} | {x.size} | {strain_per_window:.2f} | {q} "
                    f"| {corr:.2f} | {n} "
                    f"| {100 * fpr:.2f} % | {100 * power:.0f} % |"
                )
    return rows


def write_block(page: Path, lines: list[str]) -> None:
    """Replace the generated block of ``page``."""
    text = page.read_text()
    pattern = re.compile(
        rf"(<!-- begin generated: {BLOCK_MARK} -->\n).*?(<!-- end generated: {BLOCK_MARK} -->)",
        re.S,
    )
    if not pattern.search(text):
        raise SystemExit(f"{page}: no block <!-- begin generated: {BLOCK_MARK} -->")
    page.write_text(pattern.sub(lambda m: m.group(1) + "\n".join(lines) + "\n" + m.group(2), text))


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--runs", nargs="*", type=Path, default=[], help="long steady runs")
    parser.add_argument("--block", type=int, default=4, help="windows per resampled block")
    parser.add_argument(
        "--window-frames", type=int, help="re-window the runs' dumps (default: their cells.csv)"
    )
    parser.add_argument("--write", type=Path, help="page whose generated block to replace")
    args = parser.parse_args(argv)
    phi = stationarity.DEFAULT_MAX_CORRELATION
    alpha = stationarity.DEFAULT_ALPHA
    lines = [
        f"`python benchmarks/calibrate_drift.py` (test level {100 * alpha:.2f} %, calibrated "
        f"up to lag-1 correlation {phi:g}, power {100 * stationarity.DEFAULT_POWER:.0f} %; "
        f"{N_SERIES} series per synthetic row, {N_SERIES_OLD} for the earlier test):",
        "",
        *synthetic_table(phi, alpha),
    ]
    if args.runs:
        lines += [
            "",
            f"Resampled steady runs (`--runs ... --block {args.block}"
            + (f" --window-frames {args.window_frames}" if args.window_frames else "")
            + f"`: moving blocks of {args.block} windows, "
            f"{N_SERIES // 4} series per row):",
            "",
            *resampled_table(args.runs, phi, alpha, args.block, args.window_frames),
        ]
    print("\n".join(lines))
    if args.write:
        write_block(args.write, lines)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
