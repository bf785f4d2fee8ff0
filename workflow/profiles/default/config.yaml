# Workflow profile picked up automatically by `snakemake` (local runs).
# Each LAMMPS rank takes one of --cores (threads = lammps.ranks in the rules).
printshellcmds: true
rerun-incomplete: true
show-failed-logs: true
