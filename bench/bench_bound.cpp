// The automatic step's bound (core/time_step.cpp), computed at every pair-list
// rebuild, alone: its cost per disk on the frictional packing of bench_step
// (compressed 2000 steps), 5792 and 100,000 disks.
//   build/bench/bench_bound --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
// (Its own binary: Google Benchmark's CSV wants one set of counters per binary.)
#include <benchmark/benchmark.h>

#include <map>

#include "bench/core_placement.hpp"
#include "bench/dense_packing.hpp"

namespace {

void step_bound(benchmark::State& state) {
    grainlab::bench::place_for(1);   // on the faster core (bench/core_placement.hpp)
    static std::map<std::size_t, grainlab::bench::Packing> cache;
    const auto count = static_cast<std::size_t>(state.range(0));
    auto it = cache.find(count);
    if (it == cache.end()) {
        grainlab::bench::PackingSpec spec;
        spec.count = count;
        spec.friction = 0.5;
        it = cache.emplace(count, grainlab::bench::make_dense_packing(spec)).first;
        grainlab::bench::start_compression(it->second, 0.09);
        it->second.scene->step(2000);
    }
    grainlab::Scene s = *it->second.scene;
    s.step(1);
    for (auto _ : state) benchmark::DoNotOptimize(s.step_bound());
    state.counters["ns_per_disk"] = benchmark::Counter(double(state.iterations()) * double(s.disks().size()) * 1e-9,
                                                       benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
    state.counters["pairs_per_disk"] = double(s.disk_pairs().size()) / double(s.disks().size());
}

}  // namespace

BENCHMARK(step_bound)->Arg(5792)->Arg(100000)->Unit(benchmark::kMillisecond)->MinTime(1.0);

BENCHMARK_MAIN();
