#!/usr/bin/env bash
# Runs every Google Benchmark program of a build folder; reports go to bench/results/<name>.json too.
set -euo pipefail
BUILD=${1:-build}
mkdir -p "$BUILD/bench_results"
status=0
for bench in "$BUILD"/*_bench; do
  [[ -x $bench ]] || continue
  name=$(basename "$bench")
  echo "== $name"
  "$bench" --benchmark_out="$BUILD/bench_results/$name.json" --benchmark_out_format=json || status=1
done
exit $status
