#!/usr/bin/env bash
# Runs an experiment spec through the Slurm path on this one machine: a
# private one-node cluster (slurm_local.sh: its own slurm.conf, munge key and
# daemons in WORK/slurm, stopped by pid on every exit), an array job of N
# shards of one CPU each (slurm_array.sh), and a merge job into OUT with
# --dependency=afterok. CPUS (default 1) is each task's --cpus-per-task and
# threads: with 2 on a 2-CPU node the tasks run one after the other on both. Waits for the merge, and fails at once, naming the
# job, when a task fails (the merge could then never run). Needs root and the
# Slurm and munge programs (.ci/install-deps installs them). Run it with nice
# on a shared machine: the daemons, hence the tasks, inherit it.
#
#   nice scenarios/experiments/slurm_local_run.sh build/cli/trigrasp \
#       scenarios/experiments/robustness.toml results/robustness 2 build/robustness-slurm 2
#
# Rerunning the same line resumes every shard from its finished cells.
set -euo pipefail
usage="usage: slurm_local_run.sh TRIGRASP SPEC OUT N WORK [CPUS]"
trigrasp=$(realpath "${1:?$usage}")
spec=$(realpath "${2:?$usage}")
out=$(realpath -m "${3:?$usage}")
n=${4:?$usage}
work=$(realpath -m "${5:?$usage}")
cpus=${6:-1}
here=$(cd "$(dirname "$0")" && pwd)
fail() {
  echo "slurm_local_run: $*" >&2
  for f in "$work"/logs/*.log; do [[ -f $f ]] && { echo "== $f" >&2; tail -5 "$f" >&2; }; done
  exit 1
}
. "$here/slurm_local.sh"
trap slurm_local_down EXIT
mkdir -p "$work/logs" "$work/slurm"
slurm_local_up "$work/slurm"
export TRIGRASP=$trigrasp
cd "$work/logs"
start=$(date +%s)
jid=$(sbatch --parsable --array=1-"$n" --cpus-per-task="$cpus" "$here/slurm_array.sh" "$spec" "$work/shards")
slurm_jobs+=("$jid")
shard_dirs=""
for k in $(seq "$n"); do shard_dirs+=" '$work/shards/shard-$k'"; done
merge=$(sbatch --parsable --dependency=afterok:"$jid" --output=merge-%j.log --wrap "'$trigrasp' merge$shard_dirs --out '$out'")
slurm_jobs+=("$merge")
echo "slurm_local_run: array job $jid ($n shards of $spec), merge job $merge into $out"
slurm_wait_job "$merge" "COMPLETED" $((24 * 3600))
echo "slurm_local_run: merged into $out in $(($(date +%s) - start)) s"
for f in "$work"/logs/trigrasp-experiment-*.log; do tail -n 1 "$f"; done
