#!/usr/bin/env bash
# A one-node Slurm cluster on localhost, private to this test (its own
# slurm.conf, munge key, sockets, ports and spool in WORK_DIR; munged,
# slurmctld and slurmd started by hand, stopped by pid on every exit). It
# runs a small experiment as an array job of 4 shards plus a merge job with
# --dependency=afterok, cancels shard 2 mid-way and resubmits it alone, and
# checks that it resumed without losing or repeating a trial and that the
# merged folder has the bytes of the unsharded run
# (.ci/experiment_merge_check.cmake). Exit 77 (ctest SKIP_RETURN_CODE) when
# the Slurm or munge programs are absent or the test is not root.
#   cluster_slurm.sh TRIGRASP SOURCE_DIR WORK_DIR
set -euo pipefail
trigrasp=$1 src=$2 work=$3
for p in munged slurmctld slurmd sbatch scontrol scancel sinfo; do
  command -v "$p" >/dev/null || { echo "cluster_slurm: $p not installed (.ci/install-deps installs it); skipped"; exit 77; }
done
((EUID == 0)) || { echo "cluster_slurm: needs root to run slurmd; skipped"; exit 77; }
. "$src/tests/cluster_common.sh"
cluster_setup "$work"

pids=()
stop_all() {
  # Jobs first (their steps are children of slurmd), then the daemons, by pid.
  scancel --quiet --full "${jobs_started[@]}" 2>/dev/null || true
  for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do
    for _ in $(seq 100); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null || true
  done
}
jobs_started=()
trap stop_all EXIT
fail() {
  echo "cluster_slurm: $*" >&2
  for f in "$work"/slurm/*.log "$work"/logs/*.log; do [[ -f $f ]] && { echo "== $f" >&2; tail -20 "$f" >&2; }; done
  exit 1
}

# Ports from the pid, so two runs on one machine do not collide.
port=$((20000 + ($$ % 2000) * 4))
node=$(hostname -s)
cpus=$(nproc)
mkdir -p "$work/slurm/state" "$work/slurm/spool" "$work/logs"
dd if=/dev/urandom of="$work/slurm/munge.key" bs=1024 count=1 status=none
chmod 400 "$work/slurm/munge.key"
cat >"$work/slurm/slurm.conf" <<CONF
ClusterName=trigrasptest
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SrunPortRange=$((port + 2))-$((port + 3))
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$work/slurm/munge.sock
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$work/slurm/state
SlurmdSpoolDir=$work/slurm/spool
SlurmctldPidFile=$work/slurm/slurmctld.pid
SlurmdPidFile=$work/slurm/slurmd.pid
SlurmctldLogFile=$work/slurm/slurmctld.log
SlurmdLogFile=$work/slurm/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
MpiDefault=none
MinJobAge=600
NodeName=$node NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=test Nodes=$node Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$work/slurm/slurm.conf
munged --foreground --force --key-file="$work/slurm/munge.key" --socket="$work/slurm/munge.sock" \
  --pid-file="$work/slurm/munged.pid" --log-file="$work/slurm/munged.log" --seed-file="$work/slurm/munge.seed" &
pids+=($!)
for _ in $(seq 100); do [[ -S $work/slurm/munge.sock ]] && break; sleep 0.1; done
slurmctld -D -i -f "$SLURM_CONF" >"$work/slurm/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" -N "$node" >"$work/slurm/slurmd.out" 2>&1 &
pids+=($!)
for _ in $(seq 300); do
  [[ $(sinfo -h -n "$node" -o %t 2>/dev/null) == idle ]] && break
  sleep 0.1
done
[[ $(sinfo -h -n "$node" -o %t 2>/dev/null) == idle ]] || fail "the node did not come up: $(sinfo 2>&1 | tail -1)"
echo "cluster_slurm: munged, slurmctld, slurmd up as pids ${pids[*]} on $node:$port"

# Waits until job $1 is in one of the states $2 (a regex), up to $3 seconds.
wait_state() {
  local state=""
  for _ in $(seq $(($3 * 10))); do
    state=$(scontrol -o show job "$1" 2>/dev/null | grep -o 'JobState=[A-Z_]*' | sort -u | tr '\n' ' ')
    [[ $state =~ ^(JobState=($2) )+$ ]] && return 0
    sleep 0.1
  done
  fail "job $1 is '$state', expected $2 after $3 s"
}

shards=$work/shards
export TRIGRASP=$trigrasp
cd "$work/logs"
jid=$(sbatch --parsable --array=1-4 --cpus-per-task=1 "$src/scenarios/experiments/slurm_array.sh" "$spec" "$shards")
jobs_started+=("$jid")
merge=$(sbatch --parsable --dependency=afterok:"$jid" --output=merge-%j.log --wrap "'$trigrasp' merge $shards/shard-1 $shards/shard-2 $shards/shard-3 $shards/shard-4 --out $work/merged")
jobs_started+=("$merge")

# Cancel shard 2 once it has finished a cell, before it finishes them all.
for _ in $(seq 6000); do
  [[ -n $(ls "$shards/shard-2/cells" 2>/dev/null) ]] && break
  sleep 0.05
done
scancel "${jid}_2"
wait_state "${jid}_2" "CANCELLED" 60
kept=$(ls "$shards/shard-2/cells" | wc -l)
((kept >= 1 && kept < cells_per_shard)) || fail "shard 2 had $kept of $cells_per_shard cells when cancelled: not mid-way"
wait_state "$jid" "COMPLETED|CANCELLED" 900
# The first merge can never run now (its dependency failed): replace it.
scancel "$merge"
jid2=$(sbatch --parsable --array=2 --cpus-per-task=1 "$src/scenarios/experiments/slurm_array.sh" "$spec" "$shards" 4)
jobs_started+=("$jid2")
merge=$(sbatch --parsable --dependency=afterok:"$jid2" --output=merge-%j.log --wrap "'$trigrasp' merge $shards/shard-1 $shards/shard-2 $shards/shard-3 $shards/shard-4 --out $work/merged")
jobs_started+=("$merge")
wait_state "$jid2" "COMPLETED" 900
wait_state "$merge" "COMPLETED" 600
log=$work/logs/trigrasp-experiment-${jid2}_2.log
grep -q "$cells_per_shard cells ($kept resumed, 0 damaged and rerun), $(((cells_per_shard - kept) * trials)) trials run" "$log" ||
  fail "the resubmitted shard did not resume from its $kept cells: $(tail -1 "$log")"
echo "cluster_slurm: shard 2 cancelled after $kept of $cells_per_shard cells, resubmitted, resumed them"

cluster_compare "$work/merged"
echo "cluster_slurm: array of 4 + dependent merge on a private cluster: merged bytes equal the unsharded run"
