# Stage 2: shear at fixed nu (steady runs and speed sweeps) and shear while compressing (ramp).
# MPI ranks come from config lammps.ranks; each rank takes one of the --cores.


def packing_meta(wildcards):
    return f"{RESULTS}/{study.packing_path(float(wildcards.nu), int(wildcards.seed))}/meta.json"


rule shear:
    input:
        packing=packing_meta,
    output:
        meta=f"{RESULTS}/{{protocol}}/nu~{{nu}}/v~{{v}}/seed~{{seed}}/meta.json",
        atoms=f"{RESULTS}/{{protocol}}/nu~{{nu}}/v~{{v}}/seed~{{seed}}/atoms.dump.gz",
        contacts=f"{RESULTS}/{{protocol}}/nu~{{nu}}/v~{{v}}/seed~{{seed}}/contacts.dump.gz",
    params:
        run=lambda w: PLAN.find_shear(w.protocol, w.nu, w.v, w.seed),
    log:
        f"{RESULTS}/logs/{{protocol}}/nu~{{nu}}_v~{{v}}_seed~{{seed}}.log",
    threads: lammps_threads()
    resources:
        tasks=lammps_threads(),
        mpi=config["lammps"]["launcher"].split(" ")[0] if config["lammps"]["launcher"] else "",
        runtime=240,
        mem_mb=2000,
    script:
        "../scripts/shear.py"


rule ramp:
    input:
        packing=f"{RESULTS}/prepare/nu~{{nu_start}}/seed~{{seed}}/meta.json",
    output:
        meta=f"{RESULTS}/ramp/nu~{{nu_start}}-{{nu_end}}/v~{{v}}/seed~{{seed}}/meta.json",
        atoms=f"{RESULTS}/ramp/nu~{{nu_start}}-{{nu_end}}/v~{{v}}/seed~{{seed}}/atoms.dump.gz",
        contacts=f"{RESULTS}/ramp/nu~{{nu_start}}-{{nu_end}}/v~{{v}}/seed~{{seed}}/contacts.dump.gz",
    log:
        f"{RESULTS}/logs/ramp/nu~{{nu_start}}-{{nu_end}}_v~{{v}}_seed~{{seed}}.log",
    threads: lammps_threads()
    resources:
        tasks=lammps_threads(),
        mpi=config["lammps"]["launcher"].split(" ")[0] if config["lammps"]["launcher"] else "",
        runtime=240,
        mem_mb=2000,
    script:
        "../scripts/ramp.py"
