# Default workflow profile, picked up automatically by `snakemake` run from the project root
# (Snakemake 9 looks for profiles/default/ in the working directory and next to the Snakefile;
# `--workflow-profile none` skips it). The SLURM profile is workflow/profiles/slurm.
# Each LAMMPS rank takes one of --cores (threads = lammps.ranks in the rules).
printshellcmds: true
rerun-incomplete: true
show-failed-logs: true
# Reruns follow the inputs and the project's own provenance digests (`params`: templates,
# config values, run specs, the analysis code each rule uses; workflow/rules/common.smk).
# Snakemake's `code` trigger is left out: for a script rule it compares source lines found
# through line maps, and an edit that only shifts the lines of an included .smk file reads as
# changed code and would rerun every LAMMPS run of every finished study.
rerun-triggers: [mtime, params, input, software-env]
