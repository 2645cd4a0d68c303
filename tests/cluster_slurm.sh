#!/usr/bin/env bash
# A one-node Slurm cluster on localhost, private to this test
# (scenarios/experiments/slurm_local.sh: its own slurm.conf, munge key,
# sockets, ports and spool in WORK_DIR; munged, slurmctld and slurmd started
# by hand, stopped by pid on every exit). It
# runs a small experiment as an array job of 4 shards plus a merge job with
# --dependency=afterok, cancels shard 2 mid-way (scancel: SIGTERM; the task
# writes its finished cells, marked partial, and says so), resubmits it
# alone, and checks that it resumed without losing or repeating a trial and that the
# merged folder has the bytes of the unsharded run
# (.ci/experiment_merge_check.cmake); then that waiting for the merge of
# tasks that fail (exit 3) fails at once with a message. Exit 77 (ctest SKIP_RETURN_CODE) when
# the Slurm or munge programs are absent or the test is not root.
#   cluster_slurm.sh TRIGRASP SOURCE_DIR WORK_DIR
set -euo pipefail
trigrasp=$1 src=$2 work=$3
for p in munged slurmctld slurmd sbatch scontrol scancel sinfo; do
  command -v "$p" >/dev/null || { echo "cluster_slurm: $p not installed (.ci/install-deps installs it); skipped"; exit 77; }
done
((EUID == 0)) || { echo "cluster_slurm: needs root to run slurmd; skipped"; exit 77; }
. "$src/tests/cluster_common.sh"
. "$src/scenarios/experiments/slurm_local.sh"
cluster_setup "$work"
trap slurm_local_down EXIT
fail() {
  echo "cluster_slurm: $*" >&2
  for f in "$work"/slurm/*.log "$work"/logs/*.log; do [[ -f $f ]] && { echo "== $f" >&2; tail -20 "$f" >&2; }; done
  exit 1
}
mkdir -p "$work/slurm" "$work/logs"
slurm_local_up "$work/slurm"

shards=$work/shards
export TRIGRASP=$trigrasp
cd "$work/logs"
jid=$(sbatch --parsable --array=1-4 --cpus-per-task=1 "$src/scenarios/experiments/slurm_array.sh" "$spec" "$shards")
slurm_jobs+=("$jid")
merge=$(sbatch --parsable --dependency=afterok:"$jid" --output=merge-%j.log --wrap "'$trigrasp' merge $shards/shard-1 $shards/shard-2 $shards/shard-3 $shards/shard-4 --out $work/merged")
slurm_jobs+=("$merge")

# Cancel shard 2 once it has finished a cell, before it finishes them all.
for _ in $(seq 6000); do
  [[ -n $(ls "$shards/shard-2/cells" 2>/dev/null) ]] && break
  sleep 0.05
done
scancel "${jid}_2"
slurm_wait_job "${jid}_2" "CANCELLED" 60
# scancel sends SIGTERM: the task writes its finished cells into trials.csv
# and a report marked partial, says so, and exits 143 before Slurm's SIGKILL.
log2=$work/logs/trigrasp-experiment-${jid}_2.log
for _ in $(seq 600); do
  grep -q "^trigrasp: interrupted: " "$log2" 2>/dev/null && break
  sleep 0.05
done
grep -q "^trigrasp: interrupted: .* finished .* (SIGTERM)$" "$log2" ||
  fail "the cancelled task did not say it was stopped by SIGTERM: $(tail -2 "$log2")"
kept=$(ls "$shards/shard-2/cells" | wc -l)
((kept >= 1 && kept < cells_per_shard)) || fail "shard 2 had $kept of $cells_per_shard cells when cancelled: not mid-way"
rows=$(($(wc -l <"$shards/shard-2/trials.csv") - 1))
((rows == kept * trials)) || fail "the cancelled shard's trials.csv has $rows rows for $kept finished cells of $trials trials"
grep -q "PARTIAL" "$shards/shard-2/table2.md" || fail "the cancelled shard's report does not say it is partial"
slurm_wait_job "$jid" "COMPLETED|CANCELLED" 900
# The first merge can never run now (its dependency failed): replace it.
scancel "$merge"
jid2=$(sbatch --parsable --array=2 --cpus-per-task=1 "$src/scenarios/experiments/slurm_array.sh" "$spec" "$shards" 4)
slurm_jobs+=("$jid2")
merge=$(sbatch --parsable --dependency=afterok:"$jid2" --output=merge-%j.log --wrap "'$trigrasp' merge $shards/shard-1 $shards/shard-2 $shards/shard-3 $shards/shard-4 --out $work/merged")
slurm_jobs+=("$merge")
slurm_wait_job "$jid2" "COMPLETED" 900
slurm_wait_job "$merge" "COMPLETED" 600
log=$work/logs/trigrasp-experiment-${jid2}_2.log
grep -q "$cells_per_shard cells ($kept resumed, 0 damaged and rerun), $(((cells_per_shard - kept) * trials)) trials run" "$log" ||
  fail "the resubmitted shard did not resume from its $kept cells: $(tail -1 "$log")"
echo "cluster_slurm: shard 2 cancelled (SIGTERM) after $kept of $cells_per_shard cells, kept in a partial trials.csv ($rows rows), resubmitted, resumed them"

cluster_compare "$work/merged"
echo "cluster_slurm: array of 4 + dependent merge on a private cluster: merged bytes equal the unsharded run"

# Tasks that fail (exit 3 here): waiting for the dependent merge must fail at
# once, naming the job, not last until the timeout.
cat >"$work/exit3.sh" <<'SH'
#!/usr/bin/env bash
exit 3
SH
chmod +x "$work/exit3.sh"
bad=$(TRIGRASP=$work/exit3.sh sbatch --parsable --array=1-2 --cpus-per-task=1 "$src/scenarios/experiments/slurm_array.sh" "$spec" "$work/bad")
slurm_jobs+=("$bad")
bad_merge=$(sbatch --parsable --dependency=afterok:"$bad" --output=merge-%j.log --wrap "'$trigrasp' merge $work/bad/shard-1 $work/bad/shard-2 --out $work/bad/merged")
slurm_jobs+=("$bad_merge")
t0=$SECONDS
message=$( (fail() { echo "$*"; exit 1; }; slurm_wait_job "$bad_merge" "COMPLETED" 300) ) &&
  fail "waiting for the merge of failed tasks succeeded: $message"
((SECONDS - t0 < 60)) || fail "waiting for the merge of failed tasks took $((SECONDS - t0)) s: $message"
[[ $message == *"job $bad_merge can never run"* ]] || fail "no message naming the merge that cannot run: $message"
echo "cluster_slurm: tasks that exit 3 make the wait for their merge fail in $((SECONDS - t0)) s: $message"
