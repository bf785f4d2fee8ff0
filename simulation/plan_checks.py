"""The checks that need the whole study: the planned runs, before any job starts.

The schema checks each value and :mod:`simulation.config` the relations between a few of
them (a gap too narrow for a few disks is refused there, with the packings); what is left
can only be seen on the plan (:func:`simulation.study.plan`): two runs that would share a
directory (values equal at the run paths' six significant digits included), runs too short
for one analysis window or for the response's longest lag, a response with nothing to
continue, ramp bins outside the ramp.  Every refusal is a
:class:`~simulation.config.ConfigError` naming the key.
"""

from __future__ import annotations

from collections import Counter

from analysis.core import cells

from . import study

#: Fewest mean-disk diameters the gap (the box height in bulk shear) must span
#: (checked with the packings, :func:`simulation.config.validate`).
MIN_GAP_DIAMETERS = 4.0


def _duplicates(values) -> list:
    """Values that appear more than once once written as in a run path (:func:`study.fmt`)."""
    counts = Counter(study.fmt(v) for v in values)
    return sorted(k for k, n in counts.items() if n > 1)


def check_lists(cfg: dict, error) -> None:
    """Lists whose entries name runs: no two may give the same run path."""
    lists = [("seeds", cfg["seeds"]), ("steady.nu", cfg["steady"]["nu"])]
    for i, sw in enumerate(cfg["sweeps"]):
        lists.append((f"sweeps.{i}.v_wall", sw["v_wall"]))
        if "seeds" in sw:
            lists.append((f"sweeps.{i}.seeds", sw["seeds"]))
    if cfg["response"]["enabled"]:
        lists.append(("response.force", cfg["response"]["force"]))
    if cfg["ramp"]["enabled"]:
        lists.append(("ramp.v_wall", study.ramp_speeds(cfg)))
    for key, values in lists:
        same = _duplicates(values)
        if same:
            raise error(
                f"{key}: values must differ in the run paths' six significant digits; "
                f"{', '.join(same)} appear(s) more than once in {values}"
            )


def check_paths(plan: study.Plan, error) -> None:
    """No two planned runs in one directory (two sweeps at one nu sharing a speed, ...)."""
    runs = [*plan.shear_runs, *plan.ramps, *plan.responses]
    counts = Counter(r.path for r in runs)
    same = sorted(p for p, n in counts.items() if n > 1)
    if same:
        raise error(
            f"sweeps: two runs would share the directory {same[0]} (two sweeps at one nu with "
            "a common speed and seed, or a sweep repeating the steady runs): merge them"
        )


def check_lengths(cfg: dict, plan: study.Plan, error) -> None:
    """Every shear run holds an analysis window after its transient; every response run
    spans its longest lag (the lengths of the cost model, :func:`simulation.cost.run_costs`)."""
    from .cost import run_costs  # cost imports config, which imports this module

    an, rs = cfg["analysis"], cfg["response"]
    responses = {r.path for r in plan.responses}
    keys = {r.path: "steady" for r in plan.shear_runs if r.protocol == "steady"}
    for i, sw in enumerate(cfg["sweeps"]):
        for r in plan.shear_runs:
            if r.protocol == "sweep" and r.nu == sw["nu"] and r.v_wall in sw["v_wall"]:
                keys.setdefault(r.path, f"sweeps.{i}")
    for run in run_costs(cfg).itertuples():
        if run.path in responses:
            if run.strain <= rs["max_lag_strain"]:
                raise error(
                    f"response.max_time: the response run {run.path} covers strain "
                    f"{run.strain:.3g}, not more than response.max_lag_strain="
                    f"{rs['max_lag_strain']}: raise response.max_time"
                )
            continue
        frames = run.frames + 1
        skip = cells.n_transient(frames, an["transient_fraction"])
        if (frames - skip) // an["window_frames"] < 1:
            key = keys.get(run.path, "steady")
            raise error(
                f"{key}.max_time: the run {run.path} gets {frames} frames ({skip} of them "
                f"transient), too few for one window of analysis.window_frames="
                f"{an['window_frames']}: raise {key}.max_time or output.frames"
            )


def check_response_sources(cfg: dict, plan: study.Plan, error) -> None:
    """A response study continues at least one run."""
    if cfg["response"]["enabled"] and not plan.responses:
        source = cfg["response"]["source"]
        where = "steady.nu" if source == "steady" else "sweeps"
        raise error(
            f"response.enabled: no {source} run to continue ({where} is empty); add one or "
            "set response.source"
        )


def check_ramp_bins(cfg: dict, error) -> None:
    """Every ramp bin lies inside the ramp's range of nu."""
    r = cfg["ramp"]
    if not r["enabled"]:
        return
    for i, nu in enumerate(r["nu_bins"]):
        if not r["nu_start"] <= nu <= r["nu_end"]:
            raise error(
                f"ramp.nu_bins.{i}: {nu} lies outside the ramp's nu_start={r['nu_start']} to "
                f"nu_end={r['nu_end']}: its profile would be empty"
            )


def check_plan(cfg: dict, error) -> None:
    """All the checks of this module, in the order a user would fix them."""
    check_lists(cfg, error)
    check_ramp_bins(cfg, error)
    plan = study.plan(cfg)
    check_paths(plan, error)
    check_response_sources(cfg, plan, error)
    check_lengths(cfg, plan, error)
