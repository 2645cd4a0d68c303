# A private one-node Slurm cluster on localhost, and waiting for jobs on it
# without hanging when one fails. Sourced by tests/cluster_slurm.sh and
# scenarios/experiments/slurm_local_run.sh; needs root (slurmd), munged,
# slurmctld, slurmd and the Slurm client programs.
#
#   . scenarios/experiments/slurm_local.sh
#   slurm_local_up DIR        # slurm.conf, munge key, state and logs in DIR; exports SLURM_CONF
#   ...sbatch...; slurm_wait_job JOB "COMPLETED" SECONDS
#   slurm_local_down          # cancels slurm_jobs, stops the daemons by pid
#
# The caller defines fail MESSAGE (print and exit non-zero). slurm_jobs
# collects job ids for slurm_local_down to cancel.

slurm_pids=()
slurm_jobs=()

slurm_local_down() {
  # Jobs first (their steps are children of slurmd), then the daemons, by pid.
  ((${#slurm_jobs[@]})) && scancel --quiet --full "${slurm_jobs[@]}" 2>/dev/null || true
  local pid
  for pid in "${slurm_pids[@]}"; do kill "$pid" 2>/dev/null || true; done
  for pid in "${slurm_pids[@]}"; do
    for _ in $(seq 100); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null || true
  done
  slurm_pids=()
}

slurm_local_up() {
  local dir=$1
  # Ports from the pid, so two clusters on one machine do not collide.
  local port=$((20000 + ($$ % 2000) * 4))
  slurm_node=$(hostname -s)
  mkdir -p "$dir/state" "$dir/spool"
  dd if=/dev/urandom of="$dir/munge.key" bs=1024 count=1 status=none
  chmod 400 "$dir/munge.key"
  cat >"$dir/slurm.conf" <<CONF
ClusterName=trigrasplocal
SlurmctldHost=$slurm_node(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SrunPortRange=$((port + 2))-$((port + 3))
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$dir/munge.sock
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
MpiDefault=none
MinJobAge=600
NodeName=$slurm_node NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=local Nodes=$slurm_node Default=YES MaxTime=INFINITE State=UP
CONF
  export SLURM_CONF=$dir/slurm.conf
  munged --foreground --force --key-file="$dir/munge.key" --socket="$dir/munge.sock" \
    --pid-file="$dir/munged.pid" --log-file="$dir/munged.log" --seed-file="$dir/munge.seed" &
  slurm_pids+=($!)
  for _ in $(seq 100); do [[ -S $dir/munge.sock ]] && break; sleep 0.1; done
  slurmctld -D -i -f "$SLURM_CONF" >"$dir/slurmctld.out" 2>&1 &
  slurm_pids+=($!)
  slurmd -D -f "$SLURM_CONF" -N "$slurm_node" >"$dir/slurmd.out" 2>&1 &
  slurm_pids+=($!)
  for _ in $(seq 300); do
    [[ $(sinfo -h -n "$slurm_node" -o %t 2>/dev/null) == idle ]] && break
    sleep 0.1
  done
  [[ $(sinfo -h -n "$slurm_node" -o %t 2>/dev/null) == idle ]] || fail "the node did not come up: $(sinfo 2>&1 | tail -1)"
  echo "slurm_local: munged, slurmctld, slurmd up as pids ${slurm_pids[*]} on $slurm_node:$port"
}

# The states of job $1 (every task of an array), e.g. "COMPLETED FAILED".
slurm_job_states() {
  scontrol -o show job "$1" 2>/dev/null | grep -o 'JobState=[A-Z_]*' | sed 's/JobState=//' | sort -u | tr '\n' ' '
}

# Waits until every task of job $1 is in one of the states $2 (a regex), up
# to $3 seconds. Fails at once, naming the job, its state and reason, when
# the job ends in another state, or when it is pending on a dependency that
# can never be satisfied (a task it depends on failed: without this the wait
# would last the whole timeout).
slurm_wait_job() {
  local job=$1 want=$2 seconds=$3 states="" state reason polls=0
  local deadline=$((SECONDS + seconds))
  while ((SECONDS <= deadline)); do
    states=$(slurm_job_states "$job")
    [[ -n $states && $states =~ ^(($want) )+$ ]] && return 0
    for state in $states; do
      [[ $state =~ ^($want)$ ]] && continue
      case $state in
        FAILED | CANCELLED | TIMEOUT | NODE_FAIL | OUT_OF_MEMORY | BOOT_FAIL | DEADLINE | PREEMPTED)
          fail "job $job: a task ended as $state ($(scontrol -o show job "$job" 2>/dev/null | grep -o 'JobId=[0-9]* ArrayJobId=[0-9]* ArrayTaskId=[0-9]*\|ExitCode=[0-9:]*' | paste -sd ' ')), expected $want" ;;
      esac
    done
    reason=$(scontrol -o show job "$job" 2>/dev/null | grep -o 'Reason=[A-Za-z_]*' | sort -u | tr '\n' ' ')
    if [[ $reason == *DependencyNeverSatisfied* ]]; then
      fail "job $job can never run: a job it depends on did not complete ($(scontrol -o show job "$job" 2>/dev/null | grep -o 'Dependency=[^ ]*' | head -1))"
    fi
    # Ten polls a second at first (short test jobs), then one (long runs).
    ((++polls < 100)) && sleep 0.1 || sleep 1
  done
  fail "job $job is '$states', expected $want after $seconds s"
}
