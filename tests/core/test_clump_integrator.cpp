// The clump integrator's AVX-512 blocks (core/clump_integrator_avx512.hpp)
// against its one-clump loop, the reference: from the same state and loads,
// every variant the blocks take (local damping, gravity, energy bookkeeping)
// must give the same bits in every disk and clump array, and the energy sums
// within round-off of the lane order. And the row order the blocks rely on:
// after a rebuild each clump's members are consecutive rows, the clumps in
// row order, so that nearly every block of eight binary clumps is taken.
#include <cmath>
#include <cstring>
#include <random>

#include <gtest/gtest.h>

#include "core/clump_integrator_avx512.hpp"   // first: the intrinsics inside a warning suppression
#include "core/effects.hpp"
#include "core/fill.hpp"
#include "core/integrator.hpp"
#include "scenes.hpp"

namespace grainlab::testing {
namespace {

// 400 binary clumps poured into a box and stepped until they touch.
Scene settled_clumps() {
    SceneSettings set;
    set.gravity = {0.0, -9.81};
    Scene s(set);
    s.add_material(Material{});
    const double w = 0.05, h = 0.06;
    for (const WallDef& wd : box_walls({0.0, 0.0, w, h}, 1e-3, 0)) s.add_wall(wd);
    FillDef f;
    f.xmin = 0.0, f.ymin = 0.0, f.xmax = w, f.ymax = h;
    f.count = 400, f.rmin = 0.75e-3, f.rmax = 1e-3, f.seed = 5;
    f.clump_template = s.add_clump_template(binary_clump_template(1.1));
    fill_disks(s, f);
    s.step(3000);
    return s;
}

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

TEST(ClumpIntegrator, MembersInConsecutiveRowsClumpsInRowOrder) {
    const Scene s = settled_clumps();
    const ClumpStore& c = s.clumps();
    ASSERT_EQ(c.size(), 400u);
    for (std::size_t k = 0; k < c.size(); ++k) {
        ASSERT_EQ(c.first[k + 1] - c.first[k], 2u);
        EXPECT_EQ(c.member_row[c.first[k] + 1], c.member_row[c.first[k]] + 1) << "clump " << k;
        if (k > 0) {
            EXPECT_EQ(c.member_row[c.first[k]], c.member_row[c.first[k - 1]] + 2) << "clump " << k;
        }
    }
}

TEST(ClumpIntegrator, BlocksGiveTheOneClumpLoopsBits) {
    const Scene settled = settled_clumps();
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    // Loads on every member of either sign, and spins of either sign (local
    // damping takes their signs); one clump turns too far for the blocks'
    // Taylor rotation in one step, so its block goes the one-clump way.
    DiskStore disks = settled.disks();
    ClumpStore clumps = settled.clumps();
    for (Load& l : disks.load) l = {u(rng) * 1e-2, u(rng) * 1e-2, u(rng) * 1e-5};
    // The spins and velocities small beside one step's change, so that a
    // rounding of the loads' sum shows in the bits of every result.
    for (double& w : clumps.w) w = u(rng) * 1e-4;
    for (Vec2& v : clumps.vel) v = {u(rng) * 1e-8, u(rng) * 1e-8};
    const std::size_t fast = 101;
    clumps.w[fast] = 5e4;   // 5e4 rad/s x dt > 1e-2
    for (unsigned variant = 0; variant < 8; ++variant) {
        const unsigned effects = ((variant & 1) ? kTrackEnergy : 0u) | ((variant & 2) ? kLocalDamping : 0u) |
                                 ((variant & 4) ? kGravity : 0u);
        DiskStore da = disks, db = disks;
        ClumpStore ca = clumps, cb = clumps;
        EnergyStep ea, eb;
        const double dt = 2e-7;
        auto args = [&](DiskStore& d, ClumpStore& c, EnergyStep& e) {
            return IntegratorArgs{&d, &c, 0, c.size(), {0.0, -9.81}, 0.7, 1.01 * dt, dt, &e};
        };
        const double ra = clump_integrator(effects)(args(da, ca, ea));
        const double rb = scalar_clump_integrator(effects)(args(db, cb, eb));
        SCOPED_TRACE("effects " + std::to_string(effects));
        EXPECT_EQ(ra, rb);
        EXPECT_TRUE(same_bits(da.kin, db.kin));
        EXPECT_TRUE(same_bits(da.angle, db.angle));
        EXPECT_TRUE(same_bits(da.load, db.load));
        EXPECT_TRUE(same_bits(ca.pos, cb.pos));
        EXPECT_TRUE(same_bits(ca.vel, cb.vel));
        EXPECT_TRUE(same_bits(ca.rot, cb.rot));
        EXPECT_TRUE(same_bits(ca.w, cb.w));
        EXPECT_TRUE(same_bits(ca.angle, cb.angle));
        // The loads were cleared and the bodies moved: the comparison is not of untouched arrays.
        EXPECT_EQ(da.load[0].fx, 0.0);
        EXPECT_NE(ca.pos[0].x, clumps.pos[0].x);
        EXPECT_NE(ca.w[0], clumps.w[0]);
        if (effects & kTrackEnergy) {
            EXPECT_GT(ea.kinetic, 0.0);
            EXPECT_NEAR(ea.kinetic, eb.kinetic, 1e-12 * eb.kinetic);
            EXPECT_NEAR(ea.gravity_potential, eb.gravity_potential, 1e-12 * std::fabs(eb.gravity_potential));
            EXPECT_NEAR(ea.local_damping, eb.local_damping, 1e-12 * std::fabs(eb.local_damping));
            if (effects & kLocalDamping) {
                EXPECT_NE(eb.local_damping, 0.0);
            }
        }
    }
#if defined(__AVX512F__)
    // The blocks were taken: all but the fast clump's.
    std::size_t taken = 0, blocks = 0;
    avx512::ClumpLanes lanes;
    for (std::size_t k = 0; k + 8 <= clumps.size(); k += 8, ++blocks) {
        ClumpStore c = clumps;
        DiskStore d = disks;
        taken += avx512::advance_binary_clumps<false, false, false>(d, c, k, {{0.0, 0.0}, 0.0, 2e-7, 2e-7}, lanes);
    }
    EXPECT_EQ(taken, blocks - 1);
#else
    GTEST_SKIP() << "built without AVX-512: the clump integrator is the one-clump loop";
#endif
}

}  // namespace
}  // namespace grainlab::testing
