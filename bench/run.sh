#!/usr/bin/env bash
# Every benchmark, one command (about 35 minutes on 2 quiet cores); results with
# the machine's CPU model on their first line:
#   bench/results/step.csv          Google Benchmark (bench/bench_step.cpp), medians of 3:
#                                   ns per particle-step per law (frictionless, frictional,
#                                   rolling resistance, binary clumps) and effect (energy
#                                   bookkeeping, viscous damping, gravity), 1k-1M disks,
#                                   1 and 2 threads, memory per disk
#   bench/results/threads.csv       bench/bench_threads.cpp when built: 1 and 2 threads,
#                                   quiet and beside a busy process pinned to one core
#   bench/results/bound.csv         bench/bench_bound.cpp when built: the automatic step's bound
#                                   alone, ns per disk (computed at every pair-list rebuild)
#   bench/results/side_by_side.csv  bench/side_by_side.sh: grainlab, LAMMPS and LIGGGHTS on one
#                                   packing, 1 and 2 threads/ranks (the established codes only
#                                   if installed: apt-get install lammps liggghts)
#   bench/results/output.csv        bench/output_overhead.sh: a 100k-step run with
#                                   and without VTK every 1% + HDF5 every 100 steps
#   bench/results/whole_runs.csv    bench/whole_runs.sh: the full-size biaxial and simple
#                                   shear tests, disks and clumps: shear steps, wall and CPU time
#   bench/results/targets.csv       bench/targets.py: issue 15's targets read off the CSVs above,
#                                   each with its goal and whether this run meets it
#   bench/run.sh [Google Benchmark flags, e.g. --benchmark_filter=threads]
# With flags only the step benchmarks run. Run it on a quiet machine: the
# ratios compare rows of one run, but a busy second core spoils the 2-thread rows.
# Each CSV's first line gives the round trip of a cache line between the two
# cores before and after (bench/round_trip.sh): this kind of shared host is
# sometimes in a fast mode (90-120 ns) and sometimes in a slow one (300-500 ns),
# for minutes at a time, and the 2-thread rows follow it; and the slower core's
# speed relative to the faster (bench/core_speed.sh): the second vCPU has run at
# 0.72-0.80 of the first for an hour at a time, which caps two threads at 1 + that.
# The one-thread rows run on the faster CPU (bench/core_placement.hpp).
set -euo pipefail
cd "$(dirname "$0")/.."
[ -x build/bench/bench_step ] && [ -x build/bench/bench_side_by_side ] || tools/build.sh
mkdir -p bench/results
start=$(date +%s)

# A Google Benchmark binary's medians of 3 as bench/results/NAME.csv.
gbench() {   # NAME BINARY [flags]
  local name=$1 bin=$2 out=bench/results/$1.csv tmp before after
  shift 2
  tmp=$(mktemp)
  before=$(bench/round_trip.sh) speed_before=$(bench/core_speed.sh)
  # Repetitions interleaved at random: a slow spell of the shared host (it
  # happens, for minutes, +40%) then spreads over the cases instead of one case.
  "$bin" --benchmark_repetitions=3 --benchmark_report_aggregates_only=true \
    --benchmark_enable_random_interleaving=true \
    --benchmark_out="$tmp" --benchmark_out_format=csv "$@"
  after=$(bench/round_trip.sh) speed_after=$(bench/core_speed.sh)
  {
    echo "# cpu: $(lscpu | sed -n 's/^Model name: *//p' | head -1), $(nproc --all) cores; $(date -u +%Y-%m-%d); load average before $(cut -d' ' -f1-3 /proc/loadavg); core-to-core round trip $before ns before, $after ns after; slower core's speed $speed_before before, $speed_after after"
    sed -n '/^name,/,$p' "$tmp"
  } > "$out"
  rm -f "$tmp"
  echo "wrote $out ($name)"
}

gbench step build/bench/bench_step "$@"
if [ $# -eq 0 ]; then
  if [ -x build/bench/bench_threads ]; then gbench threads build/bench/bench_threads; fi
  if [ -x build/bench/bench_bound ]; then gbench bound build/bench/bench_bound; fi
  bench/side_by_side.sh
  bench/output_overhead.sh
  bench/whole_runs.sh
fi
/usr/bin/python3 bench/targets.py
echo "bench/run.sh: $(( ($(date +%s) - start) / 60 )) min wall"
