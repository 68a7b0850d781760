#!/usr/bin/env bash
# Runs the benchmarks and writes bench/results/step.csv (medians of 3), with
# the machine's CPU model on the first line.
#   bench/run.sh [extra Google Benchmark flags]
set -euo pipefail
cd "$(dirname "$0")/.."
[ -x build/bench/bench_step ] || tools/build.sh
mkdir -p bench/results
out=bench/results/step.csv
tmp=$(mktemp)
build/bench/bench_step --benchmark_repetitions=3 --benchmark_report_aggregates_only=true \
  --benchmark_out="$tmp" --benchmark_out_format=csv "$@"
{
  echo "# cpu: $(lscpu | sed -n 's/^Model name: *//p' | head -1), $(nproc) cores; $(date -u +%Y-%m-%d)"
  sed -n '/^name,/,$p' "$tmp"
} > "$out"
rm -f "$tmp"
echo "wrote $out"
