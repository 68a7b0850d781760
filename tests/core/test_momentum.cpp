// Free bodies (no walls, no gravity): pair forces are equal and opposite, and
// the shear force's torques on the two bodies, (r_i - overlap/2) s and
// (r_j - overlap/2) s, cancel the moment d s of the force couple, so linear
// momentum sum m v and angular momentum about any point
// sum m (x - o) x v + I w are conserved to round-off by the leapfrog scheme
// (x at step n+1 with v, w at n+1/2: the state the scene holds).
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "scenes.hpp"

namespace grainlab::testing {
namespace {

// A hot frictional gas held by a closed ring of touching, 1000x denser disks:
// all free bodies, colliding over and over.
Scene ring_of_gas(double damping_ratio) {
    Material gas, ring;   // both frictional (mu 0.5)
    gas["damping_ratio"] = ring["damping_ratio"] = damping_ratio;
    ring.density = 1000.0 * gas.density;
    LatticeDef def;
    def.nx = def.ny = 12;
    def.spacing = 3e-3;
    def.overlap = -0.4;   // radii 0.9 - 1.5 mm on a 3 mm lattice: not touching
    def.speed = 2.0;
    def.spin = 1000.0;    // omega r up to 1.5 m/s: the shear springs work both ways
    def.drift = {0.3, -0.2};
    def.origin = {0.05, 0.02};   // away from the reference point, the origin
    std::vector<DiskDef> disks = lattice_disks(def);
    const Rect box = outline(disks);
    const Vec2 mid{0.5 * (box.xmin + box.xmax), 0.5 * (box.ymin + box.ymax)};
    const int n_ring = 48;
    const double rc = 0.03, rr = rc * std::sin(kPi / n_ring);   // neighbours just touch
    for (int k = 0; k < n_ring; ++k) {
        DiskDef d;
        d.x = mid.x + rc * std::cos(2 * kPi * k / n_ring);
        d.y = mid.y + rc * std::sin(2 * kPi * k / n_ring);
        d.radius = rr;
        d.material = 1;
        disks.push_back(d);
    }
    return build_scene(SceneSettings{}, {gas, ring}, disks, {});
}

class FreeBodies : public ::testing::TestWithParam<double> {};   // the damping ratio

TEST_P(FreeBodies, LinearAndAngularMomentumAreConserved) {
    Scene s = ring_of_gas(GetParam());
    const Vec2 o{0.0, 0.0};
    const Vec2 p0 = linear_momentum(s);
    const double l0 = angular_momentum(s, o);
    // Round-off scales: the sums of the magnitudes of the terms.
    double p_scale = 0.0, l_scale = 0.0;
    for (const DiskKin& k : s.disks().kin) {
        p_scale += k.m * std::hypot(k.vx, k.vy);
        l_scale += k.m * std::hypot(k.x, k.y) * std::hypot(k.vx, k.vy) + 0.5 * k.m * k.r * k.r * std::fabs(k.w);
    }
    std::size_t contact_steps = 0;
    const int steps = 8000;
    for (int n = 0; n < steps; ++n) {
        s.step();
        contact_steps += s.contact_count();
    }
    const Vec2 p1 = linear_momentum(s);
    const double l1 = angular_momentum(s, o);
    std::printf("damping ratio %g: %d steps, %.1f contacts per step on average\n", GetParam(), steps,
                double(contact_steps) / steps);
    ASSERT_GT(contact_steps, 5u * steps);   // collisions all along, not a free flight
    const double dp = norm(p1 - p0) / p_scale, dl = std::fabs(l1 - l0) / l_scale;
    report("|P - P0| / sum m|v|", dp, 0.0, 1e-12);
    report("|L - L0| / sum (m|x||v| + I|w|)", dl, 0.0, 1e-12);
    // 8000 steps of ~1e-16 relative round-off each, accumulating at worst linearly.
    EXPECT_LT(dp, 1e-12);
    EXPECT_LT(dl, 1e-12);
}

INSTANTIATE_TEST_SUITE_P(Damping, FreeBodies, ::testing::Values(0.0, 0.3));

}  // namespace
}  // namespace grainlab::testing
