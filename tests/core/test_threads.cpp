// Any thread count: the same bits. The step is split into fixed parts
// (core/contacts.hpp, kParts) whatever the thread count, so every force and
// energy sum is formed in the same order; these scenes check the whole state
// hash and the energy ledger for 1 to 4 threads (more threads than this
// machine's cores too), with every effect that has a per-part sum: friction,
// rolling, viscous and local damping, gravity, energy tracking, servo-driven
// walls, clumps among free disks, and a removal and an addition of bodies
// mid-run (which move the bounds between the parts).
#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "core/clump_template.hpp"
#include "core/error.hpp"
#include "core/fill.hpp"
#include "core/state_hash.hpp"
#include "core/thread_governor.hpp"
#include "scenes.hpp"

namespace grainlab::testing {
namespace {

// Same bits, not just close: compare the representations.
bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void expect_same_ledger(const EnergyLedger& a, const EnergyLedger& b) {
    EXPECT_TRUE(same_bits(a.kinetic, b.kinetic));
    EXPECT_TRUE(same_bits(a.elastic, b.elastic));
    EXPECT_TRUE(same_bits(a.friction, b.friction));
    EXPECT_TRUE(same_bits(a.local_damping, b.local_damping));
    EXPECT_TRUE(same_bits(a.viscous_damping, b.viscous_damping));
    EXPECT_TRUE(same_bits(a.rolling, b.rolling));
    EXPECT_TRUE(same_bits(a.wall_work, b.wall_work));
}

// A gas of 200 disks poured into a box whose lid comes down.
Scene pour(unsigned threads) {
    SceneSettings set;
    set.gravity = {0.0, -9.81};
    set.local_damping = 0.3;
    set.track_energy = true;
    set.threads = threads;
    Material disk;
    disk["damping_ratio"] = 0.1;
    disk["rolling_friction"] = 0.1;
    Scene s = gas_box(set, disk, Material{}, 200, 1.0, 21);
    s.set_wall_motion(3, wall_velocity({0.0, -0.2}));
    s.set_adaptive_threads(false);   // every step on all the threads
    return s;
}

TEST(Threads, PourIsBitIdenticalOnOneAndTwoThreads) {
    Scene one = pour(1), two = pour(2);
    for (int chunk = 0; chunk < 6; ++chunk) {
        one.step(500);
        two.step(500);
        ASSERT_EQ(state_hash(one), state_hash(two)) << "after " << one.steps() << " steps";
    }
    // The decomposition was exercised: pairs inside parts and across them.
    const auto split = two.pair_split();
    EXPECT_GT(split.cross, 0u);
    EXPECT_GT(split.own, 0u);
    ASSERT_GT(one.energy().friction, 0.0);
    ASSERT_GT(one.energy().rolling + one.energy().viscous_damping, 0.0);
    expect_same_ledger(one.energy(), two.energy());
}

// Binary clumps among free disks, settling on a floor under a servo-driven lid.
Scene clump_bed(unsigned threads) {
    SceneSettings set;
    set.gravity = {0.0, -9.81};
    set.local_damping = 0.2;
    set.track_energy = true;
    set.threads = threads;
    Scene s(set);
    Material m;
    m["friction"] = 0.5;
    m["rolling_friction"] = 0.05;
    const auto mat = s.add_material(m);
    const double w = 0.03, h = 0.04;
    std::uint32_t lid = 0;
    const Vec2 c[] = {{0, 0}, {w, 0}, {w, h}, {0, h}};
    for (int k = 0; k < 4; ++k) {
        WallDef wall;
        wall.a = c[k];
        wall.b = c[(k + 1) % 4];
        wall.material = mat;
        const auto id = s.add_wall(wall);
        if (k == 2) lid = id;
    }
    FillDef f;
    f.xmax = w;
    f.ymax = h;
    f.count = 150;
    f.rmin = 0.6e-3;
    f.rmax = 0.9e-3;
    f.seed = 5;
    f.material = mat;
    fill_disks(s, f);
    f.count = 60;
    f.seed = 6;
    f.clump_template = s.add_clump_template(binary_clump_template(1.1));
    fill_disks(s, f);
    ServoDef servo;
    servo.walls = {lid};
    servo.target = 2e3;
    servo.max_speed = 0.05;
    s.add_servo(servo);
    s.set_adaptive_threads(false);
    return s;
}

TEST(Threads, ClumpBedWithServoAndBodyChangesIsBitIdentical) {
    Scene one = clump_bed(1), two = clump_bed(2);
    for (Scene* s : {&one, &two}) {
        s->step(3000);
        s->remove_disk(17);   // the split between the parts moves
        s->step(1000);
        DiskDef d;
        d.x = 0.015;
        d.y = 0.02;
        d.radius = 0.3e-3;
        s->add_disk(d);
        s->step(2000);
    }
    EXPECT_EQ(state_hash(one), state_hash(two));
    EXPECT_GT(one.clumps().size(), 0u);
    EXPECT_GT(one.pair_split().cross, 0u);
    expect_same_ledger(one.energy(), two.energy());
}

// A jostling bed: a lattice of slightly overlapping frictional disks with
// rolling resistance, moving and spinning at random, in a box of walls, with
// binary clumps thrown down onto it from the space above.
Scene jostling_bed(unsigned threads, unsigned nx = 24, unsigned ny = 16) {
    SceneSettings set;
    set.gravity = {0.0, -9.81};
    set.track_energy = true;
    set.threads = threads;
    Material m;
    m["friction"] = 0.5;
    m["rolling_friction"] = 0.1;
    m["damping_ratio"] = 0.9;   // the clumps land instead of bouncing off
    LatticeDef lattice;
    lattice.nx = nx;
    lattice.ny = ny;
    lattice.spacing = 2e-3;
    lattice.overlap = 0.0;
    lattice.jitter = 0.0;
    lattice.speed = 0.005;
    lattice.spin = 20.0;
    const std::vector<DiskDef> disks = lattice_disks(lattice);
    Rect box = outline(disks);
    const double bed_top = box.ymax;
    box.ymax += 3e-3;   // room for the clumps
    Scene s = build_scene(set, {m}, disks, box_walls(shrunk(box, 2e-6), 2e-3, 0));
    FillDef f;
    f.xmin = box.xmin;
    f.xmax = box.xmax;
    f.ymin = bed_top;
    f.ymax = box.ymax;
    f.count = 16;
    f.rmin = 0.8e-3;
    f.rmax = 1.0e-3;
    f.seed = 3;
    f.clump_template = s.add_clump_template(binary_clump_template(1.1));
    for (std::uint32_t id : fill_disks(s, f)) s.set_clump_velocity(id, {0.0, -2.0}, 0.0);
    return s;
}

// The state hash after 400 steps of the jostling bed for 1, 2, 3 and 4
// threads (on this 2-core machine 3 and 4 are oversubscribed).
TEST(Threads, StateHashIsTheSameForOneToFourThreads) {
    std::vector<std::uint64_t> hashes;
    for (unsigned threads = 1; threads <= 4; ++threads) {
        Scene s = jostling_bed(threads);
        s.set_adaptive_threads(false);   // every step on all the threads
        s.step(1500);
        hashes.push_back(state_hash(s));
        if (threads > 1) continue;
        // What the hash covers is busy: contacts inside and across parts,
        // against walls, slipping and rolling, and clumps that hit the bed.
        const ContactCounts counts = s.contact_counts();
        EXPECT_GT(counts.disk_disk, 300u);
        EXPECT_GT(counts.disk_wall, 10u);
        EXPECT_GT(s.pair_split().cross, 50u);
        EXPECT_GT(s.energy().friction, 0.0);
        EXPECT_GT(s.energy().rolling, 0.0);
        // Every clump has landed: thrown at 2 m/s, it is slower than 1 m/s.
        ASSERT_EQ(s.clumps().size(), 16u);
        for (const Vec2& v : s.clumps().vel) EXPECT_LT(norm(v), 1.0);
    }
    for (unsigned k = 1; k < hashes.size(); ++k) EXPECT_EQ(hashes[0], hashes[k]) << k + 1 << " threads";
}

// On one thread a part's disks advance in its contact task, block by block
// right behind the block's pairs (Scene::set_fused_advance); otherwise in a
// task of their own after all the contacts. A bed of 12,600 disks has two row
// blocks (Scene::kBlockRows) in each part, so blocks advance while the next
// block's pairs, walls and deferred loads are still to come: the state and
// every energy of the ledger are the same bits as with the disks advanced
// apart and on two threads; and the state is the same bits as with every part
// in one block (where a body's loads are all in before any disk advances; the
// energies, summed per block, differ there in round-off).
TEST(Threads, DisksAdvancingBehindTheirPairsGiveTheSameBits) {
    std::vector<Scene> runs;
    for (int variant = 0; variant < 4; ++variant) {
        runs.push_back(jostling_bed(variant == 2 ? 2 : 1, 140, 90));
        Scene& s = runs.back();
        s.set_adaptive_threads(false);
        if (variant == 1) s.set_fused_advance(false);
        if (variant == 3) s.set_block_rows(1u << 30);
        s.step(300);
    }
    const Scene& fused = runs[0];
    ASSERT_GT(fused.disks().size(), 16u * 512u);   // two blocks a part, at least
    EXPECT_GT(fused.pair_split().cross, 500u);
    EXPECT_GT(fused.contact_counts().disk_wall, 100u);
    EXPECT_GT(fused.energy().friction, 0.0);
    for (std::size_t k = 1; k < runs.size(); ++k) {
        const Scene& other = runs[k];
        EXPECT_EQ(state_hash(fused), state_hash(other)) << "run " << k;
        const EnergyLedger a = fused.energy(), b = other.energy();
        for (auto field : {&EnergyLedger::kinetic, &EnergyLedger::elastic, &EnergyLedger::gravity_potential,
                           &EnergyLedger::friction, &EnergyLedger::local_damping, &EnergyLedger::viscous_damping,
                           &EnergyLedger::rolling, &EnergyLedger::wall_work, &EnergyLedger::boundary_work})
            if (k < 3)
                EXPECT_TRUE(same_bits(a.*field, b.*field)) << "run " << k << ": " << a.*field << " against " << b.*field;
            else   // the energies are summed per block: round-off apart
                EXPECT_NEAR(a.*field, b.*field, 1e-12 * std::abs(a.*field) + 1e-300) << "run " << k;
    }
}

TEST(Threads, SwitchingThreadCountMidRunChangesNothing) {
    Scene steady = pour(1), switched = pour(1);
    switched.set_adaptive_threads(true);   // the governor's choices change nothing either
    steady.step(3000);
    switched.step(1000);
    switched.set_threads(2);
    switched.step(1000);
    Scene copy = switched;   // a copy has its own workers
    copy.set_threads(3);
    copy.step(500);
    copy.set_threads(1);
    copy.step(500);
    EXPECT_EQ(state_hash(steady), state_hash(copy));
}

TEST(Threads, CountFromOneToTheCap) {
    Scene s;
    EXPECT_THROW(s.set_threads(0), InputError);
    EXPECT_THROW(s.set_threads(ThreadTeam::kMaxThreads + 1), InputError);
    s.set_threads(ThreadTeam::kMaxThreads);
    EXPECT_EQ(s.settings().threads, ThreadTeam::kMaxThreads);
}

// The team itself: every task runs exactly once, on whichever thread, for
// more tasks and threads than cores, round after round; a task's exception
// reaches the caller, and the team goes on working after it.
TEST(Threads, TeamRunsEveryTaskOnceAndPassesErrorsOn) {
    ThreadTeam team(5);
    std::vector<std::atomic<int>> runs(37);
    for (int round = 0; round < 200; ++round) {
        auto job = [&](unsigned t) { runs[t].fetch_add(1, std::memory_order_relaxed); };
        team.run(job, static_cast<unsigned>(runs.size()));
    }
    for (const auto& r : runs) EXPECT_EQ(r.load(), 200);
    auto failing = [](unsigned t) {
        if (t == 3) throw std::runtime_error("task 3");
    };
    EXPECT_THROW(team.run(failing, 8), std::runtime_error);
    std::atomic<unsigned> sum{0};
    auto add = [&](unsigned t) { sum.fetch_add(t); };
    team.run(add, 10);
    EXPECT_EQ(sum.load(), 45u);
}

// Phases: every task of a phase may wait for every task of the phases before
// it (as the contact stage's second phase waits for the first's parts), with
// more threads than cores and each thread taking its own block first; the
// waits must never deadlock, and every task must run once per round.
TEST(Threads, PhasesMayWaitOnEarlierPhases) {
    for (unsigned threads : {2u, 3u, 5u}) {
        ThreadTeam team(threads);
        constexpr unsigned kPerPhase = 16, kPhases = 3;
        std::vector<std::atomic<int>> runs(kPerPhase * kPhases);
        for (int round = 0; round < 100; ++round) {
            std::array<std::atomic<unsigned>, kPhases> done{};
            auto job = [&](unsigned t) {
                const unsigned phase = t / kPerPhase;
                if (phase > 0) wait_until([&] { return done[phase - 1].load() == kPerPhase; });
                runs[t].fetch_add(1, std::memory_order_relaxed);
                done[phase].fetch_add(1);
            };
            team.run(job, kPerPhase * kPhases, kPhases);
            for (unsigned q = 0; q < kPhases; ++q) ASSERT_EQ(done[q].load(), kPerPhase) << threads << " threads";
        }
        for (const auto& r : runs) EXPECT_EQ(r.load(), 100) << threads << " threads";
    }
    ThreadTeam team(2);
    auto nothing = [](unsigned) {};
    EXPECT_THROW(team.run(nothing, 10, 3), InputError);   // phases of unequal size
    EXPECT_THROW(team.run(nothing, 8, ThreadTeam::kMaxPhases + 1), InputError);
}

// The governor on a model machine: a step on c threads takes cost(c)
// seconds. Returns the time of `steps` steps and the mean count used.
// `switching`: what the first step on a new count costs on top (the rows
// moving between the cores' caches).
template <typename Cost>
std::pair<double, double> governed(unsigned threads, std::uint64_t steps, Cost cost, double switching = 0.0) {
    ThreadGovernor g;
    g.reset(threads);
    double seconds = 0.0, used = 0.0;
    unsigned last = 1;
    for (std::uint64_t k = 0; k < steps; ++k) {
        const unsigned c = g.threads();
        EXPECT_GE(c, 1u);
        EXPECT_LE(c, threads);
        const double dt = cost(c, k) + (c != last ? switching : 0.0);
        last = c;
        seconds += dt;
        used += c;
        g.record(dt);
    }
    return {seconds, used / double(steps)};
}

// Where threads pay (two cores free: 1.9x), the governor keeps to two and
// loses < 2% to its trials of one; where they do not (the second core busy:
// a step on two threads waits for a descheduled worker, 10x slower), it runs
// on one and loses < 3% to its trials of two; when the machine turns busy
// midway, it follows within a few windows.
TEST(Threads, GovernorKeepsToTheCountThatPays) {
    const std::uint64_t steps = 200000;
    auto quiet = [](unsigned c, std::uint64_t) { return c == 2 ? 1.0 / 1.9 : 1.0; };
    auto busy = [](unsigned c, std::uint64_t) { return c == 2 ? 10.0 : 1.0; };
    const auto [quiet_time, quiet_used] = governed(2, steps, quiet);
    EXPECT_LT(quiet_time, 1.02 * double(steps) / 1.9);
    EXPECT_GT(quiet_used, 1.98);
    const auto [busy_time, busy_used] = governed(2, steps, busy);
    EXPECT_LT(busy_time, 1.03 * double(steps));
    EXPECT_LT(busy_used, 1.01);
    auto turning = [&](unsigned c, std::uint64_t k) { return k < steps / 2 ? quiet(c, k) : busy(c, k); };
    const auto [turning_time, turning_used] = governed(2, steps, turning);
    EXPECT_LT(turning_time, 1.03 * (0.5 * double(steps) / 1.9 + 0.5 * double(steps)));
    // Four threads on a machine where two pay best: mostly two.
    auto two_cores = [](unsigned c, std::uint64_t) { return c == 1 ? 1.0 : (c == 2 ? 0.53 : 2.0); };
    const auto [four_time, four_used] = governed(4, steps, two_cores);
    EXPECT_LT(four_time, 1.05 * 0.53 * double(steps));
    EXPECT_NEAR(four_used, 2.0, 0.05);
}

// A change of count costs a step of its own (the rows move between the cores'
// caches: about two steps' worth at 5792 disks in the host's slow mode); the
// governor must not hold it against either count, or it keeps to whichever it
// started on where they differ by little (two threads 1.13x one: a trial of
// two steps with the switch counted measured 1.9x the cost of one thread).
TEST(Threads, GovernorLooksPastTheCostOfSwitching) {
    const std::uint64_t steps = 20000;
    const auto [gain_time, gain_used] = governed(2, steps, [](unsigned c, std::uint64_t) {
        return c == 2 ? 0.88 : 1.0;
    }, 2.0);
    EXPECT_GT(gain_used, 1.95);
    EXPECT_LT(gain_time, 1.02 * 0.88 * double(steps));
    const auto [loss_time, loss_used] = governed(2, steps, [](unsigned c, std::uint64_t) {
        return c == 2 ? 1.13 : 1.0;
    }, 2.0);
    EXPECT_LT(loss_used, 1.05);
    EXPECT_LT(loss_time, 1.02 * double(steps));
    // And where two threads pay well, with the fast mode's cheaper switch.
    const auto [fast_time, fast_used] = governed(2, steps, [](unsigned c, std::uint64_t) {
        return c == 2 ? 0.55 : 1.0;
    }, 0.6);
    EXPECT_GT(fast_used, 1.98);
    EXPECT_LT(fast_time, 1.02 * 0.55 * double(steps));
}

// A fresh scene's first steps (a benchmark's repetition, a protocol's first
// stage: 800 steps at 100k disks are two seconds): the trials and the first
// measurements must cost little there too. Before the trials were cut to two
// steps and the first count to one thread, the quiet case lost 5.4% (three
// windows of one thread), the busy one 14% with two threads 2x slower and 85%
// with them 10x slower (its first four windows on two); now 1.9%, 1.9%, 5.6%.
TEST(Threads, GovernorLosesLittleInTheFirstSteps) {
    const std::uint64_t steps = 800;
    const auto [quiet_time, quiet_used] = governed(2, steps, [](unsigned c, std::uint64_t) {
        return c == 2 ? 1.0 / 1.9 : 1.0;
    });
    EXPECT_LT(quiet_time, 1.03 * double(steps) / 1.9);
    EXPECT_GT(quiet_used, 1.97);
    const auto [busy_time, busy_used] = governed(2, steps, [](unsigned c, std::uint64_t) {
        return c == 2 ? 2.0 : 1.0;
    });
    EXPECT_LT(busy_time, 1.03 * double(steps));
    EXPECT_LT(busy_used, 1.03);
    const auto [stalled_time, stalled_used] = governed(2, steps, [](unsigned c, std::uint64_t) {
        return c == 2 ? 10.0 : 1.0;
    });
    EXPECT_LT(stalled_time, 1.10 * double(steps));
    std::printf("first %llu steps: quiet %.4f of the best, busy 2x %.4f, busy 10x %.4f; threads used %.3f %.3f %.3f\n",
                static_cast<unsigned long long>(steps), quiet_time / (double(steps) / 1.9), busy_time / double(steps),
                stalled_time / double(steps), quiet_used, busy_used, stalled_used);
}

}  // namespace
}  // namespace grainlab::testing
