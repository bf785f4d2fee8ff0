# Stage 1: one packing per (nu, seed) -- lattice, slow compression, relaxation.


rule prepare:
    output:
        meta=f"{RESULTS}/prepare/nu~{{nu}}/seed~{{seed}}/meta.json",
        restart=f"{RESULTS}/prepare/nu~{{nu}}/seed~{{seed}}/prepared.restart",
    params:
        inputs=lambda w: provenance.prepare_inputs(config, float(w.nu), int(w.seed)),
    log:
        f"{RESULTS}/logs/prepare/nu~{{nu}}_seed~{{seed}}.log",
    priority: lambda w: job_priority(study.packing_path(float(w.nu), int(w.seed)))
    threads: 1
    resources:
        runtime=60,
        mem_mb=1000,
    script:
        "../scripts/prepare.py"
