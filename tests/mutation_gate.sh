#!/usr/bin/env bash
# Mutation test of the CI regression gate: applies each fault of
# sim/fault/include/trigrasp/fault/fault.hpp in turn (through
# TRIGRASP_FAULT, no source patched), runs the gate (ci.toml against
# results/baselines/ci.json) and records whether it fails and by which rows
# and measures (from the gate.md it leaves). Writes WORK_DIR/mutation.md.
# Fails when more than one fault slips through (at least 15 of 16 must be
# caught), or when a gate run fails for another reason than a regression.
# Not in the default ctest run: configure with -DTRIGRASP_MUTATION_TESTS=ON
# and run ctest -L mutation. MUTATION_REUSE=1 keeps the verdicts of faults
# already run in WORK_DIR (WORK_DIR/FAULT.rc).
#   mutation_gate.sh TRIGRASP SOURCE_DIR WORK_DIR [FAULT...]
set -euo pipefail
trigrasp=$1 src=$2 work=$3
shift 3
faults=("$@")
((${#faults[@]})) || faults=(box2d_friction_low box2d_time_step bullet_finger_radius bullet_iterations preload_low
  damping_low stiffness_low settle_half magnitude_high torque_dropped direction_dropped cone_wide margin_ignored
  regions_widened normals_rotated seed_shift error_draw_half)
mkdir -p "$work"
report=$work/mutation.md
{
  echo "# Mutation test of the CI gate"
  echo
  echo "Gate: \`trigrasp experiment scenarios/experiments/ci.toml --check results/baselines/ci.json\` with TRIGRASP_FAULT set."
  echo
  echo "| fault | gate | moves | rows behind them | measures (moves each) | most significant move |"
  echo "| :-- | :-- | --: | --: | :-- | :-- |"
} >"$report.tmp"
missed=()
for f in "${faults[@]}"; do
  log=$work/$f.log
  rc=0
  start=$SECONDS
  if [[ ${MUTATION_REUSE:-} == 1 && -f $work/$f.rc ]]; then
    rc=$(<"$work/$f.rc")  # a finished run of this fault (MUTATION_REUSE=1 resumes an interrupted test)
  else
    TRIGRASP_FAULT=$f "$trigrasp" experiment "$src/scenarios/experiments/ci.toml" --out "$work/$f" --threads 2 --quiet \
      --restart --check "$src/results/baselines/ci.json" 2>"$log" || rc=$?
    echo "$rc" >"$work/$f.rc"
  fi
  case $rc in
    1) verdict=caught ;;
    0) verdict=missed ;;
    *) echo "mutation_gate: the gate run with $f failed with status $rc: $(tail -1 "$log")" >&2; exit 2 ;;
  esac
  moves=0 measures=- first=- rows=0
  if [[ -f $work/$f/gate.md ]]; then
    # Table 1, the moves; table 2, the rows behind them:
    # | row | measure | baseline | now | effect | p | direction |
    tables=$(awk '/^\| row \|/ {t++} /^\| / && !/^\| row \|/ && !/^\| :--/ {print t "\t" $0}' "$work/$f/gate.md")
    table=$(awk -F'\t' '$1 == 1 {print $2}' <<<"$tables")
    moves=$(grep -c . <<<"$table" || true)
    rows=$(awk -F'\t' '$1 == 2' <<<"$tables" | grep -c . || true)
    measures=$(awk -F' [|] ' '{print $2 " " $7}' <<<"$table" | sed 's/ |$//' | sort | uniq -c |
      awk '{printf "%s%s %s (%d)", (NR>1?", ":""), $2, $3, $1}')
    first=$(awk -F' [|] ' '{p=$6; if (p=="exact check") p=0; print p "\t" $0}' <<<"$table" | sort -g |
      awk 'NR == 1' | cut -f2 | sed 's/^| //; s/ |$//; s/ | /: /; s/|/\//g' | cut -c1-160)
  fi
  echo "mutation_gate: $f: $verdict ($moves moves, $((SECONDS - start)) s)"
  echo "| $f | $verdict | $moves | $rows | ${measures:--} | ${first:--} |" >>"$report.tmp"
  [[ $verdict == missed ]] && missed+=("$f")
done
mv "$report.tmp" "$report"
cat "$report"
echo "mutation_gate: caught $((${#faults[@]} - ${#missed[@]})) of ${#faults[@]}${missed[*]:+; missed: ${missed[*]}}"
((${#missed[@]} <= 1)) || { echo "mutation_gate: the gate missed more than one fault: ${missed[*]}" >&2; exit 1; }
