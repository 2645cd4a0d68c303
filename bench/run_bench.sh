#!/usr/bin/env bash
# Runs one Google Benchmark suite (BENCH, default bench_planner; also
# bench_sim, bench_bullet) and writes its JSON (with the compiler, flags, CPU
# and load average in the context block) and text to results/bench/.
# Usage: [BENCH=bench_sim] bench/run_bench.sh [BUILD_DIR] [extra benchmark flags...]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$root/build}"
shift || true
name="${BENCH:-bench_planner}"
bin="$build/bench/$name"
if [[ ! -x "$bin" ]]; then
  echo "run_bench.sh: $bin not found; build first: cmake -S $root -B $build -DCMAKE_BUILD_TYPE=Release && cmake --build $build -j2" >&2
  exit 2
fi
out="$root/results/bench"
mkdir -p "$out"
cpu="$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//')"
load="$(cut -d' ' -f1-3 /proc/loadavg)"
"$bin" --benchmark_out="$out/$name.json.tmp" --benchmark_out_format=json \
  --benchmark_context=cpu_model="$cpu" --benchmark_context=load_average_before="$load" "$@" | tee "$out/$name.txt.tmp"
# No host names or machine paths in committed results.
sed -e 's|"host_name": "[^"]*"|"host_name": "(omitted)"|' \
    -e "s|\"executable\": \"[^\"]*\"|\"executable\": \"bench/$name\"|" \
    "$out/$name.json.tmp" > "$out/$name.json"
rm "$out/$name.json.tmp"
mv "$out/$name.txt.tmp" "$out/$name.txt"
echo "run_bench.sh: wrote $out/$name.json and $name.txt (load average before: $load)"
