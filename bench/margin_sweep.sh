#!/usr/bin/env bash
# Held rate of validate's regions arm against the planner's minimum quality Q
# and the disturbance magnitude (docs/protocol.md, "Margin and disturbance
# magnitude"). One `trigrasp validate` per (engine, magnitude, object, mu, Q);
# one TSV row each, appended to OUT/margin.tsv as it finishes (a rerun skips
# the rows already there).
#
#   bench/margin_sweep.sh BUILD OUT
#
# Settings from the environment (defaults in brackets):
#   TRIALS [200]  ENGINES [box2d]  MAGNITUDES [0.05]  QS [0 0.01 0.02 0.04]
#   MUS [0.3 0.5]  OBJECTS [scenarios/objects/*.csv]  SEED [1]
set -euo pipefail
build=${1:?usage: bench/margin_sweep.sh BUILD OUT}
out=${2:?usage: bench/margin_sweep.sh BUILD OUT}
trials=${TRIALS:-200}
engines=${ENGINES:-box2d}
magnitudes=${MAGNITUDES:-0.05}
qs=${QS:-0 0.01 0.02 0.04}
mus=${MUS:-0.3 0.5}
seed=${SEED:-1}
objects=${OBJECTS:-$(ls scenarios/objects/*.csv)}
bin="$build/cli/trigrasp"
mkdir -p "$out"
tsv="$out/margin.tsv"
header="object	mu	magnitude	min_quality	engine	found	held	trials	ci_low	ci_high	baseline_held	baseline_trials	min_region	note"
[ -s "$tsv" ] || printf '%s\n' "$header" > "$tsv"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for engine in $engines; do
  for m in $magnitudes; do
    for obj in $objects; do
      name=$(basename "$obj" .csv)
      for mu in $mus; do
        for q in $qs; do
          key="$name	$mu	$m	$q	$engine	"
          if grep -qF "$key" "$tsv"; then continue; fi
          if "$bin" validate --object "$obj" --mu "$mu" --min-quality "$q" --magnitude "$m" \
              --trials "$trials" --seed "$seed" --engine "$engine" --json "$tmp/v.json" 2> "$tmp/err"; then
            jq -r --arg key "$key" '$key + ([.found_grasp, .regions.held, .regions.trials,
                (.regions.ci95[0]*10000|round/10000), (.regions.ci95[1]*10000|round/10000),
                .baseline.held, .baseline.trials, (.grasp.min_region // "-"), "-"] | map(tostring) | join("\t"))' \
              "$tmp/v.json" >> "$tsv"
          else
            note=$(grep -v '^\s*$' "$tmp/err" | tail -1 | tr '\t' ' ')
            printf '%sfalse\t-\t-\t-\t-\t-\t-\t-\t%s\n' "$key" "$note" >> "$tsv"
          fi
          tail -1 "$tsv"
        done
      done
    done
  done
done
