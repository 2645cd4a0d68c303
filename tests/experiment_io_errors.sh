#!/usr/bin/env bash
# I/O failures on real file systems: a full tmpfs and a read-only bind
# mount. Each failure names the OS's reason ("No space left on device",
# "Read-only file system") and exits 4 (not 2, bad input); the outputs a
# command had written before stay as they were (all or nothing: `plan --svg
# D --json P`), no temporary is left, and an unwritable experiment folder is
# refused before any trial. Needs root (mount); exit 77 (skipped) when mount
# is not permitted. Run by ctest (label fault):
#   experiment_io_errors.sh TRIGRASP SOURCE_DIR WORK_DIR
set -euo pipefail
trigrasp=$1 src=$2 work=$3
rm -rf "$work"
mkdir -p "$work/full" "$work/ro_src" "$work/ro"
fail() { echo "experiment_io_errors: $*" >&2; exit 1; }
mount -t tmpfs -o size=512k tmpfs "$work/full" 2>/dev/null ||
  { echo "experiment_io_errors: mount not permitted here; skipped"; exit 77; }
cleanup() { umount "$work/ro" 2>/dev/null || true; umount "$work/full" 2>/dev/null || true; }
trap cleanup EXIT
ellipse=$src/scenarios/objects/ellipse40.csv
cat >"$work/spec.toml" <<SPEC
name = "io"
seed = 3
trials = 2
[[objects]]
file = "$ellipse"
[matrix]
mu = [0.5]
methods = ["centres"]
position_error = [0.0]
magnitude = [0.05]
engines = ["box2d"]
[protocol]
hold_time = 0.2
SPEC

# expect_io_error NAME STATUS_FILE LOG REASON: exit 4, one line naming REASON.
expect_io_error() {
  local name=$1 rc=$2 log=$3 reason=$4
  ((rc == 4)) || { cat "$log" >&2; fail "$name: exit $rc, expected 4 (I/O error)"; }
  grep -q "$reason" "$log" || fail "$name: the message does not name '$reason': $(cat "$log")"
  (($(wc -l <"$log") == 1)) || fail "$name: more than one line on stderr: $(cat "$log")"
}

# A full tmpfs: plan's figures of a first run stay when the second cannot
# write them all.
"$trigrasp" plan --object "$ellipse" --mu 0.5 --svg "$work/full/figs" --json "$work/full/plan.json" >/dev/null
before=$(cd "$work/full" && find figs plan.json -type f -exec sha256sum {} + | sort)
head -c 100000000 /dev/zero >"$work/full/filler" 2>/dev/null || true # fills what is left
rc=0
"$trigrasp" plan --object "$ellipse" --mu 0.4 --svg "$work/full/figs" --json "$work/full/plan.json" \
  >/dev/null 2>"$work/plan_full.log" || rc=$?
expect_io_error "plan on a full disk" "$rc" "$work/plan_full.log" "No space left on device"
after=$(cd "$work/full" && find figs plan.json -type f -exec sha256sum {} + | sort)
[[ $before == "$after" ]] || fail "a plan that could not write its files changed the earlier ones"
[[ -z $(find "$work/full" -name '*.tmp.*') ]] || fail "a failed write left a temporary"
rc=0
"$trigrasp" experiment "$work/spec.toml" --out "$work/full/exp" --threads 1 --quiet 2>"$work/exp_full.log" || rc=$?
expect_io_error "experiment on a full disk" "$rc" "$work/exp_full.log" "No space left on device"
rm "$work/full/filler"

# A read-only bind mount holding an experiment folder and plan's outputs.
"$trigrasp" experiment "$work/spec.toml" --out "$work/ro_src/exp" --threads 1 --quiet 2>/dev/null
"$trigrasp" plan --object "$ellipse" --mu 0.5 --svg "$work/ro_src/figs" --json "$work/ro_src/plan.json" >/dev/null
mount --bind "$work/ro_src" "$work/ro"
mount -o remount,bind,ro "$work/ro" 2>/dev/null || { echo "experiment_io_errors: read-only remount not permitted; skipped"; exit 77; }
snapshot=$(cd "$work/ro_src" && find . -type f -exec sha256sum {} + | sort)
# One read-only file among several: the figures a plan writes elsewhere
# first are not kept when its JSON cannot be written.
mkdir -p "$work/figs"
"$trigrasp" plan --object "$ellipse" --mu 0.5 --svg "$work/figs" >/dev/null
figs=$(cd "$work/figs" && sha256sum ./*.svg)
rc=0
"$trigrasp" plan --object "$ellipse" --mu 0.4 --svg "$work/figs" --json "$work/ro/plan.json" >/dev/null \
  2>"$work/plan_ro.log" || rc=$?
expect_io_error "plan into a read-only folder" "$rc" "$work/plan_ro.log" "Read-only file system"
[[ $figs == "$(cd "$work/figs" && sha256sum ./*.svg)" ]] || fail "the figures of the failed plan replaced the earlier ones"
[[ -z $(find "$work/figs" -name '*.tmp.*') ]] || fail "the failed plan left a temporary"
# experiment, table and merge refuse the read-only folder before any work.
rc=0
"$trigrasp" experiment "$work/spec.toml" --out "$work/ro/exp" --threads 1 2>"$work/exp_ro.log" || rc=$?
expect_io_error "experiment into a read-only folder" "$rc" "$work/exp_ro.log" "Read-only file system"
rc=0
"$trigrasp" table "$work/ro/exp" 2>"$work/table_ro.log" || rc=$?
expect_io_error "table of a read-only folder" "$rc" "$work/table_ro.log" "Read-only file system"
rc=0
"$trigrasp" merge "$work/ro_src/exp" --out "$work/ro/merged" 2>"$work/merge_ro.log" || rc=$?
expect_io_error "merge into a read-only folder" "$rc" "$work/merge_ro.log" "Read-only file system"
[[ $snapshot == "$(cd "$work/ro_src" && find . -type f -exec sha256sum {} + | sort)" ]] ||
  fail "the read-only folder changed"
echo "experiment_io_errors: full tmpfs and read-only bind mount: exit 4 naming the OS's reason, earlier outputs kept, no temporary left"
