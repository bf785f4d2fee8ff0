#!/usr/bin/env bash
# Start a real one-node SLURM cluster on this machine (Debian packages slurm-wlm + munge), as root:
# munged, slurmctld and slurmd run as background daemons; .ci/slurm/stop.sh stops them by PID.
# Used by .ci/run before the tests (tests/test_slurm.py skips when no cluster answers).
#
#   sudo .ci/slurm/start.sh        # installs the packages if missing, writes /etc/slurm/slurm.conf
#   sinfo; srun -n 2 hostname      # check
#   sudo .ci/slurm/stop.sh
#
# State, logs and PID files go to $GT_SLURM_STATE (default /var/lib/gt-slurm).
set -euo pipefail
HERE=$(cd "$(dirname "$0")" && pwd)
STATE=${GT_SLURM_STATE:-/var/lib/gt-slurm}
CONF=/etc/slurm/slurm.conf
MARKER="# granular-temperature CI:"
t0=$(date +%s)

say() { echo "slurm/start.sh: $*"; }
die() { say "$*" >&2; exit 1; }

[ "$(id -u)" = 0 ] || die "must run as root (it installs packages and starts daemons)"

if ! command -v slurmctld >/dev/null || ! command -v slurmd >/dev/null || ! command -v munged >/dev/null \
   || ! command -v sinfo >/dev/null; then
    command -v apt-get >/dev/null || die "slurm-wlm/munge missing and no apt-get to install them"
    say "installing slurm-wlm, munge (apt-get)"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq
    apt-get install -y -qq --no-install-recommends slurm-wlm slurm-client munge >/dev/null
fi

if [ -f "$CONF" ] && ! grep -q "^$MARKER" "$CONF"; then
    die "$CONF exists and was not written by this script; refusing to overwrite a real cluster's config"
fi

# already up (ours)? then nothing to do
if [ -f "$STATE/slurmctld.pid" ] && kill -0 "$(cat "$STATE/slurmctld.pid")" 2>/dev/null \
   && [ -f "$STATE/slurmd.pid" ] && kill -0 "$(cat "$STATE/slurmd.pid")" 2>/dev/null \
   && sinfo -h >/dev/null 2>&1; then
    say "already running (slurmctld PID $(cat "$STATE/slurmctld.pid"))"
    exit 0
fi

mkdir -p "$STATE/ctld" "$STATE/d"

# --- munge: the key comes with the Debian package; create one if it is missing
if [ ! -s /etc/munge/munge.key ]; then
    (command -v mungekey >/dev/null && mungekey --create --force) \
        || dd if=/dev/urandom bs=1 count=1024 of=/etc/munge/munge.key 2>/dev/null
    chown munge:munge /etc/munge/munge.key
    chmod 400 /etc/munge/munge.key
fi
mkdir -p /run/munge /var/log/munge /var/lib/munge
chown munge:munge /run/munge /var/log/munge /var/lib/munge
chmod 755 /run/munge
if ! munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then
    runuser -u munge -- /usr/sbin/munged
    for _ in $(seq 50); do munge -n 2>/dev/null | unmunge >/dev/null 2>&1 && break; sleep 0.1; done
fi
munge -n | unmunge >/dev/null || die "munged does not answer (see /var/log/munge/munged.log)"
cp /run/munge/munged.pid "$STATE/munged.pid" 2>/dev/null || pgrep -u munge -x munged | head -1 > "$STATE/munged.pid"

# --- slurm.conf from the template, node size from the machine
node=$(hostname -s)
hw=$(slurmd -C | head -1)
field() { sed -n "s/.*\b$1=\([0-9]*\).*/\1/p" <<<"$hw"; }
sed -e "s|@NODE@|$node|g" -e "s|@STATE@|$STATE|g" \
    -e "s|@CPUS@|$(field CPUs)|" -e "s|@BOARDS@|$(field Boards)|" -e "s|@SOCKETS@|$(field SocketsPerBoard)|" \
    -e "s|@CORES@|$(field CoresPerSocket)|" -e "s|@THREADS@|$(field ThreadsPerCore)|" \
    -e "s|@MEM@|$(field RealMemory)|" "$HERE/slurm.conf.in" > "$CONF"
grep -q '@' <(grep -v '^#' "$CONF") && die "unfilled field in $CONF (slurmd -C said: $hw)"

# --- daemons (they fork; PID files in $STATE); -c: start with an empty job state
/usr/sbin/slurmctld -c
/usr/sbin/slurmd
for _ in $(seq 100); do
    st=$(sinfo -h -n "$node" -o %t 2>/dev/null || true)
    case "$st" in idle*|mix*|alloc*) break ;; down*|drain*) scontrol update nodename="$node" state=resume || true ;; esac
    sleep 0.3
done
st=$(sinfo -h -n "$node" -o %t 2>/dev/null || true)
case "$st" in idle*|mix*|alloc*) ;; *) die "node $node is '$st', not idle; logs: $STATE/slurmctld.log, $STATE/slurmd.log" ;; esac

# smoke test: one 2-task step through pmi2
out=$(timeout 60 srun -n 2 -t 1 hostname 2>&1) || die "srun -n 2 hostname failed: $out"
say "cluster up in $(( $(date +%s) - t0 )) s: $(sinfo -h -o '%P %D nodes %c CPUs %m MB %t')"
say "PIDs: munged $(cat "$STATE/munged.pid"), slurmctld $(cat "$STATE/slurmctld.pid"), slurmd $(cat "$STATE/slurmd.pid")"
