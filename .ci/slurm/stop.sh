#!/usr/bin/env bash
# Stop the one-node SLURM cluster started by .ci/slurm/start.sh: slurmd, slurmctld, munged, by the
# PIDs that start.sh recorded (nothing else is killed). Leaves /etc/slurm/slurm.conf in place.
set -uo pipefail
STATE=${GT_SLURM_STATE:-/var/lib/gt-slurm}
[ "$(id -u)" = 0 ] || { echo "slurm/stop.sh: must run as root" >&2; exit 1; }
command -v scancel >/dev/null && [ -f "$STATE/slurmctld.pid" ] && timeout 10 scancel --user=root 2>/dev/null
for name in slurmd slurmctld munged; do
    pidfile=$STATE/$name.pid
    [ -s "$pidfile" ] || continue
    pid=$(cat "$pidfile")
    if kill -0 "$pid" 2>/dev/null; then
        kill -TERM "$pid"
        for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.2; done
        kill -0 "$pid" 2>/dev/null && { echo "slurm/stop.sh: $name ($pid) did not stop on TERM, sending KILL"; kill -KILL "$pid"; }
        echo "slurm/stop.sh: stopped $name ($pid)"
    fi
    rm -f "$pidfile"
done
