#!/usr/bin/env bash
# SIGINT (Ctrl-C), SIGTERM and SIGHUP on `trigrasp experiment`: the finished
# cells are written with a partial trials.csv and report, a message says so
# naming the signal, the exit status is 128 + the signal, and the rerun
# resumes to the bytes of an uninterrupted run. While a run holds the folder
# a second one is refused naming its pid; a killed run's lock is taken over
# with a warning; a run of another spec into the folder is refused unless
# --force, which leaves what a fresh run writes. Also: the
# progress bar with its ETA appears when stderr is a terminal (through
# script(1), when present). Run by ctest:
#   experiment_interrupt.sh TRIGRASP SOURCE_DIR WORK_DIR
set -euo pipefail
trigrasp=$1 src=$2 work=$3
rm -rf "$work"
mkdir -p "$work"
# 24 cells of 8 short trials: long enough that the signal lands mid-run.
cat >"$work/spec.toml" <<SPEC
name = "interrupt"
seed = 7
trials = 8
[[objects]]
file = "$src/scenarios/objects/ellipse40.csv"
[matrix]
mu = [0.4, 0.6]
methods = ["centres", "random_fc"]
position_error = [0.0, 0.005, 0.01, 0.015, 0.02, 0.025]
magnitude = [0.05]
engines = ["box2d"]
[protocol]
hold_time = 0.3
SPEC
fail() { echo "experiment_interrupt: $*" >&2; exit 1; }

"$trigrasp" experiment "$work/spec.toml" --out "$work/whole" --threads 1 --quiet 2>"$work/whole.log"

declare -A status=([INT]=130 [TERM]=143 [HUP]=129)
# wait_for_cell DIR: until DIR/cells holds a file.
wait_for_cell() {
  for _ in $(seq 600); do
    [[ -n $(ls "$1/cells" 2>/dev/null) ]] && break
    sleep 0.05
  done
}
for sig in INT TERM HUP; do
  out=$work/out_$sig
  "$trigrasp" experiment "$work/spec.toml" --out "$out" --threads 1 2>"$work/interrupted_$sig.log" &
  pid=$!
  trap 'kill "$pid" 2>/dev/null || true' EXIT
  wait_for_cell "$out"
  if [[ $sig == INT ]]; then
    # One process per folder: a second run into it is refused, naming the holder.
    rc=0
    "$trigrasp" experiment "$work/spec.toml" --out "$out" --threads 1 2>"$work/second.log" || rc=$?
    ((rc == 2)) || fail "a second run into a folder in use exited $rc, expected 2"
    grep -q "$out is in use by process $pid (lock $out/.trigrasp.lock)" "$work/second.log" ||
      fail "the refusal does not name the holder's pid $pid: $(cat "$work/second.log")"
  fi
  kill -"$sig" "$pid"
  rc=0
  wait "$pid" || rc=$?
  trap - EXIT
  cat "$work/interrupted_$sig.log" >&2
  ((rc == status[$sig])) || fail "exit status $rc after SIG$sig, expected ${status[$sig]}"
  grep -q "interrupted: .* finished.* (SIG$sig)$" "$work/interrupted_$sig.log" ||
    fail "no interruption message naming SIG$sig on stderr"
  grep -q "rerun the same command to resume" "$work/interrupted_$sig.log" || fail "the message does not say how to resume"
  finished=$(ls "$out/cells" | wc -l)
  ((finished >= 1 && finished < 24)) || fail "$finished of 24 cells finished: SIG$sig did not land mid-run"
  # trials.csv holds exactly the finished cells, and the tables say they are partial.
  rows=$(($(wc -l <"$out/trials.csv") - 1))
  ((rows == finished * 8)) || fail "trials.csv has $rows rows for $finished finished cells of 8 trials"
  grep -q "PARTIAL: $((24 - finished)) of 24 cells" "$out/table2.md" || fail "table2.md does not say it is partial"
  [[ ! -e $out/.trigrasp.lock ]] || fail "the interrupted run left its lock"

  # The rerun keeps every finished cell and ends with the uninterrupted bytes.
  "$trigrasp" experiment "$work/spec.toml" --out "$out" --threads 2 2>"$work/resumed.log"
  grep -q "24 cells ($finished resumed, 0 damaged and rerun), $(((24 - finished) * 8)) trials run" "$work/resumed.log" ||
    fail "resume did not keep the $finished finished cells: $(tail -1 "$work/resumed.log")"
  diff -r "$work/whole" "$out" >&2 || fail "the run resumed after SIG$sig differs from the uninterrupted one"
  echo "experiment_interrupt: SIG$sig after $finished of 24 cells: exit ${status[$sig]}, finished cells kept, resumed to the same bytes"
done

# A run killed outright leaves its lock: the next run takes it over, saying so.
"$trigrasp" experiment "$work/spec.toml" --out "$work/killed" --threads 1 --quiet 2>/dev/null &
pid=$!
wait_for_cell "$work/killed"
kill -KILL "$pid"
wait "$pid" 2>/dev/null || true
[[ -e $work/killed/.trigrasp.lock ]] || fail "a killed run left no lock to take over"
"$trigrasp" experiment "$work/spec.toml" --out "$work/killed" --threads 1 --quiet 2>"$work/takeover.log"
grep -q "warning: took over the lock $work/killed/.trigrasp.lock of process $pid, which ended" "$work/takeover.log" ||
  fail "no warning naming the dead holder $pid: $(cat "$work/takeover.log")"
diff -r "$work/whole" "$work/killed" >&2 || fail "the run after a kill differs from the uninterrupted one"

# No silent overwrite: another spec into the folder is refused (exit 2,
# naming both), unless --force, which then leaves exactly what a fresh run
# of the new spec writes (here: the plots of mu 0.6 are gone).
sed -e 's/^seed = 7/seed = 8/' -e 's/^mu = \[0.4, 0.6\]/mu = [0.4]/' "$work/spec.toml" >"$work/other.toml"
cp -r "$work/whole" "$work/replaced"
rc=0
"$trigrasp" experiment "$work/other.toml" --out "$work/replaced" --threads 2 --quiet 2>"$work/other.log" || rc=$?
((rc == 2)) || fail "a run of another spec into a folder exited $rc, expected 2"
grep -q "holds the results of experiment 'interrupt' (spec.toml, seed 7), not of this run's experiment 'interrupt' (other.toml, seed 8) (they differ in seed, matrix); pass --force" \
  "$work/other.log" || fail "the refusal does not name both specs: $(cat "$work/other.log")"
diff -r "$work/whole" "$work/replaced" >&2 || fail "the refused run changed the folder"
"$trigrasp" experiment "$work/other.toml" --out "$work/replaced" --threads 2 --quiet --force 2>"$work/forced.log"
"$trigrasp" experiment "$work/other.toml" --out "$work/other_fresh" --threads 2 --quiet 2>/dev/null
diff -r "$work/other_fresh" "$work/replaced" >&2 || fail "--force left files the new run does not write"
echo "experiment_interrupt: a second process refused naming pid; a stale lock taken over; another spec refused, replaced with --force"

# A terminal on stderr gets a progress bar with the time left.
if command -v script >/dev/null; then
  script -qec "'$trigrasp' experiment '$work/spec.toml' --out '$work/tty' --threads 1 --quiet" /dev/null >"$work/tty.log" 2>&1 ||
    fail "the run under a terminal failed"
  grep -q "experiment interrupt \[.*\] [0-9]*/192 .*s left" "$work/tty.log" || fail "no progress bar with an ETA on a terminal"
fi
