#!/usr/bin/env bash
# The Slurm path for real: a throw-away single-node Slurm cluster (munged, slurmctld, slurmd as
# root, no systemd; everything under a temp dir), the demo job submitted as a 4-task job array
# plus a dependent merge job via jobs/slurm/submit.sh, and the merged store compared with a
# local run of the same job. Every daemon started here is stopped by its PID.
# Usage: slurm_array_test.sh CANYON REPO
set -u
canyon="$(realpath "$1")"
repo="$(realpath "$2")"
tmp=$(mktemp -d /tmp/canyon-slurm.XXXXXX)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done
  for p in "${pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$p" 2>/dev/null
  done
  rm -rf "$tmp"
}
trap cleanup EXIT
. "$repo/tests/cli/check.sh"

for tool in munged slurmctld slurmd sbatch squeue sinfo; do
  command -v "$tool" >/dev/null || { echo "FAIL - $tool not installed (scripts/setup installs it)"; exit 1; }
done

# --- munge with a private key and socket
dd if=/dev/urandom of="$tmp/munge.key" bs=1024 count=1 2>/dev/null
chmod 400 "$tmp/munge.key"
mkdir -m 700 "$tmp/munge"
munged --foreground --force --key-file="$tmp/munge.key" --socket="$tmp/munge/socket" \
  --pid-file="$tmp/munge/pid" --log-file="$tmp/munge/log" --seed-file="$tmp/munge/seed" \
  2>>"$tmp/munge/stderr" &
pids+=($!)
for _ in $(seq 50); do [ -S "$tmp/munge/socket" ] && break; sleep 0.1; done
check "munged up" test -S "$tmp/munge/socket"

# --- slurm.conf for this one node (its line from `slurmd -C`), free ports
node=$(hostname -s)
nodeline=$(slurmd -C | head -1 | sed "s/^NodeName=[^ ]*/NodeName=$node/")
port=$((20000 + RANDOM % 20000))
mkdir -p "$tmp/state" "$tmp/spool" "$tmp/log"
cat >"$tmp/slurm.conf" <<CONF
ClusterName=canyontest
SlurmctldHost=$node
SlurmctldPort=$port
SlurmdPort=$((port + 1))
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$tmp/munge/socket
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/log/slurmctld.log
SlurmdLogFile=$tmp/log/slurmd.log
ProctrackType=proctrack/pgid
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
ReturnToService=2
SchedulerType=sched/backfill
$nodeline State=UNKNOWN
PartitionName=debug Nodes=$node Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$tmp/slurm.conf"
slurmctld -D -i -f "$SLURM_CONF" >"$tmp/log/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -N "$node" -f "$SLURM_CONF" >"$tmp/log/slurmd.out" 2>&1 &
pids+=($!)
up=0
for _ in $(seq 100); do
  if sinfo -h -N -o "%t" 2>/dev/null | grep -qE "idle|mix"; then up=1; break; fi
  sleep 0.3
done
check "single-node cluster up (sinfo: node idle)" test "$up" -eq 1
if [ "$up" -ne 1 ]; then
  tail -20 "$tmp/log/slurmctld.log" "$tmp/log/slurmd.log" 2>/dev/null
  finish slurm
fi

# --- the demo job as a 4-task array + merge, and locally
cd "$tmp"
ids=$("$repo/jobs/slurm/submit.sh" "$canyon" "$repo/jobs/demo.toml" "$tmp/cluster-store" 4)
check "submitted: $ids" test -n "$ids"
done_=0
for _ in $(seq 600); do  # up to 10 min
  [ -z "$(squeue -h 2>/dev/null)" ] && { done_=1; break; }
  sleep 1
done
check "array and merge jobs finished" test "$done_" -eq 1
check "4 array tasks ran (4 logs)" test "$(ls canyon-map-*_*.log 2>/dev/null | wc -l)" -eq 4
check "every task computed its share" test "$(grep -l "0 failed" canyon-map-*_*.log | wc -l)" -eq 4
check "merge published the slot" grep -q "published 1 slot" canyon-merge-*.log

"$canyon" map "$repo/jobs/demo.toml" --store "$tmp/local-store" --no-progress >"$tmp/local.out" 2>&1
check "local run exit 0" test $? -eq 0
store_content "$tmp/cluster-store" >"$tmp/cluster.content"
store_content "$tmp/local-store" >"$tmp/local.content"
check "merged store has every unit ($(wc -l <"$tmp/cluster.content") raster rows)" \
  test "$(wc -l <"$tmp/cluster.content")" -eq "$(wc -l <"$tmp/local.content")"
check "merged Slurm store equals the local run" cmp -s "$tmp/cluster.content" "$tmp/local.content"
"$canyon" store verify "$tmp/cluster-store" >/dev/null
check "merged store verifies" test $? -eq 0
finish slurm
