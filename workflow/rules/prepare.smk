# Stage 1: one packing per (nu, seed) -- lattice, slow compression, relaxation.


rule prepare:
    output:
        meta=f"{RESULTS}/{{packing}}/nu~{{nu}}/seed~{{seed}}/meta.json",
        restart=f"{RESULTS}/{{packing}}/nu~{{nu}}/seed~{{seed}}/prepared.restart",
    params:
        inputs=lambda w: provenance.prepare_inputs(
            study.run_config(config, directory_geometry(w.packing)), float(w.nu), int(w.seed)
        ),
    log:
        f"{RESULTS}/logs/{{packing}}/nu~{{nu}}_seed~{{seed}}.log",
    priority: lambda w: job_priority(f"{w.packing}/nu~{w.nu}/seed~{w.seed}")
    threads: 1
    resources:
        runtime=60,
        mem_mb=1000,
    script:
        "../scripts/prepare.py"
