#!/usr/bin/env bash
# Mutation test of the CI held-rate gate: applies each fault of
# sim/experiment/include/trigrasp/experiment/fault.hpp in turn (through
# TRIGRASP_FAULT, no source patched), runs the gate (ci.toml against
# results/baselines/ci.json) and records whether it fails. Writes
# WORK_DIR/mutation.md. Fails when a fault the gate must catch slips
# through; direction_dropped can only raise held rates, which a one-sided
# drop test does not look for, so it is reported but not required.
# Not in the default ctest run: configure with -DTRIGRASP_MUTATION_TESTS=ON
# and run ctest -L mutation.
#   mutation_gate.sh TRIGRASP SOURCE_DIR WORK_DIR [FAULT...]
set -euo pipefail
trigrasp=$1 src=$2 work=$3
shift 3
faults=("$@")
((${#faults[@]})) || faults=(friction_low preload_low direction_dropped regions_widened finger_mass_half settle_half
  magnitude_high stiffness_low)
not_required=" direction_dropped "
mkdir -p "$work"
report=$work/mutation.md
{
  echo "# Mutation test of the CI gate"
  echo
  echo "Gate: \`trigrasp experiment scenarios/experiments/ci.toml --check results/baselines/ci.json\` with TRIGRASP_FAULT set."
  echo
  echo "| fault | gate | rows failed | first failure |"
  echo "| :-- | :-- | --: | :-- |"
} >"$report.tmp"
missed=()
for f in "${faults[@]}"; do
  log=$work/$f.log
  rc=0
  TRIGRASP_FAULT=$f "$trigrasp" experiment "$src/scenarios/experiments/ci.toml" --out "$work/$f" --threads 2 --quiet \
    --check "$src/results/baselines/ci.json" 2>"$log" || rc=$?
  rows=$(grep -c "regression: held rate dropped" "$log" || true)
  first=$(grep -m1 "regression:" "$log" | sed 's/^trigrasp: regression: //; s/|/\\|/g' || true)
  case $rc in
    1) verdict=caught ;;
    0) verdict=missed ;;
    *) echo "mutation_gate: the gate run with $f failed with status $rc: $(tail -1 "$log")" >&2; exit 2 ;;
  esac
  echo "mutation_gate: $f: $verdict ($rows rows)"
  echo "| $f | $verdict | $rows | ${first:--} |" >>"$report.tmp"
  [[ $verdict == missed && $not_required != *" $f "* ]] && missed+=("$f")
done
mv "$report.tmp" "$report"
cat "$report"
((${#missed[@]} == 0)) || { echo "mutation_gate: the gate missed: ${missed[*]}" >&2; exit 1; }
