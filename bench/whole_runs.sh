#!/usr/bin/env bash
# Whole runs at the paper's size: the biaxial test of 5792 grains to 12% axial
# strain at I = 1e-4 (examples/biaxial.lua: generation, consolidation, shear,
# frames and history), disks with rolling resistance and binary clumps, on
# one thread; writes bench/results/whole_runs.csv with the CPU model first.
#   bench/whole_runs.sh [key=value ...]   passed on to examples/biaxial.lua
set -euo pipefail
cd "$(dirname "$0")/.."
[ -x build/grainlab ] || tools/build.sh
mkdir -p bench/results
out=bench/results/whole_runs.csv
{
  echo "# cpu: $(lscpu | sed -n 's/^Model name: *//p' | head -1), $(nproc) cores; $(date -u +%Y-%m-%d)"
  echo "family,grains,shear_steps,wall_s,cpu_s,q_max_Pa,E_Pa,nu"
} > "$out.tmp"
for family in disks clumps; do
  log=$(build/grainlab examples/biaxial.lua count=5792 family=$family out=out/bench-biaxial-$family "$@")
  echo "$log" | tail -4
  grains=$(echo "$log" | sed -n 's/^biaxial: \([0-9]*\) grains.*/\1/p')
  steps=$(echo "$log" | sed -n 's/^shear: \([0-9]*\) steps.*/\1/p')
  cpu=$(echo "$log" | sed -n 's/.*; \([0-9.]*\) s CPU, .*/\1/p')
  wall=$(echo "$log" | sed -n 's/.* s CPU, \([0-9.]*\) s wall.*/\1/p')
  q=$(h5dump -a /q_max "out/bench-biaxial-$family/history.h5" 2>/dev/null | sed -n 's/^ *(0): //p' | head -1)
  e=$(h5dump -a /E "out/bench-biaxial-$family/history.h5" 2>/dev/null | sed -n 's/^ *(0): //p' | head -1)
  nu=$(h5dump -a /nu "out/bench-biaxial-$family/history.h5" 2>/dev/null | sed -n 's/^ *(0): //p' | head -1)
  echo "$family,$grains,$steps,$wall,$cpu,$q,$e,$nu" >> "$out.tmp"
done
mv "$out.tmp" "$out"
echo "wrote $out"
