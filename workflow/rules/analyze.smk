# Stage 3: every per-run result from one pass over a run's dumps (analysis.runpass.per_run): the cells x
# windows table, the system row, the energy histograms and moments, the velocity profile, the
# frames a snapshot draws and, of a response run, its Einstein estimates.  The output files are
# those the observers declare (analysis.runpass.per_run.OBSERVERS), so no file name is typed here.
# Stage 4: aggregate tables across runs (steady series, sweeps with fits and T_m, ramp profiles).


def per_run_outputs(protocol):
    """The outputs of the one pass over a run of `protocol`: every file its observers declare."""
    files = per_run.output_files(protocol)
    return {key: f"{RESULTS}/{{run}}/{name}" for key, name in files.items()}


def run_tables(runs, name):
    """The file `name` (of analysis.core.rundir) of every run of `runs`."""
    return [f"{RESULTS}/{r.path}/{name}" for r in runs]


rule analyze:
    input:
        meta=f"{RESULTS}/{{run}}/{rundir.META}",
        atoms=f"{RESULTS}/{{run}}/{rundir.ATOMS_DUMP}",
        contacts=f"{RESULTS}/{{run}}/{rundir.CONTACTS_DUMP}",
    output:
        **per_run_outputs("sweep"),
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


rule analyze_response:
    """The one pass over a response run: the same results, and its Einstein estimates."""
    input:
        meta=f"{RESULTS}/{{run}}/{rundir.META}",
        atoms=f"{RESULTS}/{{run}}/{rundir.ATOMS_DUMP}",
        contacts=f"{RESULTS}/{{run}}/{rundir.CONTACTS_DUMP}",
    output:
        **per_run_outputs("response"),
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
        meta=f"{RESULTS}/{{run}}/{rundir.META}",
        atoms=f"{RESULTS}/{{run}}/{rundir.ATOMS_DUMP}",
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
        system=run_tables(PLAN.steady, rundir.SYSTEM_TABLE),
        cells=run_tables(PLAN.steady, rundir.CELLS_TABLE),
        meta=run_tables(PLAN.steady, rundir.META),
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
        system=run_tables(PLAN.sweeps, rundir.SYSTEM_TABLE),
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
        cells=run_tables(PLAN.ramps, rundir.CELLS_TABLE),
    output:
        profiles=f"{RESULTS}/tables/ramp_profiles.csv",
        timeseries=f"{RESULTS}/tables/ramp_timeseries.csv",
    params:
        inputs=analysis_inputs("aggregate_ramp"),
    log:
        f"{RESULTS}/logs/aggregate/ramp.log",
    script:
        "../scripts/aggregate_ramp.py"


rule energy_distributions:
    input:
        meta=run_tables(PLAN.steady, rundir.META),
        histograms=run_tables(PLAN.steady, rundir.HISTOGRAMS_TABLE),
        moments=run_tables(PLAN.steady, rundir.MOMENTS_TABLE),
        # the distribution shapes: every steady and sweep run
        shape_meta=run_tables(PLAN.shear_runs, rundir.META),
        shape_histograms=run_tables(PLAN.shear_runs, rundir.HISTOGRAMS_TABLE),
        shape_moments=run_tables(PLAN.shear_runs, rundir.MOMENTS_TABLE),
        fluctuation_histograms=run_tables(PLAN.shear_runs, rundir.FLUCTUATION_HISTOGRAMS_TABLE),
        fluctuation_moments=run_tables(PLAN.shear_runs, rundir.FLUCTUATION_MOMENTS_TABLE),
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
        meta=run_tables(PLAN.responses, rundir.META),
        einstein=run_tables(PLAN.responses, rundir.EINSTEIN_TABLE),
        system=run_tables(PLAN.responses, rundir.SYSTEM_TABLE),
        green_kubo=run_tables(PLAN.responses, rundir.GREEN_KUBO_TABLE),
        density=run_tables(PLAN.responses, rundir.DENSITY_TABLE),
        stress=run_tables(PLAN.responses, rundir.STRESS_SERIES),
        sweep=f"{RESULTS}/tables/sweep.csv",
        sweep_runs=f"{RESULTS}/tables/sweep_runs.csv",
    output:
        runs=f"{RESULTS}/tables/response_runs.csv",
        table=f"{RESULTS}/tables/effective_temperatures.csv",
        linear=f"{RESULTS}/tables/einstein_linear.csv",
        green_kubo=f"{RESULTS}/tables/green_kubo.csv",
        green_kubo_states=f"{RESULTS}/tables/green_kubo_states.csv",
        density=f"{RESULTS}/tables/density_fluctuations.csv",
        comparison=f"{RESULTS}/tables/temperature_comparison.csv",
    params:
        inputs=analysis_inputs("aggregate_response"),
    log:
        f"{RESULTS}/logs/aggregate/response.log",
    script:
        "../scripts/aggregate_response.py"

