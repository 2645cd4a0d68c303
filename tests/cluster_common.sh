# Shared by the cluster tests (cluster_slurm.sh, cluster_parallel.sh): a small
# spec, the unsharded reference run, and the byte comparison of a merged
# folder through .ci/experiment_merge_check.cmake. Sourced; expects $trigrasp,
# $src and a fail function.

# 32 cells of 10 short trials: 8 cells per shard of 4, each shard a few
# seconds on one core, so a task can be cancelled mid-way.
cells_per_shard=8
trials=10
cluster_setup() {
  work=$1
  rm -rf "$work"
  mkdir -p "$work"
  spec=$work/spec.toml
  cat >"$spec" <<SPEC
name = "cluster"
seed = 11
trials = $trials
[[objects]]
file = "$src/scenarios/objects/ellipse40.csv"
[[objects]]
file = "$src/scenarios/objects/blob223.csv"
[matrix]
mu = [0.4, 0.6]
methods = ["regions", "centres", "best_quality", "random_fc"]
position_error = [0.01]
magnitude = [0.05, 0.1]
engines = ["box2d"]
[protocol]
hold_time = 0.5
SPEC
}

# Compares the merged folder $1 with an unsharded run of the spec.
cluster_compare() {
  "$trigrasp" experiment "$spec" --out "$work/whole" --threads 2 --quiet 2>"$work/whole.log" ||
    fail "the unsharded run failed: $(tail -1 "$work/whole.log")"
  cmake -DTRIGRASP="$trigrasp" -DOUT="$work" -DWHOLE="$work/whole" -DMERGED="$1" \
    -DSHARDS="$work/shards/shard-1;$work/shards/shard-2;$work/shards/shard-3;$work/shards/shard-4" \
    -P "$src/.ci/experiment_merge_check.cmake" || fail "the merged folder differs from the unsharded run"
}
