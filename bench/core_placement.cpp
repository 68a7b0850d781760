#include "bench/core_placement.hpp"

#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <chrono>
#include <cmath>

namespace grainlab::bench {

const std::vector<int>& process_cpus() {
    static const std::vector<int> cpus = [] {
        std::vector<int> out;
        cpu_set_t set;
        CPU_ZERO(&set);
        if (sched_getaffinity(0, sizeof set, &set) != 0) return out;
        for (int c = 0; c < CPU_SETSIZE; ++c)
            if (CPU_ISSET(c, &set)) out.push_back(c);
        return out;
    }();
    return cpus;
}

bool pin_to(int cpu) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(cpu, &set);
    return pthread_setaffinity_np(pthread_self(), sizeof set, &set) == 0;
}

namespace {
// Every CPU the process started on, for the calling thread.
void unpin() {
    cpu_set_t set;
    CPU_ZERO(&set);
    for (int c : process_cpus()) CPU_SET(c, &set);
    pthread_setaffinity_np(pthread_self(), sizeof set, &set);
}

// Seconds of one pass of a fixed L2-resident vectorised loop on the calling thread.
double probe_seconds() {
    static std::vector<double> work(1 << 16, 1.0);   // 512 KB: in the L2 cache
    const auto start = std::chrono::steady_clock::now();
    for (int pass = 0; pass < 100; ++pass)
        for (double& x : work) x = x * 0.9999999 + 1e-8;
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    volatile double keep = work[work.size() / 2];   // the loop's result is used
    (void)keep;
    return seconds;
}
}  // namespace

const CorePair& measured_cores() {
    static const CorePair pair = [] {
        CorePair p;
        const std::vector<int>& cpus = process_cpus();
        if (cpus.size() < 2) return p;
        // Alternating, so that a slow spell of the host falls on both.
        double a = INFINITY, b = INFINITY;
        for (int r = 0; r < 7; ++r) {
            if (!pin_to(cpus[0])) break;
            a = std::min(a, probe_seconds());
            if (!pin_to(cpus[1])) break;
            b = std::min(b, probe_seconds());
        }
        unpin();
        if (!std::isfinite(a) || !std::isfinite(b)) return p;
        p.faster = a <= b ? cpus[0] : cpus[1];
        p.slower = a <= b ? cpus[1] : cpus[0];
        p.ratio = std::min(a, b) / std::max(a, b);
        return p;
    }();
    return pair;
}

void place_for(unsigned threads) {
    const CorePair& cores = measured_cores();
    if (cores.faster < 0) return;
    if (threads == 1)
        pin_to(cores.faster);
    else
        unpin();
}

}  // namespace grainlab::bench
