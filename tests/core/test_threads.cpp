// One thread or two: the same bits. The step is split into two fixed parts
// (core/thread_team.hpp) whatever the thread count, so every force and energy
// sum is formed in the same order; these scenes check the whole state hash
// and the energy ledger for 1 and 2 threads, with every effect that has a
// per-part sum: friction, rolling, viscous and local damping, gravity, energy
// tracking, servo-driven walls, clumps among free disks, and a removal and an
// addition of bodies mid-run (which move the split between the parts).
#include <gtest/gtest.h>

#include <cstring>

#include "core/clump_template.hpp"
#include "core/error.hpp"
#include "core/fill.hpp"
#include "core/state_hash.hpp"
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
    disk.damping_ratio = 0.1;
    disk.rolling_friction = 0.1;
    Scene s = gas_box(set, disk, Material{}, 200, 1.0, 21);
    s.set_wall_motion(3, wall_velocity({0.0, -0.2}));
    return s;
}

TEST(Threads, PourIsBitIdenticalOnOneAndTwoThreads) {
    Scene one = pour(1), two = pour(2);
    for (int chunk = 0; chunk < 6; ++chunk) {
        one.step(500);
        two.step(500);
        ASSERT_EQ(state_hash(one), state_hash(two)) << "after " << one.steps() << " steps";
    }
    // The decomposition was exercised: pairs in both parts and across them.
    const auto groups = two.pair_groups();
    EXPECT_GT(groups[0], 0u);
    EXPECT_GT(groups[1], 0u);
    EXPECT_GT(groups[2], 0u);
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
    m.friction = 0.5;
    m.rolling_friction = 0.05;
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
    EXPECT_GT(one.pair_groups()[0], 0u);
    expect_same_ledger(one.energy(), two.energy());
}

TEST(Threads, SwitchingThreadCountMidRunChangesNothing) {
    Scene steady = pour(1), switched = pour(1);
    steady.step(3000);
    switched.step(1000);
    switched.set_threads(2);
    switched.step(1000);
    Scene copy = switched;   // a copy has its own worker
    copy.set_threads(1);
    copy.step(1000);
    EXPECT_EQ(state_hash(steady), state_hash(copy));
}

TEST(Threads, OnlyOneOrTwo) {
    Scene s;
    EXPECT_THROW(s.set_threads(0), InputError);
    EXPECT_THROW(s.set_threads(3), InputError);
}

}  // namespace
}  // namespace grainlab::testing
