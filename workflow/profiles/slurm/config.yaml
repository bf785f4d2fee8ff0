# Profile for Snakemake's SLURM executor (pip install -e ".[slurm]", i.e. snakemake-executor-plugin-slurm):
#   snakemake --profile workflow/profiles/slurm --configfile config/paper.yaml
# with your account and partition set under default-resources below (not on the command line).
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
# Job states from squeue, not the plugin's default sacct: on a cluster without accounting
# (no slurmdbd) sacct never reports a finished job and Snakemake would wait for it forever.
# squeue shows a finished job for MinJobAge seconds (SLURM's default 300); where MinJobAge is
# below 3 x the first status delay (slurm-init-seconds-before-status-checks, 40 s) and sacct
# exists, the plugin switches to sacct by itself, which needs accounting (docs/cluster.md, §6).
slurm-status-command: squeue
printshellcmds: true
show-failed-logs: true
default-resources:
  # account and partition belong here: `--default-resources` on the command line replaces
  # this whole block (runtime, memory and cpus_per_task included), it does not add to it.
  # Empty: the cluster's default partition; no slurm_account: the plugin guesses one (or use
  # --slurm-no-account on clusters without accounts).
  # slurm_account: <account>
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
