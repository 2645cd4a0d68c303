#!/usr/bin/env bash
# SIGINT (Ctrl-C), SIGTERM (kill, timeout, Slurm) and SIGHUP on the long
# commands other than `experiment` (experiment_interrupt.sh covers that one):
# validate, judge, cross-engine, demo, quality and scaling each write what
# they finished, marked as interrupted, say so on stderr naming the signal
# and exit 128 + the signal (130, 143, 129). Each command gets each of the
# three signals in turn (SIGNALS overrides the list). On a terminal (through
# script(1), when present) quality and scaling draw a progress bar with the
# time left. Run by ctest:
#   cli_interrupt.sh TRIGRASP SOURCE_DIR WORK_DIR
set -euo pipefail
trigrasp=$1 src=$2 work=$3
rm -rf "$work"
mkdir -p "$work"
fail() { echo "cli_interrupt: $*" >&2; exit 1; }
read -r -a signals <<<"${SIGNALS:-INT TERM HUP}"
declare -A status=([INT]=130 [TERM]=143 [HUP]=129)
next=0

# interrupt NAME ARGS...: runs trigrasp ARGS for 1.5 s, sends the next of
# the signals, and checks the exit status and the message.
interrupt() {
  local name=$1
  shift
  sig=${signals[next % ${#signals[@]}]}
  next=$((next + 1))
  "$trigrasp" "$@" >"$work/$name.out" 2>"$work/$name.err" &
  local pid=$!
  trap 'kill "$pid" 2>/dev/null || true' EXIT
  sleep 1.5
  kill -"$sig" "$pid" 2>/dev/null || fail "$name finished before the signal: make its run longer"
  local rc=0
  wait "$pid" || rc=$?
  trap - EXIT
  ((rc == status[$sig])) ||
    { cat "$work/$name.err" >&2; fail "$name: exit status $rc after SIG$sig, expected ${status[$sig]}"; }
  grep -q "^trigrasp: interrupted: .* (SIG$sig)$" "$work/$name.err" ||
    fail "$name: no interruption message naming SIG$sig on stderr"
}

objects="$src/scenarios/objects"
for round in "${!signals[@]}"; do
  next=$round # each command gets another signal each round
  interrupt validate validate --object "$objects/ellipse40.csv" --mu 0.5 --trials 1000000 --json "$work/validate.json" \
    --threads 1
  grep -q '"interrupted": true' "$work/validate.json" || fail "validate.json does not say it is interrupted"
  grep -q "trials per arm finished, written to $work/validate.json" "$work/validate.err" || fail "validate: message"

  interrupt judge judge --out "$work/judge" --objects "$objects/ellipse40.csv" --triples 100000 --threads 1
  grep -q '"interrupted": true' "$work/judge/judge.json" || fail "judge.json does not say it is interrupted"
  grep -q "Interrupted: partial" "$work/judge/judge.md" || fail "judge.md does not say it is partial"

  interrupt cross_engine cross-engine --out "$work/cross" --objects-dir "$work/no_objects" --triples 100000 \
    --validate-trials 0 --threads 1
  grep -q '"interrupted": true' "$work/cross/report.json" || fail "cross-engine report.json does not say it is interrupted"

  interrupt demo demo --trials 1000000 --engine box2d --threads 1
  grep -q "interrupted: the rows above hold the trials that finished" "$work/demo.err" || fail "demo: message"

  mus=(0.15 0.2 0.25 0.3 0.35 0.4 0.45 0.5 0.6 0.7 0.8 0.9 1.0 1.2 1.5 2.0)
  nobjects=$(ls "$objects"/*.csv | wc -l)
  interrupt quality quality --objects-dir "$objects" --mu "${mus[@]}" --out "$work/quality" --threads 1
  grep -q '"interrupted": true' "$work/quality/quality.json" || fail "quality.json does not say it is interrupted"
  grep -q "Interrupted: partial.* of $((${#mus[@]} * nobjects)) object and mu pairs measured" \
    "$work/quality/quality.md" || fail "quality.md does not say it is partial"

  interrupt scaling scaling --out "$work/scaling" --max-n 1000000 --min-time 0.05
  grep -q '"interrupted": true' "$work/scaling/scaling.json" || fail "scaling.json does not say it is interrupted"
  grep -q "Interrupted: partial, [0-9]* of 28 sizes measured" "$work/scaling/scaling.md" ||
    fail "scaling.md does not say it is partial"
done

# A terminal on stderr gets a progress bar with the time left.
if command -v script >/dev/null; then
  script -qec "'$trigrasp' quality --objects-dir '$objects' --out '$work/quality_tty' --threads 1" /dev/null \
    >"$work/quality_tty.log" 2>&1 || fail "quality under a terminal failed"
  grep -aq "quality \[.*\] [0-9]*/$((2 * nobjects)) .*s left" "$work/quality_tty.log" || fail "quality: no progress bar with an ETA"
  script -qec "'$trigrasp' scaling --out '$work/scaling_tty' --max-n 100 --min-time 0.01" /dev/null \
    >"$work/scaling_tty.log" 2>&1 || fail "scaling under a terminal failed"
  grep -aq "scaling \[.*\] [0-9]*/4 .*s left" "$work/scaling_tty.log" || fail "scaling: no progress bar with an ETA"
fi
echo "cli_interrupt: validate, judge, cross-engine, demo, quality and scaling, each stopped by ${signals[*]/#/SIG}: exit 128 + the signal with a message naming it, finished work written and marked"
