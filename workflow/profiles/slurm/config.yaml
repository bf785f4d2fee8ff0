# Profile for Snakemake's SLURM executor (pip install "snakemake-executor-plugin-slurm"):
#   snakemake --executor slurm --profile workflow/profiles/slurm --configfile config/paper.yaml
# Set your partition/account below (or with --default-resources on the command line).
# LAMMPS rules are MPI jobs: tasks = lammps.ranks from the config, one CPU per task, launched with
# srun (set `lammps: {launcher: "srun -n {ranks}", ranks: N}` in the config for N > 1).
executor: slurm
jobs: 50
latency-wait: 30
retries: 1
rerun-incomplete: true
printshellcmds: true
default-resources:
  slurm_partition: ""
  runtime: 60
  mem_mb_per_cpu: 1000
  cpus_per_task: 1
set-resources:
  shear:
    cpus_per_task: 1
    # a retried shear run resumes from its checkpoints; give it twice the wall time
    runtime: "240 * attempt"
  ramp:
    cpus_per_task: 1
    runtime: "240 * attempt"
  analyze:
    runtime: 60
    mem_mb_per_cpu: 2000
