#!/usr/bin/env bash
# Every benchmark, one command (about 20 minutes on 2 cores); results with the
# machine's CPU model on their first line:
#   bench/results/step.csv        Google Benchmark, medians of 3: ns per
#                                 particle-step per law and effect, 1k-1M disks,
#                                 1 and 2 threads, memory per disk
#   bench/results/output.csv      bench/output_overhead.sh: a 100k-step run with
#                                 and without VTK every 1% + HDF5 every 100 steps
#   bench/results/whole_runs.csv  bench/whole_runs.sh: the full-size biaxial tests
#   bench/run.sh [Google Benchmark flags, e.g. --benchmark_filter=threads]
# With flags only the step benchmarks run. Run it on a quiet machine: the
# ratios compare rows of one run, but a busy second core spoils the 2-thread rows.
set -euo pipefail
cd "$(dirname "$0")/.."
[ -x build/bench/bench_step ] || tools/build.sh
mkdir -p bench/results
out=bench/results/step.csv
tmp=$(mktemp)
trap 'rm -f "$tmp"' EXIT
# Repetitions interleaved at random: a slow spell of the shared host (it
# happens, for minutes, +40%) then spreads over the cases instead of one case.
build/bench/bench_step --benchmark_repetitions=3 --benchmark_report_aggregates_only=true \
  --benchmark_enable_random_interleaving=true \
  --benchmark_out="$tmp" --benchmark_out_format=csv "$@"
{
  echo "# cpu: $(lscpu | sed -n 's/^Model name: *//p' | head -1), $(nproc) cores; $(date -u +%Y-%m-%d)"
  sed -n '/^name,/,$p' "$tmp"
} > "$out"
echo "wrote $out"
if [ $# -eq 0 ]; then
  bench/output_overhead.sh
  bench/whole_runs.sh
fi
