#!/usr/bin/env bash
# Runs the planner's Google Benchmark suite and writes its JSON (with the
# compiler, flags and CPU in the context block) to results/bench/.
# Usage: bench/run_bench.sh [BUILD_DIR] [extra benchmark flags...]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$root/build}"
shift || true
bin="$build/bench/bench_planner"
if [[ ! -x "$bin" ]]; then
  echo "run_bench.sh: $bin not found; build first: cmake -S $root -B $build -DCMAKE_BUILD_TYPE=Release && cmake --build $build -j2" >&2
  exit 2
fi
out="$root/results/bench"
mkdir -p "$out"
cpu="$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//')"
"$bin" --benchmark_out="$out/bench_planner.json.tmp" --benchmark_out_format=json \
  --benchmark_context=cpu_model="$cpu" "$@" | tee "$out/bench_planner.txt.tmp"
# No host names or machine paths in committed results.
sed -e 's|"host_name": "[^"]*"|"host_name": "(omitted)"|' \
    -e 's|"executable": "[^"]*"|"executable": "bench/bench_planner"|' \
    "$out/bench_planner.json.tmp" > "$out/bench_planner.json"
rm "$out/bench_planner.json.tmp"
mv "$out/bench_planner.txt.tmp" "$out/bench_planner.txt"
echo "run_bench.sh: wrote $out/bench_planner.json and bench_planner.txt"
