#!/usr/bin/env bash
# Runs every Google Benchmark program of a build folder (`make bench`). Each program's JSON report
# goes to bench/results/<name>.json and scripts/bench_summary.py turns them into
# bench/results/summary.md (the figures docs/speed.md and README.md are copied from).
# Usage: scripts/run_benchmarks.sh [BUILD] [--benchmark_filter=... or other Google Benchmark flags]
set -euo pipefail
repo_dir="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD=${1:-build}
shift || true
out="$repo_dir/bench/results"
mkdir -p "$out"
# The commit measured; "+dirty" when files other than these reports differ from it.
commit=$(git -C "$repo_dir" rev-parse --short HEAD 2>/dev/null || echo unknown)
if [[ -n $(git -C "$repo_dir" status --porcelain -- . ':!bench/results' 2>/dev/null) ]]; then
  commit="$commit+dirty"
fi
status=0
for bench in "$BUILD"/*_bench; do
  [[ -x $bench ]] || continue
  name=$(basename "$bench")
  echo "== $name"
  # Written to a temporary name: a killed run leaves the previous report in place.
  if "$bench" --benchmark_out="$out/$name.json.tmp" --benchmark_out_format=json "$@"; then
    mv "$out/$name.json.tmp" "$out/$name.json"
  else
    rm -f "$out/$name.json.tmp"
    status=1
  fi
done
echo "$commit" > "$out/commit.txt"
/usr/bin/env python3 "$repo_dir/scripts/bench_summary.py" "$out" > "$out/summary.md.tmp"
mv "$out/summary.md.tmp" "$out/summary.md"
echo "bench: reports in $out, figures in $out/summary.md"
exit $status
