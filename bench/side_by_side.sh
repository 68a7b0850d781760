#!/usr/bin/env bash
# The side-by-side benchmark: one packing file and one set of parameters in
# grainlab, LAMMPS and LIGGGHTS, in ns per particle-step on 1 thread and on 2
# threads (grainlab) or 2 MPI ranks (the others), best and median of 3 runs.
#   5792 disks in a box of held walls (bench/side_by_side/packing.data), per-contact
#   kn 5e8 / ks 2.5e8 N/m, mu 0.5, viscous normal damping ratio 0.25, dt 1e-7 s,
#   Verlet skin 0.175 mm, 1000 warm-up + 20,000 timed steps, 2D; rolling rows with
#   mu_r 0.14 (bench/side_by_side.cpp, .lmp and .liggghts say how each code's
#   parameters are set to these).
# Writes bench/results/side_by_side.csv, the CPU model, date and load on its first
# line; checks that every code reads the same disks (total mass) and sees the same
# disk-disk and wall contacts at the start (and lists them at the end).
# The established codes are not in install.sh (CI does not need them); on Debian 12:
#   apt-get install lammps liggghts      (LAMMPS 29 Sep 2021, LIGGGHTS 3.8.0, Open MPI)
# A code that is not installed is skipped, and the script says so.
#   bench/side_by_side.sh [repeats=3] [steps=20000] [warmup=1000] [codes=grainlab,lammps,liggghts]
#                         [threads=1,2] [out=bench/results/side_by_side.csv] [rewrite=1: make the packing anew]
# BENCH_SIDE_BY_SIDE=/path/to/bench_side_by_side runs another grainlab build
# (e.g. an older one) on the same file. About 10 minutes on 2 quiet cores.
set -euo pipefail
cd "$(dirname "$0")/.."
repeats=3 steps=20000 warmup=1000 codes=grainlab,lammps,liggghts out=bench/results/side_by_side.csv rewrite=0
threads="1 2"
for kv in "$@"; do
  case "$kv" in
    repeats=*|steps=*|warmup=*|codes=*|out=*|rewrite=*) declare "$kv" ;;
    threads=*) threads=${kv#threads=}; threads=${threads//,/ } ;;
    *) echo "side_by_side.sh: unknown argument $kv" >&2; exit 2 ;;
  esac
done
sbs=${BENCH_SIDE_BY_SIDE:-build/bench/bench_side_by_side}
[ -x "$sbs" ] || tools/build.sh
dir=bench/side_by_side
if [ "$rewrite" = 1 ] || [ ! -f $dir/packing.data ]; then mkdir -p $dir; "$sbs" write $dir; fi
export OMP_NUM_THREADS=1
mpi=(mpirun -np 2)
[ "$(id -u)" = 0 ] && mpi=(mpirun --allow-run-as-root -np 2)

has() { [[ ",$codes," == *",$1,"* ]]; }
missing=()
if has lammps && ! command -v lmp > /dev/null; then missing+=(lammps); fi
if has liggghts && ! command -v liggghts > /dev/null; then missing+=(liggghts); fi
if { has lammps || has liggghts; } && ! command -v mpirun > /dev/null; then missing+=("mpirun (2-rank rows)"); fi
[ ${#missing[@]} -eq 0 ] || echo "side_by_side.sh: not installed, skipped: ${missing[*]} (apt-get install lammps liggghts)" >&2

# Cases: label|command. Each prints one line "code model threads mass dd0 w0 dd w seconds".
cases=()
if has grainlab; then
  for r in 0 1; do for t in $threads; do cases+=("grainlab|$r|$t"); done; done
fi
ranks=$threads
command -v mpirun > /dev/null || ranks=${threads//2/}
if has lammps && command -v lmp > /dev/null; then
  for m in hooke granular rolling; do for t in $ranks; do cases+=("lammps|$m|$t"); done; done
fi
if has liggghts && command -v liggghts > /dev/null; then
  for r in 0 1; do for t in $ranks; do cases+=("liggghts|$r|$t"); done; done
fi

# The established codes' log: contacts0 / contacts lines and the last "Loop time" (the timed run).
parse_log() {   # code model threads < log
  awk -v code="$1" -v model="$2" -v t="$3" '
    /^contacts0 / { dd0 = $2; w0 = $3; mass = $5 }
    /^contacts / { dd = $2; w = $3 }
    /^Loop time of / { sec = $4 }
    /ERROR/ { print > "/dev/stderr" }
    END { if (sec == "") exit 1; print code, model, t, mass, dd0, w0, dd, w, sec }'
}

run_case() {   # code|model|threads
  IFS='|' read -r code model t <<< "$1"
  local pin=()
  if [ "$t" = 1 ] && [ "${faster:--1}" -ge 0 ]; then pin=(taskset -c "$faster"); fi
  case "$code" in
    grainlab)
      "${pin[@]}" "$sbs" run $dir threads="$t" rolling="$model" warmup="$warmup" steps="$steps" |
        sed -E 's/.*rolling=([01]).*mass=([^ ]+) disk_disk0=([0-9]+) wall0=([0-9]+) disk_disk=([0-9]+) wall=([0-9]+).*seconds=([^ ]+).*/\1 \2 \3 \4 \5 \6 \7/' |
        awk -v t="$t" '{ print "grainlab", ($1 == 1 ? "rolling" : "viscous"), t, $2, $3, $4, $5, $6, $7 }' ;;
    lammps)
      local cmd=(lmp); [ "$t" = 2 ] && cmd=("${mpi[@]}" lmp)
      "${pin[@]}" "${cmd[@]}" -in bench/side_by_side.lmp -log none -var dir $dir -var model "$model" \
        -var warmup "$warmup" -var steps "$steps" | parse_log lammps "$model" "$t" ;;
    liggghts)
      local cmd=(liggghts); [ "$t" = 2 ] && cmd=("${mpi[@]}" liggghts)
      "${pin[@]}" "${cmd[@]}" -in bench/side_by_side.liggghts -log none -var dir $dir -var rolling "$model" \
        -var warmup "$warmup" -var steps "$steps" | parse_log liggghts "$([ "$model" = 1 ] && echo rolling || echo hooke)" "$t" ;;
  esac
}

cpu="$(lscpu | sed -n 's/^Model name: *//p' | head -1), $(nproc --all) cores"
load_before=$(cut -d' ' -f1-3 /proc/loadavg)
trip_before=$(bench/round_trip.sh)   # the host's two-core mode (bench/core_latency.cpp)
speed_before=$(bench/core_speed.sh)
# One-thread and one-rank runs of every code on the faster CPU (the two may differ:
# bench/core_placement.hpp), two threads and two ranks free.
faster=$( [ -x build/bench/bench_core_latency ] && build/bench/bench_core_latency faster || echo -1 )
command -v taskset > /dev/null || faster=-1
raw=$(mktemp)
trap 'rm -f "$raw"' EXIT
# Rounds of every case in turn: a slow spell of the shared host spreads over the cases.
for ((k = 1; k <= repeats; k++)); do
  for c in "${cases[@]}"; do
    line=$(run_case "$c") || { echo "side_by_side.sh: $c failed" >&2; exit 1; }
    echo "$line" | tee -a "$raw"
  done
done
load_after=$(cut -d' ' -f1-3 /proc/loadavg)
trip_after=$(bench/round_trip.sh)
speed_after=$(bench/core_speed.sh)

# Per case: best and median ns per particle-step; every code must read grainlab's mass
# and see grainlab's contacts at the start.
disks=$(sed -n 's/^\([0-9]*\) atoms$/\1/p' $dir/packing.data)
{
  echo "# cpu: $cpu; $(date -u +%Y-%m-%d); load average (1/5/15 min) $load_before before, $load_after after; core-to-core round trip $trip_before ns before, $trip_after ns after; slower core's speed $speed_before before, $speed_after after; one-thread runs on CPU $faster; $disks disks, $warmup warm-up + $steps timed steps, best and median of $repeats"
  echo "code,model,threads_or_ranks,best_ns_per_particle_step,median_ns_per_particle_step,runs_ns,mass_kg,disk_disk_contacts_start,wall_contacts_start,disk_disk_contacts_end,wall_contacts_end"
  awk -v n="$disks" -v steps="$steps" '
    { key = $1 "," $2 "," $3; if (!(key in seen)) { order[++m] = key; seen[key] = 1 }
      ns[key] = ns[key] " " sprintf("%.2f", $9 * 1e9 / (n * steps))
      info[key] = $4 "," $5 "," $6 "," $7 "," $8 }
    END { for (i = 1; i <= m; i++) { key = order[i]; print key "," ns[key] "," info[key] } }' "$raw" |
    while IFS=, read -r code model t list info; do
      sorted=($(tr ' ' '\n' <<< "$list" | sed '/^$/d' | sort -g))
      best=${sorted[0]} median=${sorted[$(((${#sorted[@]} - 1) / 2))]}
      echo "$code,$model,$t,$best,$median,$(echo ${sorted[*]} | tr ' ' ';'),$info"
    done
} > "$out.tmp"
ref=$(awk -F, '$1 == "grainlab" { print $7 "," $8 "," $9; exit }' "$out.tmp")
if [ -n "$ref" ]; then
  awk -F, -v ref="$ref" 'NR > 2 { split(ref, r, ","); if (($7 - r[1]) ^ 2 > (1e-9 * r[1]) ^ 2 || $8 != r[2] || $9 != r[3])
    { printf "side_by_side.sh: %s %s reads mass %s and %s + %s contacts, grainlab %s\n", $1, $2, $7, $8, $9, ref > "/dev/stderr"; bad = 1 } }
    END { exit bad }' "$out.tmp" || { echo "side_by_side.sh: the codes do not see the same packing; $out.tmp kept" >&2; exit 1; }
fi
mv "$out.tmp" "$out"
head -1 "$out"
tail -n +2 "$out" | cut -d, -f1-5 | column -s, -t
echo "wrote $out"
