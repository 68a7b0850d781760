// ns per particle-step of the dense packing under slow compression.
//   build/bench/bench_step --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <algorithm>
#include <map>

#include "bench/core_placement.hpp"
#include "bench/dense_packing.hpp"
#include "core/measure.hpp"
#include "core/memory.hpp"

namespace {

using grainlab::bench::Packing;
using grainlab::bench::PackingSpec;

enum class Law { frictionless, frictional, rolling, clumps };

// Packings are costly to make: build each once per process. Const: the cases
// step copies, never the cached packing.
const Packing& packing(std::size_t count, Law law) {
    static std::map<std::pair<std::size_t, Law>, Packing> cache;
    auto key = std::make_pair(count, law);
    auto it = cache.find(key);
    if (it == cache.end()) {
        PackingSpec spec;
        spec.count = count;
        spec.friction = law == Law::frictionless ? 0.0 : 0.5;
        if (law == Law::clumps) spec.clump_delta = 1.10;
        if (law == Law::rolling) {
            spec.rolling_friction = 0.14;   // delta = 1.10
            spec.rolling_stiffness = 500.0;
        }
        // Beyond 100k disks, copies of the 5792-disk packing side by side.
        constexpr std::size_t kLargest = 100000;
        if (count > kLargest) {
            const Packing& tile = packing(5792, law);
            it = cache.emplace(key, grainlab::bench::make_tiled_packing(tile, count)).first;
        } else {
            it = cache.emplace(key, grainlab::bench::make_dense_packing(spec)).first;
        }
        // Slow enough to stay quasi-static, fast enough that the pair list is rebuilt now and then:
        // 0.09 m/s, a strain rate of 0.5/s of the 5792-disk box (180 mm high).
        grainlab::bench::start_compression(it->second, 0.09);
        // The first 1000 steps of the compression rebuild the pair list two to three
        // times as often as later (100k disks: 9 rebuilds per 1000 steps, then 3): step
        // past them once, so that every repetition times the steady compression. The
        // tiled packing rebuilds as often as later from the start (its seams settled).
        if (count <= kLargest) it->second.scene->step(2000);
    }
    return it->second;
}

// The counters every case reports (the CSV needs the same set in each row).
void report(benchmark::State& state, const grainlab::Scene& s, std::uint64_t steps, const grainlab::StageTimes& t0) {
    // Per body (disk or clump); per member disk as well for clumps.
    const double particle_steps = double(steps) * double(s.body_count());
    state.counters["ns_per_particle_step"] =
        benchmark::Counter(particle_steps * 1e-9, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
    state.counters["disks_per_body"] = double(s.disks().size()) / double(s.body_count());
    state.counters["contacts_per_body"] = double(s.contact_count()) / double(s.body_count());
    state.counters["pairs_per_disk"] = double(s.disk_pairs().size()) / double(s.disks().size());
    const grainlab::StageTimes& t1 = s.stage_times();
    const double total = (t1.broad_phase - t0.broad_phase) + (t1.contacts - t0.contacts) +
                         (t1.integrate - t0.integrate) + (t1.walls - t0.walls);
    state.counters["broad_phase_share"] = (t1.broad_phase - t0.broad_phase) / total;
    state.counters["contact_share"] = (t1.contacts - t0.contacts) / total;
    state.counters["disks"] = double(s.disks().size());
    // Pairs between parts of the decomposition: their second load is deferred.
    const auto split = s.pair_split();
    state.counters["cross_pair_share"] = double(split.cross) / double(std::max<std::size_t>(1, split.cross + split.own));
    state.counters["bytes_per_disk"] = double(grainlab::memory_use(s).total()) / double(s.disks().size());
    state.counters["steps_per_rebuild"] = double(steps) / double(std::max<std::uint64_t>(1, t1.rebuilds - t0.rebuilds));
    // The governor may run a step on fewer threads than set (core/thread_governor.hpp).
    state.counters["mean_threads"] = double(t1.threads - t0.threads) / double(std::max<std::uint64_t>(1, steps));
}

// The timed loop every case shares: batches of 100 steps, then the counters.
// Each case steps its own copy of a cached packing, so that every repetition
// starts from the same state; the copy's first steps (the pair-list rebuild a
// copy or a changed setting asks for) are not timed.
void time_steps(benchmark::State& state, grainlab::Scene& s) {
    grainlab::bench::place_for(s.settings().threads);   // one thread: on the faster core
    s.step(10);
    const grainlab::StageTimes t0 = s.stage_times();
    std::uint64_t steps = 0;
    for (auto _ : state) {
        s.step(100);
        steps += 100;
    }
    report(state, s, steps, t0);
}

void run(benchmark::State& state, Law law) {
    const auto count = static_cast<std::size_t>(state.range(0));
    grainlab::Scene s = *packing(count, law).scene;
    time_steps(state, s);
}

// Effect costs on one packing: each variant copies the settled frictional
// packing and switches one effect, so the ratios compare like with like.
enum class Effect { none, frictionless, rolling, viscous, energy, gravity };

void effect(benchmark::State& state, Effect e) {
    const Packing& base = packing(5792, Law::frictional);
    grainlab::Scene s = *base.scene;
    grainlab::Material m = s.materials().materials[0];
    if (e == Effect::frictionless) m["friction"] = 0.0;
    if (e == Effect::rolling) m["rolling_friction"] = 0.14, m["rolling_stiffness"] = 500.0;
    if (e == Effect::viscous) m["damping_ratio"] = 0.1;
    s.set_material(0, m);
    if (e == Effect::energy) s.set_track_energy(true);
    if (e == Effect::gravity) s.set_gravity({0.0, -9.81});
    time_steps(state, s);
}

// Threads: a copy of the frictional packing stepped on 1 or 2 threads (the
// same bits either way), so the two rows compare like with like.
void threads(benchmark::State& state) {
    const Packing& base = packing(static_cast<std::size_t>(state.range(1)), Law::frictional);
    grainlab::Scene s = *base.scene;
    s.set_threads(static_cast<unsigned>(state.range(0)));
    time_steps(state, s);
}

// Friction's own cost, with the rearrangements taken out: the frictionless
// packing with its top wall stopped and settled, stepped as it is and with
// friction switched on. Under compression the two differ in how often the pair
// list is rebuilt, not in the contact law: the frictionless packing rearranges
// (a rebuild every ~30 steps against ~360 with friction), and the frictional
// one with friction switched off collapses (every ~25). At rest, friction
// switched on moves nothing, so both rebuild as rarely and the rows differ by
// the tangential law alone.
const grainlab::Scene& held_packing() {
    static const grainlab::Scene held = [] {
        const Packing& moving = packing(5792, Law::frictionless);
        grainlab::Scene s = *moving.scene;
        grainlab::WallMotion stop;
        stop.velocity = grainlab::Vec2{0.0, 0.0};
        s.set_wall_motion(moving.top_wall, stop);
        s.step(5000);
        return s;
    }();
    return held;
}

void held(benchmark::State& state, double friction) {
    grainlab::Scene s = held_packing();
    grainlab::Material m = s.materials().materials[0];
    m["friction"] = friction;
    s.set_material(0, m);
    time_steps(state, s);
}

void frictionless(benchmark::State& state) { run(state, Law::frictionless); }
void frictional(benchmark::State& state) { run(state, Law::frictional); }
void rolling(benchmark::State& state) { run(state, Law::rolling); }
void clumps(benchmark::State& state) { run(state, Law::clumps); }

}  // namespace

BENCHMARK_CAPTURE(effect, frictional_base, Effect::none)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK_CAPTURE(effect, friction_off, Effect::frictionless)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK_CAPTURE(effect, plus_rolling, Effect::rolling)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK_CAPTURE(effect, plus_viscous, Effect::viscous)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK_CAPTURE(effect, plus_energy, Effect::energy)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK_CAPTURE(effect, plus_gravity, Effect::gravity)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK_CAPTURE(held, frictionless, 0.0)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK_CAPTURE(held, frictional, 0.5)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(frictionless)->Arg(5792)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(rolling)->Arg(5792)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(clumps)->Arg(5792)->Unit(benchmark::kMillisecond)->MinTime(1.0);
// From 100k disks a second holds a few batches of 100 steps, and the pair list
// is rebuilt every ~400 steps: 1000 steps per repetition, so that the rebuilds'
// share is measured, not 0 or 1 rebuild in 100 steps.
BENCHMARK(threads)->ArgNames({"threads", "disks"})->Args({1, 5792})->Args({2, 5792})
    ->Unit(benchmark::kMillisecond)->MinTime(1.0)->UseRealTime();
BENCHMARK(threads)->ArgNames({"threads", "disks"})->Args({1, 100000})->Args({2, 100000})
    ->Unit(benchmark::kMillisecond)->Iterations(10)->UseRealTime();
BENCHMARK(frictional)->Arg(5792)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(frictional)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond)->Iterations(10);

BENCHMARK_MAIN();
