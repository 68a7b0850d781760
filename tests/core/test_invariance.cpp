// Frame invariance: a compressed packing rotated rigidly (bodies, walls, their
// velocities and gravity) about an arbitrary point must carry the same contact
// forces, at the start and after a stretch of wall-driven compression.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <utility>

#include <gtest/gtest.h>

#include "scenes.hpp"

namespace grainlab::testing {
namespace {

constexpr double kSpacing = 2e-3;

struct Packing {
    std::vector<DiskDef> disks;
    std::vector<WallDef> walls;
};

Packing compressed_packing() {
    Packing p;
    LatticeDef def;
    def.nx = def.ny = 16;
    def.spacing = kSpacing;
    def.overlap = 0.02;
    def.jitter = 0.01;
    def.speed = 0.05;
    def.spin = 20.0;
    p.disks = lattice_disks(def);
    p.walls = box_walls(shrunk(outline(p.disks), 0.005 * kSpacing), kSpacing, 1);
    const double u = 0.05;   // walls move inwards [m/s]
    p.walls[0].velocity = {u, 0.0};
    p.walls[1].velocity = {-u, 0.0};
    p.walls[2].velocity = {0.0, u};
    p.walls[3].velocity = {0.0, -u};
    return p;
}

Scene make(const Packing& p, Vec2 centre, double angle) {
    SceneSettings set;
    // Fixed: the automatic step is a Gershgorin bound built from |n_x| + |n_y|,
    // which is not rotation invariant (a valid bound either way).
    set.dt = 4e-7;
    set.gravity = rotate({0.0, -9.81}, std::cos(angle), std::sin(angle));
    // No local damping: Cundall's damping acts per global axis, F_d,x = -alpha
    // |F_x| sign(v_x), so it is not rotation invariant by definition. Viscous
    // damping, along the contact normal, is.
    Material grain;   // mu 0.5, shear springs on
    grain["damping_ratio"] = 0.1;
    Material wall;
    wall["friction"] = 0.3;
    Scene s(set);
    s.add_material(grain);
    s.add_material(wall);
    for (const DiskDef& d : p.disks) s.add_disk(rotated(d, centre, angle));
    for (const WallDef& w : p.walls) s.add_wall(rotated(w, centre, angle));
    return s;
}

// Largest relative difference of contact force magnitudes |(fn, fs)|.
double worst_force_difference(const Scene& a, const Scene& b, std::size_t* count) {
    std::map<ContactKey, double> fa;
    double mean = 0.0;
    for (const ContactInfo& c : a.contacts()) {
        fa[key_of(c)] = std::hypot(c.fn, c.fs);
        mean += std::hypot(c.fn, c.fs);
    }
    mean /= double(fa.size());
    double worst = 0.0;
    std::size_t matched = 0;
    for (const ContactInfo& c : b.contacts()) {
        const double f = std::hypot(c.fn, c.fs);
        const auto it = fa.find(key_of(c));
        if (it == fa.end()) {
            // Only a contact at the round-off limit of touching may exist in one frame only.
            EXPECT_LT(f, 1e-9 * mean) << "contact " << c.body_a << "-" << c.body_b << " only in the rotated frame";
            continue;
        }
        ++matched;
        // Relative to the contact's own force, floored at 1e-3 of the mean so that
        // a barely touching contact (overlap ~ round-off of the coordinates) does not count.
        worst = std::max(worst, std::fabs(f - it->second) / std::max(it->second, 1e-3 * mean));
    }
    EXPECT_GE(matched + 2, fa.size());
    *count = matched;
    return worst;
}

TEST(Invariance, RigidRotationKeepsContactForces) {
    const Packing p = compressed_packing();
    Scene ref = make(p, {0.0, 0.0}, 0.0);
    Scene rot = make(p, {0.37, -1.3}, 0.7);   // arbitrary centre and angle
    for (int stage = 0; stage < 2; ++stage) {
        const int steps = stage == 0 ? 1 : 1500;
        ref.step(steps);
        rot.step(steps);
        std::size_t count = 0;
        const double worst = worst_force_difference(ref, rot, &count);
        std::printf("after %llu steps: %zu contacts\n", static_cast<unsigned long long>(ref.steps()), count);
        report("worst relative contact force difference", worst, 0.0, 1e-6);
        EXPECT_GT(count, 500u);
        // Coordinates ~1 m rotated by cos/sin carry ~1e-16 m errors against
        // overlaps ~1e-5 m: ~1e-11 at the start, and growth over 1500 steps
        // of a dense packing stays many decades below the spec's 1e-6.
        EXPECT_LT(worst, 1e-6);
    }
    // The compression happened: the walls moved 0.05 m/s x t = 30 um each.
    EXPECT_NEAR(ref.walls()[0].a.x - outline(p.disks).xmin, 0.005 * kSpacing + 0.05 * ref.time(), 1e-12);
}

}  // namespace
}  // namespace grainlab::testing
