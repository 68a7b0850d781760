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
//       best of 7 each: in the slow mode the second vCPU has run 0.65-0.8 of the first (its
//       physical core shared, it seems), and a two-thread run then cannot reach 1 + that ratio.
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

namespace {

bool pin_to(int cpu) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(cpu, &set);
    return pthread_setaffinity_np(pthread_self(), sizeof set, &set) == 0;
}

// The CPUs this process may run on, in order.
std::vector<int> allowed_cpus() {
    cpu_set_t set;
    CPU_ZERO(&set);
    std::vector<int> cpus;
    if (sched_getaffinity(0, sizeof set, &set) != 0) return cpus;
    for (int c = 0; c < CPU_SETSIZE; ++c)
        if (CPU_ISSET(c, &set)) cpus.push_back(c);
    return cpus;
}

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

// Seconds of one pass of the probe's work on the calling thread.
double stream_seconds(std::vector<double>& a) {
    const auto start = std::chrono::steady_clock::now();
    for (int pass = 0; pass < 100; ++pass)
        for (double& x : a) x = x * 0.9999999 + 1e-8;
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The slower CPU's speed over the faster one's, NaN where either cannot be pinned.
double speed_ratio(int a, int b) {
    std::vector<double> work(1 << 16, 1.0);
    double best_a = INFINITY, best_b = INFINITY;
    for (int r = 0; r < 7; ++r) {
        if (!pin_to(a)) return NAN;
        best_a = std::min(best_a, stream_seconds(work));
        if (!pin_to(b)) return NAN;
        best_b = std::min(best_b, stream_seconds(work));
    }
    volatile double keep = work[work.size() / 2];   // the work is used
    (void)keep;
    return std::min(best_a, best_b) / std::max(best_a, best_b);
}

}  // namespace

int main(int argc, char** argv) {
    const std::vector<int> cpus = allowed_cpus();
    if (cpus.size() < 2) {
        std::puts("nan");
        return 0;
    }
    if (argc > 1 && std::string(argv[1]) == "speed") {
        std::printf("%.2f\n", speed_ratio(cpus[0], cpus[1]));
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
