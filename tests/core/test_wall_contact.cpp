// A disk on a horizontal wall under gravity: static overlap, Coulomb sliding
// with rotation held, and the slide-to-roll transition of a free cylinder.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "scenes.hpp"

namespace grainlab::testing {
namespace {

constexpr double kG = 9.81;
constexpr double kR = 0.01;   // disk radius [m]

struct FloorScene {
    Scene scene;
    double mass = 0.0, kn = 0.0;   // disk mass, contact normal stiffness
};

// One disk of radius kR on the wall y = 0, its centre at y = kR - overlap.
FloorScene floor_scene(const SceneSettings& set, Material disk, Material wall, double overlap, double vx,
                       std::uint32_t fixity = kFreeAll) {
    FloorScene f{Scene(set)};
    f.scene.add_material(disk);
    f.scene.add_material(wall);
    DiskDef d;
    d.x = 0.0, d.y = kR - overlap, d.radius = kR, d.vx = vx, d.material = 0, d.fixity = fixity;
    f.scene.add_disk(d);
    WallDef w;
    w.a = {-1.0, 0.0}, w.b = {1.0, 0.0}, w.material = 1;
    f.scene.add_wall(w);
    f.mass = disk_mass(disk.density, kR);
    f.kn = series_k(disk["kn"], wall["kn"]);
    return f;
}

void expect_rest_overlap(SceneSettings set, double damping_ratio, const char* label) {
    Material disk, wall;
    disk["friction"] = wall["friction"] = 0.0;
    disk["kn"] = 5e8, wall["kn"] = 1e9;   // different, so that the series combination matters
    disk["damping_ratio"] = wall["damping_ratio"] = damping_ratio;
    set.gravity = {0.0, -kG};
    FloorScene f = floor_scene(set, disk, wall, 0.0, 0.0);
    f.scene.step(5000);   // > 500 periods of the contact oscillation
    const double expected = f.mass * kG / f.kn;
    const double overlap = kR - f.scene.disks().kin[0].y;
    std::printf("%s\n", label);
    report("rest overlap / (m g / k)", overlap / expected, 1.0, 5e-3);
    // The spec's 0.5%; a settled disk is at m g / k to round-off.
    EXPECT_NEAR(overlap / expected, 1.0, 5e-3) << label;
    const auto c = f.scene.contacts();
    ASSERT_EQ(c.size(), 1u);
    EXPECT_NEAR(c[0].fn / (f.mass * kG), 1.0, 5e-3) << label;
    EXPECT_LT(c[0].normal.y, 0.0);   // from the disk towards the wall
}

TEST(WallContact, RestingOverlapWithLocalDamping) {
    SceneSettings set;
    set.local_damping = 0.7;
    expect_rest_overlap(set, 0.0, "local damping 0.7");
}

TEST(WallContact, RestingOverlapWithViscousDamping) {
    expect_rest_overlap(SceneSettings{}, 0.5, "viscous damping ratio 0.5");
}

Material frictional(double mu) {
    Material m;
    m["friction"] = mu;
    return m;
}

TEST(WallContact, SlidingWithRotationHeldDeceleratesAtMuG) {
    const double mu = 0.3, v0 = 1.0;
    SceneSettings set;
    set.gravity = {0.0, -kG};
    FloorScene f = floor_scene(set, frictional(mu), frictional(mu), 0.0, v0, kFixRotation);
    // Start at the static overlap so that the normal force is m g from the first step.
    f.scene.set_position(f.scene.disks().id[0], {f.scene.disks().kin[0].x, kR - f.mass * kG / f.kn});
    const double t_stop = v0 / (mu * kG);
    double t1 = -1, v1 = 0, t2 = -1, v2 = 0;
    while (f.scene.time() < 1.2 * t_stop) {
        f.scene.step();
        const double t = f.scene.time(), v = f.scene.disks().kin[0].vx;
        if (t1 < 0 && t > 0.1 * t_stop) t1 = t, v1 = v;
        if (t2 < 0 && t > 0.9 * t_stop) t2 = t, v2 = v;
    }
    // Both samples are half-step velocities, so the half-step offset cancels.
    const double decel = (v1 - v2) / (t2 - t1);
    report("sliding deceleration / (mu g)", decel / (mu * kG), 1.0, 5e-3);
    EXPECT_NEAR(decel / (mu * kG), 1.0, 5e-3);   // the spec's 0.5%
    // The sliding distance v0^2 / (2 mu g); the stick spring's stretch mu m g / ks ~ 1e-8 m is negligible.
    const double distance = f.scene.disks().kin[0].x;
    report("sliding distance / (v0^2 / (2 mu g))", distance / (v0 * v0 / (2 * mu * kG)), 1.0, 5e-3);
    EXPECT_NEAR(distance / (v0 * v0 / (2 * mu * kG)), 1.0, 5e-3);
    // Stuck at the end: what is left is the elastic stick oscillation of the
    // shear spring, amplitude mu m g / sqrt(ks m) ~ 2.5e-4 m/s here.
    EXPECT_LT(std::fabs(f.scene.disks().kin[0].vx), 1e-3 * v0);
    EXPECT_EQ(f.scene.disks().kin[0].w, 0.0);   // held
}

TEST(WallContact, SlidingCylinderEndsRollingAtTwoThirdsSpeed) {
    const double mu = 0.3, v0 = 1.0;
    SceneSettings set;
    set.gravity = {0.0, -kG};
    FloorScene f = floor_scene(set, frictional(mu), frictional(mu), 0.0, v0);
    f.scene.set_position(f.scene.disks().id[0], {f.scene.disks().kin[0].x, kR - f.mass * kG / f.kn});
    // Slip ends at t = v0 / (3 mu g) for I = m r^2 / 2; run three times that, then
    // average over the last stretch to filter the stick oscillation of the shear spring.
    const double t_roll = v0 / (3 * mu * kG);
    while (f.scene.time() < 3 * t_roll) f.scene.step();
    double v = 0, wr = 0;
    const int n_avg = 2000;
    for (int k = 0; k < n_avg; ++k) {
        f.scene.step();
        v += f.scene.disks().kin[0].vx / n_avg;
        wr += f.scene.disks().kin[0].w * kR / n_avg;
    }
    report("final speed / (2/3 v0)", v / (2.0 * v0 / 3.0), 1.0, 1e-2);
    EXPECT_NEAR(v / (2.0 * v0 / 3.0), 1.0, 1e-2);   // the spec's 1%
    // Rolling without slip: v = -omega r (clockwise for motion to +x). The
    // residual stick oscillation, ~6e-4 m/s in amplitude, averages out over
    // ~300 periods; the lever arm r - overlap/2 differs from r by 2e-7.
    report("-omega r / v", -wr / v, 1.0, 1e-4);
    EXPECT_NEAR(-wr / v, 1.0, 1e-4);
}

}  // namespace
}  // namespace grainlab::testing
