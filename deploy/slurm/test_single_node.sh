#!/usr/bin/env bash
# The Slurm test (run by .ci/run): starts a real single-node Slurm (Debian's slurm-wlm and
# munge, installed by .ci/setup), runs a bench suite as a 4-task job array plus the merge job
# through submit.sh, and checks the merged results.csv and summary.md against a single-process
# run of the same suite byte for byte. The daemons it starts are stopped by their pids when it
# ends, whatever happens.
#
#   deploy/slurm/test_single_node.sh BDMP_BINARY
set -euo pipefail
bin="$(realpath "${1:?usage: $0 BDMP_BINARY}")"
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
for c in slurmctld slurmd sbatch sinfo munged munge unmunge runuser; do
  if ! command -v "$c" >/dev/null; then
    echo "slurm test: $c is missing; install Slurm and munge: apt-get install -y --no-install-recommends slurm-wlm munge (.ci/setup does)" >&2
    exit 1
  fi
done
if [ "$(id -u)" != "0" ]; then
  echo "slurm test: needs root (the test's slurmd runs jobs as root, as on these CI machines)" >&2
  exit 1
fi

work="$(mktemp -d /tmp/bdmp-slurm.XXXXXX)"
started_munge=""
cleanup() {
  for f in "$work/slurmd.pid" "$work/slurmctld.pid" $started_munge; do
    if [ -f "$f" ]; then kill "$(cat "$f")" 2>/dev/null || true; fi
  done
  sleep 1
  rm -rf "$work"
}
trap cleanup EXIT

# munge: use the running daemon if there is one, else start one (and stop it at the end).
if ! munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then
  if [ ! -s /etc/munge/munge.key ]; then
    mkdir -p /etc/munge
    dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 count=1 status=none
  fi
  chown munge:munge /etc/munge /etc/munge/munge.key
  chmod 700 /etc/munge
  chmod 400 /etc/munge/munge.key
  for d in /run/munge /var/log/munge /var/lib/munge; do
    mkdir -p "$d"
    chown munge:munge "$d"
    chmod 755 "$d"
  done
  runuser -u munge -- munged
  started_munge=/run/munge/munged.pid
  for _ in $(seq 50); do
    if munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then break; fi
    sleep 0.2
  done
fi
if ! munge -n | unmunge >/dev/null; then
  echo "slurm test: munge does not work (munge -n | unmunge fails)" >&2
  exit 1
fi

cpus="$(nproc)"
cat > "$work/slurm.conf" <<CONF
ClusterName=bdmp-test
SlurmctldHost=localhost
SlurmctldPort=16817
SlurmdPort=16818
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
ReturnToService=2
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
NodeName=localhost CPUs=$cpus State=UNKNOWN
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF
mkdir -p "$work/state" "$work/spool"
export SLURM_CONF="$work/slurm.conf"
slurmctld -f "$SLURM_CONF"
slurmd -f "$SLURM_CONF"
for _ in $(seq 100); do
  if sinfo -h -o '%t' 2>/dev/null | grep -q idle; then break; fi
  sleep 0.3
done
if ! sinfo -h -o '%t' | grep -q idle; then
  echo "slurm test: the node did not come up idle; slurmctld log:" >&2
  tail -20 "$work/slurmctld.log" >&2 || true
  exit 1
fi

suite="$root/scenarios/bench/default.toml"
export BDMP="$bin" BDMP_PLANNERS="bdmp,orca" BDMP_SEEDS=2
"$bin" --quiet bench "$suite" --planners "$BDMP_PLANNERS" --seeds "$BDMP_SEEDS" --out "$work/single" --no-render
SUBMIT_WAIT=1 "$here/submit.sh" "$suite" "$work/slurm" 4
for k in 1 2 3 4; do
  [ -f "$work/slurm/shard_$k/results.csv" ] || { echo "slurm test: shard $k wrote no results.csv" >&2; exit 1; }
done
for f in results.csv summary.md; do
  if ! cmp "$work/single/$f" "$work/slurm/merged/$f"; then
    echo "slurm test: the merged $f differs from the single-process run's" >&2
    exit 1
  fi
done
rows=$(($(wc -l < "$work/slurm/merged/results.csv") - 1))
echo "slurm test: a 4-task job array and the merge job (afterok) on a single-node Slurm give results.csv ($rows runs) and summary.md byte-identical to one process"
