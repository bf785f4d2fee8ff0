# Profile for Snakemake's SLURM executor (pip install -e ".[slurm]", i.e. snakemake-executor-plugin-slurm):
#   snakemake --profile workflow/profiles/slurm --configfile config/paper.yaml \
#             --default-resources slurm_account=<account> slurm_partition=<partition>
# Step by step, MPI, timeouts and checks: docs/cluster.md.
#
# LAMMPS rules (shear, ramp) take tasks = lammps.ranks from the config and, for ranks > 1,
# mpi = lammps.launcher with {ranks} filled (set `lammps: {launcher: "srun -n {ranks}", ranks: N}`).
# Every rank is one SLURM task with one CPU (cpus_per_task: 1 below; otherwise the plugin would ask
# for tasks x threads CPUs, since the rules set threads = ranks for local runs).
executor: slurm
jobs: 100
# shared file systems can show a finished job's outputs late
latency-wait: 60
# a shear/ramp run killed at its wall-clock limit (SLURM state TIMEOUT) is retried with more time and
# resumes from its newest checkpoint.<step>.restart (simulation.runs does it; output.checkpoints per run)
retries: 2
rerun-incomplete: true
keep-going: true
printshellcmds: true
show-failed-logs: true
default-resources:
  # empty: the cluster's default partition; set yours here or with --default-resources
  slurm_partition: ""
  runtime: 30
  mem_mb_per_cpu: 1000
  cpus_per_task: 1
set-resources:
  prepare:
    runtime: "30 * attempt"
    mem_mb_per_cpu: 1000
  shear:
    # one CPU per MPI rank (tasks = lammps.ranks comes from the rule)
    cpus_per_task: 1
    mem_mb_per_cpu: 1000
    # minutes; each retry gets another 4 h and continues from its checkpoints
    runtime: "240 * attempt"
  ramp:
    cpus_per_task: 1
    mem_mb_per_cpu: 1000
    runtime: "240 * attempt"
  analyze:
    runtime: "60 * attempt"
    mem_mb_per_cpu: 2000
  energy_distributions:
    runtime: 60
    mem_mb_per_cpu: 4000
  aggregate_steady:
    runtime: 15
  aggregate_sweeps:
    runtime: 15
  aggregate_ramp:
    runtime: 15
  figure:
    runtime: 15
