#!/usr/bin/env bash
# Whole runs at the paper's size, one thread, disks with rolling resistance and
# binary clumps: the biaxial test of 5792 grains to 12% axial strain
# (examples/biaxial.lua) and the simple shear test of 5148 grains to gamma = 25%
# (examples/simple_shear.lua), both at I = 1e-4 (generation, consolidation,
# shear, frames and history; no plot). Their steps and times are what a change
# of the time step or of the step's cost shows in a user's run. Writes
# bench/results/whole_runs.csv with the CPU model first (about 3 minutes).
#   bench/whole_runs.sh [key=value ...]   passed on to both examples
set -euo pipefail
cd "$(dirname "$0")/.."
[ -x build/grainlab ] || tools/build.sh
mkdir -p bench/results
out=bench/results/whole_runs.csv
{
  echo "# cpu: $(lscpu | sed -n 's/^Model name: *//p' | head -1), $(nproc --all) cores; $(date -u +%Y-%m-%d); load average before $(cut -d' ' -f1-3 /proc/loadavg)"
  echo "test,family,grains,shear_steps,wall_s,cpu_s,results"
} > "$out.tmp"
attribute() { h5dump -a "/$2" "$1" 2>/dev/null | sed -n 's/^ *(0): //p' | head -1; }
for test in biaxial simple_shear; do
  if [ $test = biaxial ]; then count=5792 keys="q_max E nu"; else count=5148 keys="stress_ratio_max eps_v_final dilatancy"; fi
  for family in disks clumps; do
    dir=out/bench-$test-$family
    log=$(build/grainlab examples/$test.lua count=$count family=$family out=$dir plot=false "$@")
    echo "$log" | grep -E "grains|^shear:"
    grains=$(echo "$log" | sed -n 's/^[a-z ]*: \([0-9]*\) grains.*/\1/p' | head -1)
    steps=$(echo "$log" | sed -n 's/^shear: \([0-9]*\) steps.*/\1/p')
    cpu=$(echo "$log" | sed -n 's/.*; \([0-9.]*\) s CPU, .*/\1/p')
    wall=$(echo "$log" | sed -n 's/.* s CPU, \([0-9.]*\) s wall.*/\1/p')
    results=""
    for k in $keys; do results="$results${results:+;}$k=$(attribute $dir/history.h5 $k)"; done
    echo "$test,$family,$grains,$steps,$wall,$cpu,$results" >> "$out.tmp"
  done
done
mv "$out.tmp" "$out"
cat "$out"
echo "wrote $out"
