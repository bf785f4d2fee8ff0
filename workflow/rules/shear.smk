# Stage 2: shear at fixed nu (steady runs and speed sweeps) and shear while compressing (ramp).
#
# MPI: config lammps.ranks and lammps.launcher are the single source. The rules mirror them in
# resources so a scheduler reserves what LAMMPS uses:
#   threads = ranks            locally each rank takes one of --cores
#   tasks   = ranks            the SLURM plugin asks sbatch for --ntasks=tasks
#   mpi     = launcher with {ranks} filled (e.g. "srun -n 4"), only when ranks > 1: the exact
#             prefix simulation.lammps_runner puts before lmp, i.e. the command starts with
#             {resources.mpi} as the plugin expects; the plugin then runs the job without its
#             own `srun -n1` wrapper. Serial runs carry no `mpi` (the plugin refuses mpi jobs
#             with tasks=1) and run as ordinary one-CPU jobs.
# On SLURM the profile sets cpus_per_task: 1 for these rules (else it asks tasks x threads CPUs).
# Change ranks/launcher in the config, not with --set-resources: meta.json records the config.


from simulation.lammps_runner import launcher_prefix


def lammps_mpi_resources():
    """``tasks`` and, for ranks > 1, ``mpi`` (the launcher prefix) of a LAMMPS rule."""
    lm = config["lammps"]
    res = {"tasks": lm["ranks"]}
    if lm["ranks"] > 1:
        res["mpi"] = launcher_prefix(lm["launcher"], lm["ranks"])
    return res


def shear_start(wildcards):
    """meta.json of the start state: the packing at rest, or the next faster rung of a ladder."""
    run = PLAN.find_shear(wildcards.protocol, wildcards.nu, wildcards.v, wildcards.seed)
    return f"{RESULTS}/{run.start_path}/meta.json"


rule shear:
    input:
        start=shear_start,
    output:
        meta=f"{RESULTS}/{{protocol}}/nu~{{nu}}/v~{{v}}/seed~{{seed}}/meta.json",
        atoms=f"{RESULTS}/{{protocol}}/nu~{{nu}}/v~{{v}}/seed~{{seed}}/atoms.dump.gz",
        contacts=f"{RESULTS}/{{protocol}}/nu~{{nu}}/v~{{v}}/seed~{{seed}}/contacts.dump.gz",
        final=f"{RESULTS}/{{protocol}}/nu~{{nu}}/v~{{v}}/seed~{{seed}}/final.restart",
    params:
        run=lambda w: PLAN.find_shear(w.protocol, w.nu, w.v, w.seed),
        inputs=lambda w: provenance.shear_inputs(
            study.run_config(config, directory_geometry(w.protocol)),
            PLAN.find_shear(w.protocol, w.nu, w.v, w.seed),
        ),
    log:
        f"{RESULTS}/logs/{{protocol}}/nu~{{nu}}_v~{{v}}_seed~{{seed}}.log",
    priority: lambda w: job_priority(PLAN.find_shear(w.protocol, w.nu, w.v, w.seed).path)
    threads: lammps_threads()
    resources:
        runtime=240,
        mem_mb=2000,
        **lammps_mpi_resources(),
    script:
        "../scripts/shear.py"


rule ramp:
    input:
        packing=lambda w: f"{RESULTS}/{PLAN.find_ramp(w.ramp, w.v, w.seed).start_path}/meta.json",
    output:
        meta=f"{RESULTS}/{{ramp}}/nu~{{nu_start}}-{{nu_end}}/v~{{v}}/seed~{{seed}}/meta.json",
        atoms=f"{RESULTS}/{{ramp}}/nu~{{nu_start}}-{{nu_end}}/v~{{v}}/seed~{{seed}}/atoms.dump.gz",
        contacts=f"{RESULTS}/{{ramp}}/nu~{{nu_start}}-{{nu_end}}/v~{{v}}/seed~{{seed}}/contacts.dump.gz",
    params:
        # a RampRun, like the ShearRun and ResponseRun of the other rules: Snakemake records no
        # params it cannot represent, so these pass the run to the script without being inputs
        run=lambda w: PLAN.find_ramp(w.ramp, w.v, w.seed),
        inputs=lambda w: provenance.ramp_inputs(
            study.run_config(config, directory_geometry(w.ramp)),
            PLAN.find_ramp(w.ramp, w.v, w.seed).v_wall,
        ),
    log:
        f"{RESULTS}/logs/{{ramp}}/nu~{{nu_start}}-{{nu_end}}_v~{{v}}_seed~{{seed}}.log",
    priority: lambda w: job_priority(PLAN.find_ramp(w.ramp, w.v, w.seed).path)
    threads: lammps_threads()
    resources:
        runtime=240,
        mem_mb=2000,
        **lammps_mpi_resources(),
    script:
        "../scripts/ramp.py"


def response_source(wildcards):
    """meta.json and system.csv of the run a response run continues (its force is a fraction
    of that run's measured pressure).

    The system table is `ancient`: it must exist before the run, but a re-analysis of the
    source (a newer system.csv) does not rerun LAMMPS; the force a response run used, and
    the pressure it was taken from, are in its own meta.json."""
    run = PLAN.find_response(
        wildcards.nu, wildcards.v, wildcards.f, wildcards.seed, wildcards.response
    )
    return {
        "start": f"{RESULTS}/{run.source.path}/{rundir.META}",
        "system": ancient(f"{RESULTS}/{run.source.path}/{rundir.SYSTEM_TABLE}"),
    }


rule response:
    """A steady or sweep run continued with the colour field of the Einstein relation."""
    input:
        unpack(response_source),
    output:
        meta=f"{RESULTS}/{{response}}/nu~{{nu}}/v~{{v}}/f~{{f}}/seed~{{seed}}/meta.json",
        atoms=f"{RESULTS}/{{response}}/nu~{{nu}}/v~{{v}}/f~{{f}}/seed~{{seed}}/atoms.dump.gz",
        contacts=f"{RESULTS}/{{response}}/nu~{{nu}}/v~{{v}}/f~{{f}}/seed~{{seed}}/contacts.dump.gz",
        final=f"{RESULTS}/{{response}}/nu~{{nu}}/v~{{v}}/f~{{f}}/seed~{{seed}}/final.restart",
        stress=f"{RESULTS}/{{response}}/nu~{{nu}}/v~{{v}}/f~{{f}}/seed~{{seed}}/{rundir.STRESS_SERIES}",
    params:
        run=lambda w: PLAN.find_response(w.nu, w.v, w.f, w.seed, w.response),
        inputs=lambda w: provenance.response_inputs(
            study.run_config(config, directory_geometry(w.response)),
            PLAN.find_response(w.nu, w.v, w.f, w.seed, w.response),
        ),
    log:
        f"{RESULTS}/logs/{{response}}/nu~{{nu}}_v~{{v}}_f~{{f}}_seed~{{seed}}.log",
    priority: lambda w: job_priority(PLAN.find_response(w.nu, w.v, w.f, w.seed, w.response).path)
    threads: lammps_threads()
    resources:
        runtime=240,
        mem_mb=2000,
        **lammps_mpi_resources(),
    script:
        "../scripts/response.py"

