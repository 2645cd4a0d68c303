#!/usr/bin/env bash
# Kill points: `trigrasp experiment` and `trigrasp merge` are killed
# (SIGKILL, by strace's fault injection) before each write(2) and each
# rename(2) they make, one kill point per run, for a fresh run, a resumed
# run, a changed spec (--force on a folder of another spec, kept without
# cells/ as results/ commits them: its shared cells come back from
# trials.csv) and a merge. After each kill the same
# command, run again, must end with the bytes of a clean run, and no
# temporary (*.tmp.PID) or lock file may be left. Run by ctest (label fault):
#   experiment_kill_points.sh TRIGRASP SOURCE_DIR WORK_DIR
set -euo pipefail
trigrasp=$1 src=$2 work=$3
rm -rf "$work"
mkdir -p "$work"
fail() { echo "experiment_kill_points: $*" >&2; exit 1; }
command -v strace >/dev/null || { echo "experiment_kill_points: strace not installed; skipped"; exit 77; }
strace -f -o /dev/null -e trace=none true 2>/dev/null ||
  { echo "experiment_kill_points: ptrace not permitted here; skipped"; exit 77; }

# 2 cells of 3 short trials (A); B adds a magnitude and keeps A's cells.
spec() {
  cat <<SPEC
name = "kill"
seed = 5
trials = 3
[[objects]]
file = "$src/scenarios/objects/ellipse40.csv"
[matrix]
mu = [0.5]
methods = ["centres", "random_fc"]
position_error = [0.0]
magnitude = [$1]
engines = ["box2d"]
[protocol]
hold_time = 0.2
SPEC
}
spec 0.05 >"$work/a.toml"
spec "0.05, 0.1" >"$work/b.toml"

run() { "$trigrasp" "$@" --threads 1 --quiet 2>>"$work/log"; }
q=(--threads 1 --quiet)
# Clean runs: what every scenario must end with.
run experiment "$work/a.toml" --out "$work/clean_a"
run experiment "$work/b.toml" --out "$work/clean_b"
run experiment "$work/a.toml" --out "$work/shard1" --shard 1/2
run experiment "$work/a.toml" --out "$work/shard2" --shard 2/2

# The pre-states.
mkdir -p "$work/pre_fresh"
cp -r "$work/clean_a" "$work/pre_resumed"
rm "$work/pre_resumed/cells/$(ls "$work/pre_resumed/cells" | head -1)" "$work/pre_resumed/trials.csv"
cp -r "$work/clean_a" "$work/pre_changed"
rm -r "$work/pre_changed/cells"  # as results/ commits a folder: trials.csv holds every row
mkdir -p "$work/pre_merge"

total=0
# scenario NAME PRE CLEAN CMD...: for each syscall and each n, copies PRE to
# D, runs CMD (its output folder D) under strace killing it before its n-th
# such call, until a run ends without being killed; after each kill, reruns
# CMD plainly and compares D with CLEAN.
scenario() {
  local name=$1 pre=$2 clean=$3
  shift 3
  local d="$work/d_$name" kills=0
  for call in write rename; do
    for ((n = 1; ; n++)); do
      rm -rf "$d"
      cp -r "$pre" "$d"
      local rc=0
      strace -f -o /dev/null -e trace=write,rename,renameat,renameat2 \
        -e inject=$([[ $call == rename ]] && echo rename,renameat,renameat2 || echo write):signal=KILL:when=$n \
        "$trigrasp" "${@//@D@/$d}" >/dev/null 2>"$work/killed.log" || rc=$?
      if ((rc == 0)); then break; fi
      ((rc == 137)) || { cat "$work/killed.log" >&2; fail "$name: exit $rc with a kill before $call $n, expected 137"; }
      kills=$((kills + 1))
      "$trigrasp" "${@//@D@/$d}" 2>"$work/rerun.log" ||
        { cat "$work/rerun.log" >&2; fail "$name: the rerun after a kill before $call $n failed"; }
      leftover=$(find "$d" -name '*.tmp.*' -o -name .trigrasp.lock)
      [[ -z $leftover ]] || fail "$name: left after a kill before $call $n and a rerun: $leftover"
      diff -r "$clean" "$d" >&2 || fail "$name: a kill before $call $n and a rerun differ from the clean run"
    done
  done
  ((kills > 0)) || fail "$name: no kill point"
  echo "experiment_kill_points: $name: $kills kill points, each rerun gave the clean bytes"
  total=$((total + kills))
}

scenario fresh "$work/pre_fresh" "$work/clean_a" experiment "$work/a.toml" --out @D@ "${q[@]}"
scenario resumed "$work/pre_resumed" "$work/clean_a" experiment "$work/a.toml" --out @D@ "${q[@]}"
scenario changed "$work/pre_changed" "$work/clean_b" experiment "$work/b.toml" --out @D@ --force "${q[@]}"
scenario merge "$work/pre_merge" "$work/clean_a" merge "$work/shard1" "$work/shard2" --out @D@
echo "experiment_kill_points: $total kill points in all"
