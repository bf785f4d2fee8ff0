"""The generated blocks of the reproduction report: its numbers written from shipped tables.

A block in a Markdown document is the text between two markers::

    <!-- generated: lnv studies=docs/results/robust_viscous,docs/results/robust_spring -->
    ...
    <!-- end generated -->

Its text is what the function :data:`KINDS` names for its kind returns from the study tables
it names (``results/<study>`` or ``docs/results/<study>`` directories, relative to the
project root; several separated by commas).  The narrative around the blocks is written by
hand; the numbers in the blocks never are.  ``python -m analysis.study.report_blocks
docs/reproduction.md`` rewrites every block, ``--check`` lists the blocks that differ from
what the tables give and exits 1 (``tests/test_report_blocks.py`` runs it on the shipped
tables).

Kinds:

- ``robustness`` (``baseline``, ``variants``): each variant against the baseline at equal
  inertial number, ratio ± error per observable
  (:func:`analysis.study.robustness.compare_at_equal_I`)
  and the verdict on "only details";
- ``lnv`` (``studies``): the ln v model comparison of each study's slow end
  (:func:`analysis.study.claim_tests.lnv_law_test`);
- ``temperatures`` (``study``): every temperature at the same state points in units of
  ``P d_m^2`` (``temperature_comparison.csv``);
- ``einstein_linear`` (``study``): the Einstein relation in its linear regime
  (``einstein_linear.csv``);
- ``temperature_agreement`` (``study``): each temperature over the Green-Kubo one at every
  state point, with the verdict on their agreement
  (:func:`analysis.study.temperature_agreement.agreement`);
- ``temperature_scaling`` (``study``): the exponents of each temperature against I and P
  per volume fraction (:func:`analysis.study.temperature_agreement.scaling`).
"""

from __future__ import annotations

import argparse
import math
import re
import sys
from pathlib import Path
from typing import Callable

from ..core.tables import read_table
from . import robustness, temperature_agreement
from .claim_tests import lnv_law_test
from .studytables import StudyTables

#: The opening marker of a block: its kind and its ``key=value`` arguments.
BEGIN = re.compile(r"^<!-- generated: (?P<kind>[\w-]+)(?P<args>(?: [\w]+=[^ ]+)*) -->$")
#: The closing marker.
END = "<!-- end generated -->"
#: Significant digits of an error (the value is rounded to the same decimal place).
ERROR_DIGITS = 2


def format_value(value: float, error: float = math.nan) -> str:
    """``value ± error`` rounded to :data:`ERROR_DIGITS` significant digits of the error
    (``(1.2 ± 0.3)e-4`` where the larger of the two is below 1e-3 or at least 1e4); the value
    alone to two digits without an error; ``–`` for a missing value."""
    if value is None or not math.isfinite(value):
        return "–"
    if error is None or not math.isfinite(error) or error <= 0:
        return f"{value:.2g}"
    # the scale of the larger of the two: a value lost in its error is written at the error's
    size = max(abs(value), error)
    scale = math.floor(math.log10(size))
    if scale < -3 or scale >= 4:
        mantissa = format_value(value / 10**scale, error / 10**scale)
        return f"({mantissa})e{scale}"
    decimals = max(0, ERROR_DIGITS - 1 - math.floor(math.log10(error)))
    text = f"{value:.{decimals}f}"
    if float(text) == 0.0:
        text = text.lstrip("-")  # no "-0.00"
    return f"{text} ± {error:.{decimals}f}"


def markdown(rows: list[dict]) -> str:
    """A Markdown table of ``rows`` (dicts with the same keys, in order), or a line saying
    there is none."""
    if not rows:
        return "(no rows)\n"
    cols = list(rows[0])
    lines = ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    lines += ["| " + " | ".join(str(r[c]) for c in cols) + " |" for r in rows]
    return "\n".join(lines) + "\n"


def _combined_verdict(verdicts: dict[str, str]) -> str:
    """One verdict if the observables share it, else each one's."""
    distinct = set(verdicts.values())
    if len(distinct) == 1:
        return distinct.pop()
    return "; ".join(f"{q}: {v}" for q, v in verdicts.items())


#: The observables whose verdicts decide a robustness row (the quasi-static energies in
#: units of P d_m^2); the others are shown with their ratios.
ROBUSTNESS_DECIDING = ("U/(P d^2)", "T_g/(P d^2)")


def robustness_block(root: Path, baseline: str, variants: str, at: str = "I") -> str:
    """Per variant and point: the ratio variant/baseline of each observable and the verdict
    of :data:`ROBUSTNESS_DECIDING`.  ``at=I`` (the default) compares at the variant's
    inertial number, the baseline interpolated in log I
    (:func:`analysis.study.robustness.compare_at_equal_I`, the observables of
    :data:`analysis.study.robustness.AT_EQUAL_I`); ``at=v`` at the same speed
    (:func:`analysis.study.robustness.compare`, with I and P among the observables), for
    variants whose I lies outside the baseline's.  A variant with no point to compare has
    no row."""
    if at not in ("I", "v"):
        raise ValueError(f"robustness block: at must be I or v, got {at!r}")
    base = StudyTables(root / baseline)
    rows = []
    for path in variants.split(","):
        variant = StudyTables(root / path)
        if at == "I":
            table, keys = robustness.compare_at_equal_I(variant, base), ["v_wall", "I"]
            observables = robustness.AT_EQUAL_I
        else:
            table, keys = robustness.compare(variant, base), ["nu", "v_wall"]
            observables = tuple(robustness.OBSERVABLES)
        if table.empty:
            continue
        for point, grp in table.groupby(keys, sort=False):
            by = grp.set_index("observable")
            row = {"variant": variant.name}
            if at == "I":
                row |= {"v": f"{point[0]:g}", "I": f"{point[1]:.2g}"}
            else:
                row |= {"ν": f"{point[0]:.3g}", "v": f"{point[1]:g}"}
            for q in observables:
                row[q] = (
                    format_value(by.loc[q, "ratio"], by.loc[q, "ratio_err"])
                    if q in by.index
                    else "–"
                )
            row["verdict"] = _combined_verdict(
                {q: by.loc[q, "verdict"] for q in ROBUSTNESS_DECIDING if q in by.index}
            )
            rows.append(row)
    return markdown(rows)


def crossover_block(root: Path, baseline: str, variants: str) -> str:
    """Per variant and ramp speed: the crossover nu_c of both (seed means), the shift and
    the verdict (:func:`analysis.study.robustness.compare_crossover`).  A variant without a
    ramp at one of the baseline's speeds has no row there."""
    base = StudyTables(root / baseline)
    rows = []
    for path in variants.split(","):
        for _, r in robustness.compare_crossover(StudyTables(root / path), base).iterrows():
            rows.append(
                {
                    "variant": r["study"],
                    "v": f"{r['v_wall']:g}",
                    "seeds": f"{r['seeds']} / {r['seeds_base']}",
                    "ν_c": format_value(r["nu_c"], r["nu_c_err"]),
                    "ν_c baseline": format_value(r["nu_c_base"], r["nu_c_base_err"]),
                    "shift": format_value(r["shift"], r["shift_err"]),
                    "verdict": r["verdict"],
                }
            )
    return markdown(rows)


def lnv_block(root: Path, studies: str) -> str:
    """Per study and quantity (U, T_g): the ln v slope over the slow end, the p-values of the
    single line and of the line that levels off, its break speed and the verdict."""
    rows = []
    for path in studies.split(","):
        study = StudyTables(root / path)
        for _, r in lnv_law_test(study).iterrows():
            rows.append(
                {
                    "study": study.name,
                    "quantity": r["quantity"],
                    "v": f"{r['v_min']:g}-{r['v_max']:g}",
                    "speeds": int(r["speeds"]),
                    "slope d/d ln v": format_value(r["slope"], r["slope_err"]),
                    "p (one line)": format_value(r["p_line"]),
                    "p (rising)": format_value(r["p_rising"]),
                    "p (levels off)": format_value(r["p_broken"]),
                    "v_b": format_value(r["v_break"]),
                    "ln v law": r["verdict"],
                }
            )
    return markdown(rows)


#: The members of ``temperature_comparison.csv``, in the order of the block's columns.
TEMPERATURE_MEMBERS = (
    ("T_k", "T_k"),
    ("T_g", "T_g"),
    ("T_m", "T_m"),
    ("T_ER_all", "T_ER (all)"),
    ("T_ER_light", "T_ER (light)"),
    ("T_ER_heavy", "T_ER (heavy)"),
    ("T_GK", "T_GK"),
    ("T_rho", "T_ρ"),
)


def temperatures_block(root: Path, study: str) -> str:
    """Per state point of the study: P and every temperature in units of ``P d_m^2``
    (``temperature_comparison.csv``; ``–`` where a member is not measured or not in its
    linear regime; T_GK flagged where its plateau is not resolved)."""
    table = read_table(root / study / "tables" / "temperature_comparison.csv")
    rows = []
    for _, r in table.iterrows():
        row = {
            "ν": f"{r['nu']:.3g}",
            "v": f"{r['v_wall']:g}",
            "I": f"{r['I']:.2g}",
            "seeds": int(r["n_seeds"]),
            "P": format_value(r["P"], r["P_err"]),
        }
        for column, label in TEMPERATURE_MEMBERS:
            text = format_value(r[f"{column}_over_P"], r[f"{column}_over_P_err"])
            if column == "T_GK" and text != "–" and not bool(r["gk_resolved"]):
                text += " (plateau not resolved)"
            row[f"{label}/(P d²)"] = text
        rows.append(row)
    return markdown(rows)


def einstein_linear_block(root: Path, study: str) -> str:
    """Per state point and tracer species: D_0, μ, the two linear-response p-values and
    T_ER in units of ``P d_m^2`` and of T_g (``einstein_linear.csv``)."""
    table = read_table(root / study / "tables" / "einstein_linear.csv")
    rows = []
    for _, r in table.iterrows():
        rows.append(
            {
                "ν": f"{r['nu']:.3g}",
                "v": f"{r['v_wall']:g}",
                "species": r["species"],
                "D_0 [d_m²/τ]": format_value(r["D_0"], r["D_0_err"]),
                "μ [τ/m_d]": format_value(r["mu"], r["mu_err"]),
                "p (μ one value)": format_value(r["p_mu"]),
                "p (D = D_0)": format_value(r["p_D"]),
                "status": r["status"],
                "T_ER/(P d²)": format_value(r["T_ER_over_P"], r["T_ER_over_P_err"]),
                "T_ER/T_g": format_value(r["T_ER"] / r["T_g"]),
            }
        )
    return markdown(rows)


def _member_label(column: str) -> str:
    return dict(TEMPERATURE_MEMBERS).get(column, column)


def temperature_agreement_block(root: Path, study: str) -> str:
    """Per state point: each temperature over T_GK (ratio ± error) and the verdict on "the
    two agree" (within a factor 1.25, against a factor 2 or more)."""
    table = read_table(root / study / "tables" / "temperature_comparison.csv")
    ratios = temperature_agreement.agreement(table)
    rows = []
    for (nu, v), grp in ratios.groupby(["nu", "v_wall"], sort=False):
        by = grp.set_index("member")
        row = {"ν": f"{nu:.3g}", "v": f"{v:g}", "I": f"{grp['I'].iloc[0]:.2g}"}
        for member in temperature_agreement.COMPARED:
            label = f"{_member_label(member)}/T_GK"
            row[label] = (
                f"{format_value(by.loc[member, 'ratio'], by.loc[member, 'ratio_err'])} "
                f"({by.loc[member, 'verdict']})"
                if member in by.index
                else "–"
            )
        rows.append(row)
    return markdown(rows)


def temperature_scaling_block(root: Path, study: str) -> str:
    """Per volume fraction and temperature: the exponent of T/(P d_m^2) against I and of T
    against P (weighted least squares in log-log over the state points)."""
    table = read_table(root / study / "tables" / "temperature_comparison.csv")
    rows = []
    for _, r in temperature_agreement.scaling(table).iterrows():
        rows.append(
            {
                "ν": f"{r['nu']:.3g}",
                "temperature": _member_label(r["member"]),
                "points": int(r["points"]),
                "I": f"{r['I_min']:.2g}-{r['I_max']:.2g}",
                "T/(P d²) ∝ I^x: x": format_value(r["exp_I"], r["exp_I_err"]),
                "T ∝ P^y: y": format_value(r["exp_P"], r["exp_P_err"]),
            }
        )
    return markdown(rows)


#: Each kind of block and the function writing it (keyword arguments: the marker's).
KINDS: dict[str, Callable[..., str]] = {
    "robustness": robustness_block,
    "crossover": crossover_block,
    "lnv": lnv_block,
    "temperatures": temperatures_block,
    "einstein_linear": einstein_linear_block,
    "temperature_agreement": temperature_agreement_block,
    "temperature_scaling": temperature_scaling_block,
}


def render(text: str, root: Path) -> tuple[str, list[str]]:
    """``text`` with every block regenerated, and the opening markers of the blocks whose
    text changed.

    Raises
    ------
    ValueError
        On an unknown kind, a block without its closing marker, or arguments its kind does
        not take (the message names the line).
    """
    lines = text.split("\n")
    out: list[str] = []
    changed: list[str] = []
    i = 0
    while i < len(lines):
        line = lines[i]
        out.append(line)
        match = BEGIN.match(line)
        i += 1
        if not match:
            continue
        kind = match["kind"]
        if kind not in KINDS:
            raise ValueError(f"line {i}: unknown block kind {kind!r} (known: {sorted(KINDS)})")
        args = dict(a.split("=", 1) for a in match["args"].split())
        try:
            end = lines.index(END, i)
        except ValueError:
            raise ValueError(f"line {i}: block {kind!r} has no closing {END!r}") from None
        try:
            new = KINDS[kind](root, **args).rstrip("\n").split("\n")
        except TypeError as exc:
            raise ValueError(f"line {i}: block {kind!r}: {exc}") from None
        if new != lines[i:end]:
            changed.append(line)
        out += new + [END]
        i = end + 1
    return "\n".join(out), changed


def main(argv: list[str] | None = None) -> int:
    """``python -m analysis.study.report_blocks DOC [--check] [--root DIR]``."""
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("document", type=Path, help="Markdown file with generated blocks")
    ap.add_argument("--check", action="store_true", help="only report blocks that differ")
    ap.add_argument("--root", type=Path, default=Path("."), help="project root (default: .)")
    args = ap.parse_args(argv)
    text, changed = render(args.document.read_text(), args.root)
    if args.check:
        for marker in changed:
            print(f"{args.document}: out of date: {marker}")
        return 1 if changed else 0
    if changed:
        args.document.write_text(text)
    print(f"{args.document}: {len(changed)} block(s) rewritten")
    return 0


if __name__ == "__main__":
    sys.exit(main())
