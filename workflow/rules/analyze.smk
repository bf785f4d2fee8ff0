# Stage 3: every per-run result from one pass over a run's dumps (analysis.runpass): the cells x
# windows table, the system row, the energy histograms and moments, the velocity profile and
# the frames a snapshot draws.
# Stage 4: aggregate tables across runs (steady series, sweeps with fits and T_m, ramp profiles).


rule analyze:
    input:
        meta=f"{RESULTS}/{{run}}/meta.json",
        atoms=f"{RESULTS}/{{run}}/atoms.dump.gz",
        contacts=f"{RESULTS}/{{run}}/contacts.dump.gz",
    output:
        cells=f"{RESULTS}/{{run}}/cells.csv",
        system=f"{RESULTS}/{{run}}/system.csv",
        histograms=f"{RESULTS}/{{run}}/energy_histograms.csv",
        moments=f"{RESULTS}/{{run}}/energy_moments.csv",
        profile=f"{RESULTS}/{{run}}/velocity_profile.csv",
        snapshot=f"{RESULTS}/{{run}}/snapshot_frames.npz",
        fluctuation_histograms=f"{RESULTS}/{{run}}/fluctuation_histograms.csv",
        fluctuation_moments=f"{RESULTS}/{{run}}/fluctuation_moments.csv",
    wildcard_constraints:
        run=rf"(steady|sweep|ramp){OTHER_GEOMETRY}/[^/]+/[^/]+/seed~[0-9]+",
    params:
        inputs=analysis_inputs("analyze"),
    log:
        f"{RESULTS}/logs/analyze/{{run}}.log",
    threads: 1
    resources:
        runtime=60,
        mem_mb=2000,
    script:
        "../scripts/analyze.py"


def run_tables(runs, name):
    ext = "json" if name == "meta" else "csv"
    return [f"{RESULTS}/{r.path}/{name}.{ext}" for r in runs]


rule analyze_response:
    """The one pass over a response run: the same results, and its Einstein estimates."""
    input:
        meta=f"{RESULTS}/{{run}}/meta.json",
        atoms=f"{RESULTS}/{{run}}/atoms.dump.gz",
        contacts=f"{RESULTS}/{{run}}/contacts.dump.gz",
    output:
        cells=f"{RESULTS}/{{run}}/cells.csv",
        system=f"{RESULTS}/{{run}}/system.csv",
        histograms=f"{RESULTS}/{{run}}/energy_histograms.csv",
        moments=f"{RESULTS}/{{run}}/energy_moments.csv",
        profile=f"{RESULTS}/{{run}}/velocity_profile.csv",
        snapshot=f"{RESULTS}/{{run}}/snapshot_frames.npz",
        fluctuation_histograms=f"{RESULTS}/{{run}}/fluctuation_histograms.csv",
        fluctuation_moments=f"{RESULTS}/{{run}}/fluctuation_moments.csv",
        einstein=f"{RESULTS}/{{run}}/einstein.csv",
    wildcard_constraints:
        run=rf"response{OTHER_GEOMETRY}/[^/]+/[^/]+/f~[^/]+/seed~[0-9]+",
    params:
        inputs=analysis_inputs("analyze"),
    log:
        f"{RESULTS}/logs/analyze/{{run}}.log",
    threads: 1
    resources:
        runtime=60,
        mem_mb=2000,
    script:
        "../scripts/analyze.py"


rule fluctuation_temperatures:
    """A response run's Green-Kubo estimate (its stress series) and sub-box number
    fluctuations (its per-atom dump)."""
    input:
        meta=f"{RESULTS}/{{run}}/meta.json",
        atoms=f"{RESULTS}/{{run}}/atoms.dump.gz",
        stress=f"{RESULTS}/{{run}}/{rundir.STRESS_SERIES}",
    output:
        green_kubo=f"{RESULTS}/{{run}}/{rundir.GREEN_KUBO_TABLE}",
        density=f"{RESULTS}/{{run}}/{rundir.DENSITY_TABLE}",
    wildcard_constraints:
        run=rf"response{OTHER_GEOMETRY}/[^/]+/[^/]+/f~[^/]+/seed~[0-9]+",
    params:
        inputs=analysis_inputs("fluctuation_temperatures"),
    log:
        f"{RESULTS}/logs/fluctuation_temperatures/{{run}}.log",
    threads: 1
    resources:
        runtime=60,
        mem_mb=2000,
    script:
        "../scripts/fluctuation_temperatures.py"


rule aggregate_steady:
    input:
        system=run_tables(PLAN.steady, "system"),
        cells=run_tables(PLAN.steady, "cells"),
        meta=run_tables(PLAN.steady, "meta"),
    output:
        runs=f"{RESULTS}/tables/steady_runs.csv",
        timeseries=f"{RESULTS}/tables/steady_timeseries.csv",
        heat=f"{RESULTS}/tables/heat_profiles.csv",
    params:
        inputs=analysis_inputs("aggregate_steady"),
    log:
        f"{RESULTS}/logs/aggregate/steady.log",
    script:
        "../scripts/aggregate_steady.py"


rule aggregate_sweeps:
    input:
        system=run_tables(PLAN.sweeps, "system"),
    output:
        runs=f"{RESULTS}/tables/sweep_runs.csv",
        sweep=f"{RESULTS}/tables/sweep.csv",
        fits=f"{RESULTS}/tables/sweep_fits.csv",
    params:
        inputs=analysis_inputs("aggregate_sweeps"),
    log:
        f"{RESULTS}/logs/aggregate/sweeps.log",
    script:
        "../scripts/aggregate_sweeps.py"


rule aggregate_ramp:
    input:
        cells=run_tables(PLAN.ramps, "cells"),
    output:
        profiles=f"{RESULTS}/tables/ramp_profiles.csv",
    params:
        inputs=analysis_inputs("aggregate_ramp"),
    log:
        f"{RESULTS}/logs/aggregate/ramp.log",
    script:
        "../scripts/aggregate_ramp.py"


rule energy_distributions:
    input:
        meta=[f"{RESULTS}/{r.path}/meta.json" for r in PLAN.steady],
        histograms=run_tables(PLAN.steady, "energy_histograms"),
        moments=run_tables(PLAN.steady, "energy_moments"),
        # the distribution shapes: every steady and sweep run
        shape_meta=run_tables(PLAN.shear_runs, "meta"),
        shape_histograms=run_tables(PLAN.shear_runs, "energy_histograms"),
        shape_moments=run_tables(PLAN.shear_runs, "energy_moments"),
        fluctuation_histograms=run_tables(PLAN.shear_runs, "fluctuation_histograms"),
        fluctuation_moments=run_tables(PLAN.shear_runs, "fluctuation_moments"),
    output:
        table=f"{RESULTS}/tables/energy_distributions.csv",
        moments=f"{RESULTS}/tables/energy_moments.csv",
        velocity=f"{RESULTS}/tables/velocity_distributions.csv",
        energies=f"{RESULTS}/tables/scaled_energy_distributions.csv",
        forces=f"{RESULTS}/tables/force_distributions.csv",
        shapes=f"{RESULTS}/tables/distribution_shapes.csv",
    params:
        inputs=analysis_inputs("energy_distributions"),
    log:
        f"{RESULTS}/logs/aggregate/energy_distributions.log",
    script:
        "../scripts/energy_distributions.py"


rule aggregate_response:
    """The Einstein-relation temperatures of the response runs, against T_k, T_g and T_m."""
    input:
        meta=run_tables(PLAN.responses, "meta"),
        einstein=run_tables(PLAN.responses, "einstein"),
        system=run_tables(PLAN.responses, "system"),
        green_kubo=run_tables(PLAN.responses, "green_kubo"),
        density=run_tables(PLAN.responses, "density_fluctuations"),
        sweep=f"{RESULTS}/tables/sweep.csv",
        sweep_runs=f"{RESULTS}/tables/sweep_runs.csv",
    output:
        runs=f"{RESULTS}/tables/response_runs.csv",
        table=f"{RESULTS}/tables/effective_temperatures.csv",
        linear=f"{RESULTS}/tables/einstein_linear.csv",
        green_kubo=f"{RESULTS}/tables/green_kubo.csv",
        density=f"{RESULTS}/tables/density_fluctuations.csv",
        comparison=f"{RESULTS}/tables/temperature_comparison.csv",
    params:
        inputs=analysis_inputs("aggregate_response"),
    log:
        f"{RESULTS}/logs/aggregate/response.log",
    script:
        "../scripts/aggregate_response.py"

