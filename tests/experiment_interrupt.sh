#!/usr/bin/env bash
# Ctrl-C on `trigrasp experiment`: the finished cells are written with a
# partial trials.csv and report, a message says so, the exit status is 130,
# and the rerun resumes to the bytes of an uninterrupted run. Also: the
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

"$trigrasp" experiment "$work/spec.toml" --out "$work/out" --threads 1 2>"$work/interrupted.log" &
pid=$!
trap 'kill "$pid" 2>/dev/null || true' EXIT
for _ in $(seq 600); do
  [[ -n $(ls "$work/out/cells" 2>/dev/null) ]] && break
  sleep 0.05
done
kill -INT "$pid"
rc=0
wait "$pid" || rc=$?
trap - EXIT
cat "$work/interrupted.log" >&2
((rc == 130)) || fail "exit status $rc after SIGINT, expected 130"
grep -q "interrupted: .* finished" "$work/interrupted.log" || fail "no interruption message on stderr"
grep -q "rerun the same command to resume" "$work/interrupted.log" || fail "the message does not say how to resume"
finished=$(ls "$work/out/cells" | wc -l)
((finished >= 1 && finished < 24)) || fail "$finished of 24 cells finished: the signal did not land mid-run"
# trials.csv holds exactly the finished cells, and the tables say they are partial.
rows=$(($(wc -l <"$work/out/trials.csv") - 1))
((rows == finished * 8)) || fail "trials.csv has $rows rows for $finished finished cells of 8 trials"
grep -q "PARTIAL: $((24 - finished)) of 24 cells" "$work/out/table2.md" || fail "table2.md does not say it is partial"

# The rerun keeps every finished cell and ends with the uninterrupted bytes.
"$trigrasp" experiment "$work/spec.toml" --out "$work/out" --threads 2 2>"$work/resumed.log"
grep -q "24 cells ($finished resumed, 0 damaged and rerun), $(((24 - finished) * 8)) trials run" "$work/resumed.log" ||
  fail "resume did not keep the $finished finished cells: $(tail -1 "$work/resumed.log")"
diff -r "$work/whole" "$work/out" >&2 || fail "the resumed run differs from the uninterrupted one"

# A terminal on stderr gets a progress bar with the time left.
if command -v script >/dev/null; then
  script -qec "'$trigrasp' experiment '$work/spec.toml' --out '$work/tty' --threads 1 --quiet" /dev/null >"$work/tty.log" 2>&1 ||
    fail "the run under a terminal failed"
  grep -q "experiment interrupt \[.*\] [0-9]*/192 .*s left" "$work/tty.log" || fail "no progress bar with an ETA on a terminal"
fi
echo "experiment_interrupt: SIGINT after $finished of 24 cells: exit 130, finished cells kept, resumed to the same bytes"
