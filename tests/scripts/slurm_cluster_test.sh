#!/usr/bin/env bash
# scripts/cluster/ on a real Slurm: starts munged, slurmctld and slurmd on this
# machine with a generated one-node configuration (their own sockets, ports,
# spool and state folders; nothing under /etc is touched), submits the build of
# GRID as 4 array tasks and the merge as a dependent job with submit.sh, waits,
# and checks that the merged database has the bytes of a single build
# (handdb diff and cmp). Everything is torn down at the end, also on failure.
# Exits 77 (skipped) when Slurm or munge is not installed or we are not root
# (slurmd must be).
set -euo pipefail
handdb=$1
grid=$2
scripts=$3
test_name=slurm_cluster_test
for tool in munged slurmctld slurmd sbatch squeue scontrol; do
  command -v "$tool" > /dev/null || { echo "$test_name: skipped: no $tool (apt install slurm-wlm munge)"; exit 77; }
done
[ "$(id -u)" -eq 0 ] || { echo "$test_name: skipped: slurmd needs root"; exit 77; }

dir=$(mktemp -d)
source "$(dirname "$0")/../test_lib.sh"
export SOURCE_DATE_EPOCH=1700000000
export HANDDB=$handdb
mkdir -p "$dir/state" "$dir/spool" "$dir/work"

# Stops the daemons (SIGTERM, then SIGKILL after 5 s) and waits until they are gone.
teardown() {
  local pids=()
  for daemon in slurmd slurmctld munged; do
    [ -f "$dir/$daemon.pid" ] && pids+=("$(cat "$dir/$daemon.pid")")
  done
  [ ${#pids[@]} -eq 0 ] || kill "${pids[@]}" 2> /dev/null || true
  for _ in $(seq 50); do
    kill -0 "${pids[@]}" 2> /dev/null || break
    sleep 0.1
  done
  [ ${#pids[@]} -eq 0 ] || kill -9 "${pids[@]}" 2> /dev/null || true
  rm -rf "$dir"
}
trap teardown EXIT
show_logs() {
  for log in "$dir"/*.log "$dir"/work/*.log; do
    [ -f "$log" ] && { echo "== $log"; tail -20 "$log"; }
  done
}

# munge: a fresh key and a private socket (munged refuses root without --force).
dd if=/dev/urandom of="$dir/munge.key" bs=1024 count=1 status=none
chmod 600 "$dir/munge.key"
munged --force --key-file="$dir/munge.key" --socket="$dir/munge.sock" \
  --pid-file="$dir/munged.pid" --log-file="$dir/munged.log" --seed-file="$dir/munge.seed"

# Two free ports for the controller and the node daemon.
read -r ctld_port slurmd_port < <(python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*[x.getsockname()[1] for x in s])')
host=$(hostname -s)
cpus=$(nproc)
export SLURM_CONF=$dir/slurm.conf
cat > "$SLURM_CONF" << EOF
ClusterName=handpose-test
SlurmctldHost=$host
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
AuthType=auth/munge
AuthInfo=socket=$dir/munge.sock
CredType=cred/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU_Memory
MpiDefault=none
SchedulerType=sched/backfill
JobCompType=jobcomp/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
ReturnToService=2
NodeName=$host CPUs=$cpus RealMemory=4000 State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
slurmctld -i
slurmd
for _ in $(seq 60); do
  sinfo -h -o %T 2> /dev/null | grep -Eq '^idle' && break
  sleep 0.5
done
sinfo -h -o %T | grep -Eq '^idle' || { show_logs; fail "the node never came up idle"; }

# The build as a user submits it, with the CPUs and memory this node has.
cd "$dir/work"
start=$(date +%s)
out=$(bash "$scripts/submit.sh" "$grid" 4 "$dir/work/shards" "$dir/work/merged.h5" \
  --cpus-per-task=1 --mem=1G)
echo "$out"
merge_job=$(echo "$out" | sed -n 's/.*merge as job \([0-9]*\).*/\1/p')
[ -n "$merge_job" ] || fail "no merge job in: $out"
for _ in $(seq 600); do
  [ -z "$(squeue -h -o %i)" ] && break
  # A failed shard leaves the merge waiting for ever.
  squeue -h -o %r | grep -q DependencyNeverSatisfied && { show_logs; fail "a shard failed: $(squeue)"; }
  sleep 1
done
[ -z "$(squeue -h -o %i)" ] || { show_logs; fail "jobs still queued after 10 minutes"; }
# Every task and the merge completed (scontrol keeps ended jobs for MinJobAge).
states=$(scontrol show job -o | grep -o "JobState=[A-Z_]*" | sort | uniq -c)
echo "$states"
[ "$(scontrol show job -o | grep -c "JobState=COMPLETED")" -eq 5 ] || { show_logs; fail "not 5 completed jobs: $states"; }
echo "jobs done in $(($(date +%s) - start)) s"
# Four shard logs, one merge log that verified the database.
[ "$(ls handdb-shard-*_*.log | wc -l)" -eq 4 ] || { show_logs; fail "not 4 shard task logs"; }
[ -f "handdb-merge-$merge_job.log" ] || { show_logs; fail "the merge job left no log"; }
[ -f merged.h5 ] || { show_logs; fail "the merge job wrote no database"; }
grep -q "re-rendered 200 distinct entries of .*: 0 views differ" "handdb-merge-$merge_job.log" ||
  { show_logs; fail "the merge job did not verify the database"; }

"$handdb" build --grid "$grid" --out "$dir/single.h5" --quiet > /dev/null
"$handdb" diff "$dir/single.h5" merged.h5
cmp "$dir/single.h5" merged.h5
echo "$test_name: ok"
