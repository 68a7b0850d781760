// The round trip of one cache line between two cores, in ns: two threads
// pinned to the first two CPUs this process may use pass a counter back and
// forth through one atomic. On this kind of shared host the two vCPUs are
// sometimes close (90-120 ns: the fast mode) and sometimes far apart
// (300-500 ns: the slow mode), for minutes at a time, and the two-thread rows
// of a benchmark follow (bench/run.sh writes the figure before and after each
// benchmark into its CSV's first line).
//   build/bench/bench_core_latency    prints the median of 5 runs, or "nan" with fewer than 2 CPUs or no pinning
//   build/bench/bench_core_latency speed
//       prints the speed of the slower of the two CPUs relative to the faster (1 = the same), on a
//       vectorised multiply-add over 512 KB that stays in the L2 cache, pinned to each CPU in turn,
//       best of 7 each (bench/core_placement.hpp): the second vCPU has run at 0.72-0.80 of the
//       first for an hour at a time, and a two-thread run then cannot reach 1 + that ratio
//   build/bench/bench_core_latency faster
//       prints the faster CPU's number (-1 with fewer than 2), for taskset
#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "bench/core_placement.hpp"

namespace {

using namespace grainlab::bench;

// Mean round trip over `exchanges` passes, the threads on CPUs a and b; NaN
// where either thread could not be pinned (two threads on one core would
// measure the scheduler, not the cores).
double round_trip_ns(int a, int b, int exchanges) {
    alignas(64) std::atomic<int> ball{0};
    std::atomic<bool> other_pinned{false};
    std::thread other([&] {
        other_pinned.store(pin_to(b));
        for (int i = 0; i < exchanges; ++i) {
            while (ball.load(std::memory_order_acquire) != 2 * i + 1) {
            }
            ball.store(2 * i + 2, std::memory_order_release);
        }
    });
    const bool pinned = pin_to(a);
    const auto start = std::chrono::steady_clock::now();
    for (int i = 0; i < exchanges; ++i) {
        ball.store(2 * i + 1, std::memory_order_release);
        while (ball.load(std::memory_order_acquire) != 2 * i + 2) {
        }
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    other.join();
    return pinned && other_pinned.load() ? seconds / exchanges * 1e9 : NAN;
}

}  // namespace

int main(int argc, char** argv) {
    const std::vector<int>& cpus = process_cpus();
    if (cpus.size() < 2) {
        std::puts("nan");
        return 0;
    }
    if (argc > 1 && std::string(argv[1]) == "speed") {
        const CorePair& cores = measured_cores();
        if (cores.faster < 0)
            std::puts("nan");
        else
            std::printf("%.2f\n", cores.ratio);
        return 0;
    }
    if (argc > 1 && std::string(argv[1]) == "faster") {
        std::printf("%d\n", measured_cores().faster);
        return 0;
    }
    std::vector<double> runs;
    for (int r = 0; r < 5; ++r) runs.push_back(round_trip_ns(cpus[0], cpus[1], 100000));
    for (double r : runs)
        if (std::isnan(r)) {
            std::puts("nan");
            return 0;
        }
    std::sort(runs.begin(), runs.end());
    std::printf("%.0f\n", runs[runs.size() / 2]);
    return 0;
}
