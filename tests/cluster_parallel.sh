#!/usr/bin/env bash
# The GNU parallel recipe of docs/experiments.md on one machine: 4 shards,
# 2 at a time, then merge. A killed shard (one cell file deleted, one cut
# short) is rerun by running the same recipe again: every shard resumes,
# only the lost cells run, and the merged folder has the bytes of the
# unsharded run (.ci/experiment_merge_check.cmake). Exit 77 (ctest
# SKIP_RETURN_CODE) when parallel is absent.
#   cluster_parallel.sh TRIGRASP SOURCE_DIR WORK_DIR
set -euo pipefail
trigrasp=$1 src=$2 work=$3
command -v parallel >/dev/null || { echo "cluster_parallel: GNU parallel not installed; skipped"; exit 77; }
fail() { echo "cluster_parallel: $*" >&2; exit 1; }
. "$src/tests/cluster_common.sh"
cluster_setup "$work"
shards=$work/shards
recipe() {
  parallel --will-cite --halt now,fail=1 -j2 "'$trigrasp' experiment '$spec' --shard {}/4 --threads 1 --quiet --out '$shards/shard-{}' 2>'$work/shard-{}.log'" ::: 1 2 3 4 &&
    "$trigrasp" merge "$shards"/shard-* --out "$work/merged"
}
recipe || fail "the recipe failed"
# A shard killed mid-way: one cell never written, one cut short, and no
# trials.csv assembled yet (else the lost cell would be written back from it).
cells=("$shards"/shard-2/cells/*.csv)
rm "${cells[0]}" "$shards/shard-2/trials.csv"
# Cut inside the second trial row: past the fingerprint, the header and one row.
keep=$(($(head -n 3 "${cells[1]}" | wc -c) + 20))
head -c "$keep" "${cells[1]}" >"$work/cut" && mv "$work/cut" "${cells[1]}"
recipe || fail "the rerun of the recipe failed"
grep -q "warning: cell file .* truncated" "$work/shard-2.log" || fail "shard 2 did not warn about the cut cell"
grep -q "$cells_per_shard cells ($((cells_per_shard - 2)) resumed, 1 damaged and rerun), $((2 * trials)) trials run" "$work/shard-2.log" ||
  fail "shard 2 did not resume: $(tail -1 "$work/shard-2.log")"
for k in 1 3 4; do
  grep -q "$cells_per_shard cells ($cells_per_shard resumed, 0 damaged and rerun), 0 trials run" "$work/shard-$k.log" ||
    fail "shard $k ran again: $(tail -1 "$work/shard-$k.log")"
done
cluster_compare "$work/merged"
echo "cluster_parallel: 4 shards with GNU parallel, one killed and resumed: merged bytes equal the unsharded run"
