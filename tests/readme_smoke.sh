#!/usr/bin/env bash
# Every command the README lists, with tiny counts, each checked for exit
# status 0 and the files it promises; generate-objects must give the bytes of
# scenarios/objects and table the committed tables of results/paper. The
# silhouette import runs on an MPEG-7 PNG of the shared datasets folder
# beside the checkout and says it skips when that folder is absent. Run by
# ctest (label cli):
#   readme_smoke.sh TRIGRASP SOURCE_DIR WORK_DIR
set -euo pipefail
trigrasp=$1 src=$2 work=$3
rm -rf "$work"
mkdir -p "$work"
fail() { echo "readme_smoke: $*" >&2; exit 1; }
run() {  # run NAME ARGS...: trigrasp ARGS, stdout and stderr kept, exit 0 required
  local name=$1
  shift
  local rc=0
  "$trigrasp" "$@" >"$work/$name.out" 2>"$work/$name.err" || rc=$?
  ((rc == 0)) || { cat "$work/$name.err" >&2; fail "$name: exit status $rc"; }
}
has() { [[ -s $1 ]] || fail "missing or empty: $1"; }
obj=$src/scenarios/objects/ellipse40.csv

run demo demo --trials 2 --threads 2
grep -q "Table I" "$work/demo.out" || fail "demo: no Table I"
grep -q "Table II" "$work/demo.out" || fail "demo: no Table II"

run plan plan --object "$obj" --mu 0.3 --json "$work/plan.json" --svg "$work/plan"
has "$work/plan.json"
has "$work/plan/tpn.svg"
run fcspace fcspace --object "$obj" --mu 0.3 --threads 2 --json "$work/fcspace.json"
has "$work/fcspace.json"
run simulate simulate --object "$obj" --mu 0.5 --contacts 1.5,14.2,27.8 --json "$work/simulate.json"
has "$work/simulate.json"
run validate validate --object "$obj" --mu 0.5 --trials 2 --threads 2 --json "$work/validate.json"
has "$work/validate.json"

run judge judge --out "$work/judge" --triples 2 --threshold-triples 1 --vertex-triples 1 --objects-dir "$work/none" --threads 2
has "$work/judge/judge.json"
has "$work/judge/judge.md"
if "$trigrasp" simulate --object "$obj" --mu 0.5 --contacts 1.5,14.2,27.8 --engine bullet >/dev/null 2>&1; then
  run cross cross-engine --out "$work/cross" --triples 2 --threshold-triples 1 --vertex-triples 1 --validate-trials 1 \
    --objects-dir "$work/none" --threads 2
  has "$work/cross/report.md"
  has "$work/cross/trials.csv"
else
  echo "readme_smoke: cross-engine skipped: this build has one engine" >&2
fi

mkdir -p "$work/quality_objects"
cp "$obj" "$work/quality_objects/"
run quality quality --objects-dir "$work/quality_objects" --out "$work/quality" --threads 2
has "$work/quality/quality.md"
run scaling scaling --out "$work/scaling" --max-n 80 --brute-max-n 40 --min-time 0.001 --plan-budget 1
has "$work/scaling/scaling.md"
has "$work/scaling/scaling.svg"

run generate generate-objects --out "$work/objects"
for f in "$src"/scenarios/objects/*.csv; do
  cmp -s "$f" "$work/objects/$(basename "$f")" || fail "generate-objects: $(basename "$f") differs from scenarios/objects"
done

png=$(ls "$src"/../shared/datasets/mpeg7/*.png 2>/dev/null | head -n 1 || true)
if [[ -n $png ]]; then
  run import import-silhouette --png "$png" --points 60 --out "$work/silhouette.csv"
  has "$work/silhouette.csv"
else
  echo "readme_smoke: import-silhouette skipped: no ../shared/datasets/mpeg7 beside the checkout" >&2
fi

# table re-renders the committed paper run from its CSV to the committed bytes.
mkdir -p "$work/paper"
cp -r "$src/results/paper/." "$work/paper/"
run table table "$work/paper"
for f in table1.md table2.md summary.csv; do
  cmp -s "$src/results/paper/$f" "$work/paper/$f" || fail "table: $f differs from results/paper/$f"
done
echo "readme_smoke: every README command ran" >&2
