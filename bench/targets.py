#!/usr/bin/env python3
"""Issue 15's benchmark targets, read off the CSVs that bench/run.sh wrote:
one row per target with its figure, goal and whether this run meets it, as
bench/results/targets.csv (the CPU line of step.csv first).
    /usr/bin/python3 bench/targets.py [results dir, default bench/results]
Medians from step.csv and threads.csv (Google Benchmark); best of 3 from
side_by_side.csv. A CSV that is missing leaves its rows out."""
import csv
import os
import re
import sys

# A round trip of a cache line between the two cores above this: the host's
# slow two-core mode (300-500 ns on this kind of machine; 90-120 ns in the
# fast one), in which two threads gain less (README, Performance).
SLOW_ROUND_TRIP_NS = 200


def read(path):
    """(first line, rows as dicts) of a results CSV, or (None, []) when missing."""
    if not os.path.exists(path):
        return None, []
    with open(path) as f:
        first = f.readline().strip()
        return first, list(csv.DictReader(f))


def mode(first_line):
    """The host's two-core mode during a run (bench/round_trip.sh before and after it, in the
    CSV's first line), for the two-thread rows' source; '' where the line has no round trips."""
    m = re.search(r"core-to-core round trip (\S+) ns before, (\S+) ns after", first_line or "")
    if not m:
        return ""
    text = f"; core-to-core round trip {m.group(1)} ns before, {m.group(2)} ns after"
    try:
        values = [float(m.group(1)), float(m.group(2))]
    except ValueError:
        return text
    if any(v != v for v in values):
        return text
    slow = SLOW_ROUND_TRIP_NS
    kind = "the slow mode" if min(values) > slow else "the fast mode" if max(values) <= slow else "the mode changed"
    return f"{text}: {kind} (slow: > {slow} ns)" + core_speed(first_line)


def core_speed(first_line):
    """The slower core's speed relative to the faster, before and after a run (bench/core_speed.sh),
    and the two-thread speed-up it allows; '' where the line does not give it."""
    m = re.search(r"slower core's speed (\S+) before, (\S+) after", first_line or "")
    if not m:
        return ""
    try:
        low = min(float(m.group(1)), float(m.group(2)))
    except ValueError:
        return ""
    if low != low:
        return ""
    return f"; slower core at {m.group(1)} / {m.group(2)} of the faster: two threads at most {1 + low:.2f}x"


def medians(rows):
    """Google Benchmark's median rows by case name (without min_time, iterations, real_time, aggregate)."""
    out = {}
    for r in rows:
        name = r["name"]
        if not name.endswith("_median"):
            continue
        case = "/".join(p for p in name[: -len("_median")].split("/") if not p.startswith(("min_time", "iterations")) and p != "real_time")
        out[case] = r
    return out


def main():
    results = sys.argv[1] if len(sys.argv) > 1 else "bench/results"
    cpu, step_rows = read(os.path.join(results, "step.csv"))
    sbs_first, sbs_rows = read(os.path.join(results, "side_by_side.csv"))
    threads_first, thread_rows = read(os.path.join(results, "threads.csv"))
    step = medians(step_rows)
    ns = {k: float(v["ns_per_particle_step"]) for k, v in step.items()}
    rows = []

    def add(target, figure, value, goal, met, source):
        rows.append([target, figure, f"{value:.3g}", goal, "yes" if met else "no", source])

    if "effect/frictional_base" in ns:
        base = ns["effect/frictional_base"]
        add(1, "frictional disks, 1 thread [ns/particle-step]", base, "<= 12", base <= 12, "step.csv effect/frictional_base")
        if "effect/plus_rolling" in ns:
            r = ns["effect/plus_rolling"] / base - 1
            add(1, "rolling resistance, added cost [%]", 100 * r, "<= 10", r <= 0.10, "step.csv effect/plus_rolling")
        if "effect/plus_energy" in ns:
            r = ns["effect/plus_energy"] / base - 1
            add(4, "energy bookkeeping, added cost [%]", 100 * r, "<= 20", r <= 0.20, "step.csv effect/plus_energy")
    # On the held packing (bench_step.cpp, held_packing): under compression the two differ in their rebuilds.
    if "held/frictionless" in ns and "held/frictional" in ns:
        r = ns["held/frictionless"] / ns["held/frictional"]
        add(1, "frictionless / frictional, held packing", r, "< 1", r < 1, "step.csv held/*")
    if "clumps/5792" in ns and "frictional/5792" in ns:
        per_disk = ns["clumps/5792"] / float(step["clumps/5792"]["disks_per_body"])
        r = per_disk / ns["frictional/5792"]
        add(1, "binary clumps per member disk / frictional disk", r, "<= 1.1", r <= 1.1, "step.csv clumps, frictional/5792")
    sbs = {(r["code"], r["model"], r["threads_or_ranks"]): float(r["best_ns_per_particle_step"]) for r in sbs_rows}
    ours = sbs.get(("grainlab", "viscous", "1"))
    lammps = sbs.get(("lammps", "hooke", "1"))
    if ours:
        add(1, "frictional disks, side-by-side packing, 1 thread [ns/particle-step]", ours, "<= 12", ours <= 12,
            "side_by_side.csv grainlab viscous, best of 3")
    if ours and lammps:
        add(1, "LAMMPS gran/hooke/history / grainlab, 1 thread", lammps / ours, ">= 8", lammps / ours >= 8,
            "side_by_side.csv best of 3")
    for disks in ("5792", "100000"):
        one, two = ns.get(f"threads/threads:1/disks:{disks}"), ns.get(f"threads/threads:2/disks:{disks}")
        if one and two:
            add(2, f"2 threads speed-up, {disks} disks", one / two, ">= 1.8", one / two >= 1.8,
                "step.csv threads" + mode(cpu))
    if ours and sbs.get(("grainlab", "viscous", "2")):
        r = ours / sbs[("grainlab", "viscous", "2")]
        add(2, "2 threads speed-up, side-by-side case", r, ">= 1.8", r >= 1.8,
            "side_by_side.csv best of 3" + mode(sbs_first))
    # Beside a busy process pinned to the second core (bench_threads.cpp), the team adapting its count.
    busy = {k: float(v["ns_per_particle_step"]) for k, v in medians(thread_rows).items()}
    for disks in ("5792", "100000"):
        one, two = busy.get(f"busy/threads:1/disks:{disks}"), busy.get(f"busy/threads:2/disks:{disks}")
        if one and two:
            add(2, f"busy core: 2 threads / 1 thread, {disks} disks", two / one, "<= 1.1", two / one <= 1.1,
                "threads.csv busy/*" + mode(threads_first))
    if "frictional/1000000" in ns and "frictional/5792" in ns:
        r = ns["frictional/1000000"] / ns["frictional/5792"]
        add(5, "1M disks / 5792 disks per particle-step", r, "<= 1.3", r <= 1.3, "step.csv frictional")
        b = float(step["frictional/1000000"]["bytes_per_disk"])
        add(5, "memory at 1M disks [B/disk]", b, "<= 350", b <= 350, "step.csv frictional/1000000")
    rows.sort(key=lambda r: r[0])
    out = os.path.join(results, "targets.csv")
    with open(out, "w", newline="") as f:
        f.write((cpu or "# cpu: unknown (no step.csv)") + "\n")
        w = csv.writer(f)
        w.writerow(["target", "figure", "value", "goal", "met", "source"])
        w.writerows(rows)
    for r in rows:
        print(f"  {r[0]}  {r[1]:<52} {r[2]:>8}  {r[3]:<7} {r[4]}")
    print(f"wrote {out} (target 3: whole_runs.csv before and after)")


if __name__ == "__main__":
    main()
