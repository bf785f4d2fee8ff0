# Default workflow profile, picked up automatically by `snakemake` run from the project root
# (Snakemake 9 looks for profiles/default/ in the working directory and next to the Snakefile;
# `--workflow-profile none` skips it). The SLURM profile is workflow/profiles/slurm.
# Each LAMMPS rank takes one of --cores (threads = lammps.ranks in the rules).
printshellcmds: true
rerun-incomplete: true
show-failed-logs: true
