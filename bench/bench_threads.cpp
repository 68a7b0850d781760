// 1 and 2 threads on the frictional dense packing (bench/dense_packing.hpp),
// on a quiet machine and beside a busy process pinned to the second core:
//   build/bench/bench_threads --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
// Rows: quiet/threads:T/disks:N and busy/threads:T/disks:N with the team's
// thread count adapting (the default: core/thread_governor.hpp), and
// busy_all_threads/...: every step on both threads, what the adaptation avoids.
// threads_used is the mean count the steps ran on.
#include <benchmark/benchmark.h>

#include <sched.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <map>

#include "bench/core_placement.hpp"
#include "bench/dense_packing.hpp"

namespace {

using grainlab::bench::Packing;

// One frictional packing per size, compressed slowly as in bench_step.cpp;
// every repetition steps a copy, so each starts from the same state.
const Packing& packing(std::size_t count) {
    static std::map<std::size_t, Packing> cache;
    auto it = cache.find(count);
    if (it == cache.end()) {
        grainlab::bench::PackingSpec spec;
        spec.count = count;
        it = cache.emplace(count, grainlab::bench::make_dense_packing(spec)).first;
        grainlab::bench::start_compression(it->second, 0.09);
    }
    return it->second;
}

// A process spinning on the slower CPU (CPU 1 where they are alike) for the
// lifetime of this object; the one-thread rows run on the faster one.
class BusyCore {
public:
    BusyCore() {
        pid_ = fork();
        if (pid_ == 0) {
            cpu_set_t one;
            CPU_ZERO(&one);
            const int slower = grainlab::bench::measured_cores().slower;
            CPU_SET(slower >= 0 ? slower : 1, &one);
            sched_setaffinity(0, sizeof one, &one);
            for (volatile unsigned long spin = 0;; spin = spin + 1) {
            }
        }
    }
    ~BusyCore() {
        if (pid_ > 0) {
            kill(pid_, SIGKILL);
            waitpid(pid_, nullptr, 0);
        }
    }
    BusyCore(const BusyCore&) = delete;
    BusyCore& operator=(const BusyCore&) = delete;
    bool ok() const { return pid_ > 0; }

private:
    pid_t pid_ = -1;
};

enum class Machine { quiet, busy, busy_all_threads };

void step_on(benchmark::State& state, Machine machine) {
    if (sysconf(_SC_NPROCESSORS_ONLN) < 2) {
        state.SkipWithError("needs two cores");
        return;
    }
    const Packing& base = packing(static_cast<std::size_t>(state.range(1)));
    grainlab::Scene s = *base.scene;
    s.set_threads(static_cast<unsigned>(state.range(0)));
    s.set_adaptive_threads(machine != Machine::busy_all_threads);
    grainlab::bench::place_for(static_cast<unsigned>(state.range(0)));
    BusyCore* busy = nullptr;
    if (machine != Machine::quiet) busy = new BusyCore;
    const grainlab::StageTimes t0 = s.stage_times();
    std::uint64_t steps = 0;
    for (auto _ : state) {
        s.step(100);
        steps += 100;
    }
    delete busy;
    const grainlab::StageTimes& t1 = s.stage_times();
    const double particle_steps = double(steps) * double(s.body_count());
    state.counters["ns_per_particle_step"] =
        benchmark::Counter(particle_steps * 1e-9, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
    state.counters["threads_used"] = double(t1.threads - t0.threads) / double(steps);
    state.counters["disks"] = double(s.disks().size());
}

void quiet(benchmark::State& state) { step_on(state, Machine::quiet); }
void busy(benchmark::State& state) { step_on(state, Machine::busy); }
void busy_all_threads(benchmark::State& state) { step_on(state, Machine::busy_all_threads); }

}  // namespace

BENCHMARK(quiet)->ArgNames({"threads", "disks"})->Args({1, 5792})->Args({2, 5792})->Args({1, 100000})->Args({2, 100000})
    ->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();
BENCHMARK(busy)->ArgNames({"threads", "disks"})->Args({1, 5792})->Args({2, 5792})->Args({1, 100000})->Args({2, 100000})
    ->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();
BENCHMARK(busy_all_threads)->ArgNames({"threads", "disks"})->Args({2, 5792})
    ->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();

BENCHMARK_MAIN();
