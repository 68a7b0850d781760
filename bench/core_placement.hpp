// Which core a benchmark's rows run on. On this kind of shared host the two
// vCPUs are sometimes unequal (on 2026-12-24, for about an hour, the second ran
// at 0.72-0.80 of the first on the probe of measured_cores() and at 0.73 on the frictional
// step; then at 0.99 again) and a process lands on either:
// one run of bench_step put its one-thread rows on the slower one and read
// 16.3 ns per particle-step for the 11.9 of the faster. So the one-thread rows
// run pinned to the faster CPU (measured once per process), rows with more
// threads on every CPU the process may use, and a competing busy process on
// the slower CPU.
#pragma once

#include <vector>

namespace grainlab::bench {

// The CPUs the process was started on, in order (taken at the first call).
const std::vector<int>& process_cpus();
// Pins the calling thread to one CPU; false where it cannot.
bool pin_to(int cpu);
// The faster and the slower of the process's first two CPUs by a fixed L2-resident
// vectorised loop, pinned to each in turn (measured once); both -1 with fewer than two CPUs.
struct CorePair {
    int faster = -1, slower = -1;
    double ratio = 1.0;   // the slower one's speed over the faster one's
};
const CorePair& measured_cores();
// One thread: the calling thread pinned to the faster CPU. More: free to run on
// every CPU of the process again (threads it creates inherit this).
void place_for(unsigned threads);

}  // namespace grainlab::bench
