#!/usr/bin/env bash
# Runs the whole-run output benchmark (bench/output_overhead.lua: the same
# 100000 steps of a compressed 5792-disk packing without output, with VTK frames
# every 1% plus HDF5 history every 100 steps, and with each alone; 3 runs each,
# alternating) and writes bench/results/output.csv (every run, then the
# medians and minima), with the machine's CPU model on the first line.
#   bench/output_overhead.sh [key=value ...]   e.g. steps=20000 repeats=3 variants=none,all compress=zlib
# Frames and histories of the last runs stay in out/bench-output/.
set -euo pipefail
cd "$(dirname "$0")/.."
[ -x build/grainlab ] || tools/build.sh
mkdir -p bench/results
out=bench/results/output.csv
tmp=$(mktemp)
trap 'rm -f "$tmp"' EXIT
build/grainlab bench/output_overhead.lua csv="$tmp" "$@"
{
  echo "# cpu: $(lscpu | sed -n 's/^Model name: *//p' | head -1), $(nproc) cores; $(date -u +%Y-%m-%d)"
  cat "$tmp"
} > "$out"
echo "wrote $out"
