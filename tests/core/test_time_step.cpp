// The automatic time step. For the leapfrog scheme the stable limit is
// dt < 2 / omega_max, omega_max^2 the largest eigenvalue of M^-1 K. For one
// contact K = k g g^T, so omega^2 = k g^T M^-1 g:
//   normal mode: k_n (1/m1 + 1/m2)            (disk on wall: k_n / m)
//   shear mode:  k_s (1/m1 + 1/m2 + b1^2/I1 + b2^2/I2)   (wall: k_s (1/m + b^2/I))
// with b the lever arms r - overlap/2. Scene::step_bound() must stay below
// 2 / omega_max; a dense packing run at the automatic step must stay bounded.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "scenes.hpp"

namespace grainlab::testing {
namespace {

Material mat(double density, double kn, double ks, double mu) {
    Material m;
    m.density = density, m["kn"] = kn, m["ks"] = ks, m["friction"] = mu;
    return m;
}

// The bound must be safe, and no more than 2x pessimistic for these systems
// (Gershgorin's row sums over 6 degrees of freedom, and the one-twin floor).
void expect_bound(Scene& s, double omega_true, const char* label) {
    const StepBound b = s.step_bound();
    const double limit = 2.0 / omega_true;
    std::printf("%s: critical_dt %.6g s, 2/omega_true %.6g s\n", label, b.critical_dt, limit);
    report("critical_dt / (2 / omega_true)", b.critical_dt / limit, 1.0, 0.0);
    EXPECT_LE(b.critical_dt, limit * (1.0 + 1e-12)) << label;   // 1e-12: round-off of the sums
    EXPECT_GE(b.critical_dt, 0.5 * limit) << label;
}

void two_disks(double mu, const char* label) {
    const Material m1 = mat(2650, 5e8, 2.5e8, mu), m2 = mat(1000, 3e8, 1.5e8, mu);
    const double r1 = 1e-3, r2 = 2e-3, overlap = 1e-6;
    Scene s;
    s.add_material(m1);
    s.add_material(m2);
    DiskDef a, b;
    a.radius = r1, a.material = 0;
    b.x = (r1 + r2 - overlap) * 0.6, b.y = (r1 + r2 - overlap) * 0.8, b.radius = r2, b.material = 1;
    s.add_disk(a);
    s.add_disk(b);
    const double ma = disk_mass(m1.density, r1), mb = disk_mass(m2.density, r2);
    const double ia = disk_inertia(m1.density, r1), ib = disk_inertia(m2.density, r2);
    const double ba = r1 - 0.5 * overlap, bb = r2 - 0.5 * overlap;
    const double wn2 = series_k(m1["kn"], m2["kn"]) * (1 / ma + 1 / mb);
    const double ws2 = mu > 0 ? series_k(m1["ks"], m2["ks"]) * (1 / ma + 1 / mb + ba * ba / ia + bb * bb / ib) : 0.0;
    std::printf("omega_normal %.6g, omega_shear %.6g rad/s\n", std::sqrt(wn2), std::sqrt(ws2));
    if (mu > 0) {
        EXPECT_GT(ws2, wn2);   // here the shear-rotation mode is the stiffer one
    }
    expect_bound(s, std::sqrt(std::max(wn2, ws2)), label);
}

TEST(TimeStep, TwoDisksFrictionless) { two_disks(0.0, "two disks, frictionless"); }
TEST(TimeStep, TwoDisksFrictional) { two_disks(0.5, "two disks, frictional"); }

void disk_on_wall(double mu, const char* label) {
    const Material md = mat(2650, 5e8, 2.5e8, mu), mw = mat(2650, 2e9, 1e9, mu);
    const double r = 1e-3, overlap = 1e-6;
    Scene s;
    s.add_material(md);
    s.add_material(mw);
    DiskDef d;
    d.y = r - overlap, d.radius = r;
    s.add_disk(d);
    WallDef w;
    w.a = {-1, 0}, w.b = {1, 0}, w.material = 1;
    s.add_wall(w);
    const double m = disk_mass(md.density, r), i = disk_inertia(md.density, r), b = r - 0.5 * overlap;
    const double wn2 = series_k(md["kn"], mw["kn"]) / m;
    const double ws2 = mu > 0 ? series_k(md["ks"], mw["ks"]) * (1 / m + b * b / i) : 0.0;
    expect_bound(s, std::sqrt(std::max(wn2, ws2)), label);
}

TEST(TimeStep, DiskOnWallFrictionless) { disk_on_wall(0.0, "disk on wall, frictionless"); }
TEST(TimeStep, DiskOnWallFrictional) { disk_on_wall(0.5, "disk on wall, frictional"); }

// The limit is sharp: a disk pressed between two walls, omega^2 = 2 k / m,
// oscillates boundedly just below it and diverges just above. With dashpots
// on the two contacts (ratio z each; the dashpot reads the half-step velocity)
// the mode's damping ratio is zeta = 2 c / (2 m omega) = sqrt(2) z, and the
// limit of the scheme becomes (2 / omega)(sqrt(1 + zeta^2) - zeta) (the root
// of 4 - a^2 - 4 zeta a = 0, a = omega dt, for an eigenvalue -1).
struct Pressed {
    double omega, limit;
};

Pressed pressed_theory(double z) {
    const Material m;
    const double omega = std::sqrt(2.0 * series_k(m["kn"], m["kn"]) / disk_mass(m.density, 1e-3));
    const double zeta = std::sqrt(2.0) * z;
    return {omega, 2.0 / omega * (std::sqrt(1.0 + zeta * zeta) - zeta)};
}

Scene pressed_disk(double z, const SceneSettings& set) {
    Material m;
    m["friction"] = 0.0, m["damping_ratio"] = z;
    return disk_between_walls(m, 1e-3, 1e-6, set);
}

double excursion_at(double z, double dt_factor) {
    SceneSettings set;
    set.dt = dt_factor * pressed_theory(z).limit;
    return largest_excursion(pressed_disk(z, set), 400);
}

TEST(TimeStep, StabilityLimitIsTwoOverOmega) {
    const double below = excursion_at(0.0, 0.98), above = excursion_at(0.0, 1.02);
    report("excursion / initial offset at 0.98 x 2/omega", below, 5.03, 10.0);
    report("excursion / initial offset at 1.02 x 2/omega", above, 1e3, 0.0);
    // At w dt = 1.96 the discrete orbit from rest has amplitude 5.03 x the offset.
    EXPECT_LT(below, 10.0);
    // At w dt = 2.04 the growth factor per step is 1.49.
    EXPECT_GT(above, 1e3);
}

TEST(TimeStep, DampedStabilityLimitAndBound) {
    const double z = 0.3;
    const Pressed theory = pressed_theory(z);
    const double below = excursion_at(z, 0.98), above = excursion_at(z, 1.02);
    report("damped: excursion / initial offset at 0.98 x limit", below, 1.0, 10.0);
    report("damped: excursion / initial offset at 1.02 x limit", above, 1e3, 0.0);
    EXPECT_LT(below, 10.0);   // the theory's limit, from both sides
    EXPECT_GT(above, 1e3);
    SceneSettings set;
    set.dt_safety = 1.0;   // the largest allowed: the automatic step is the bound itself
    Scene s = pressed_disk(z, set);
    const double bound = s.step_bound().critical_dt;
    report("damped: critical_dt / limit", bound / theory.limit, 1.0, 0.0);
    EXPECT_LE(bound, theory.limit * (1.0 + 1e-12));
    EXPECT_GE(bound, 0.5 * theory.limit);
    EXPECT_LT(largest_excursion(s, 400), 10.0);
}

TEST(TimeStep, TwoDampedDisks) {
    // One contact: the mode's damping ratio is the contact's, and the limit is
    // (2 / omega)(sqrt(1 + z^2) - z) with omega^2 = k (1/m1 + 1/m2).
    const double z = 0.5, r1 = 1e-3, r2 = 1.5e-3;
    Material m;
    m["friction"] = 0.0, m["damping_ratio"] = z;
    Scene s;
    s.add_material(m);
    DiskDef a, b;
    a.radius = r1, b.radius = r2, b.x = r1 + r2 - 1e-6;
    s.add_disk(a);
    s.add_disk(b);
    const double m1 = disk_mass(m.density, r1), m2 = disk_mass(m.density, r2);
    const double omega = std::sqrt(series_k(m["kn"], m["kn"]) * (1 / m1 + 1 / m2));
    const double limit = 2.0 / omega * (std::sqrt(1 + z * z) - z);
    const double bound = s.step_bound().critical_dt;
    report("two damped disks: critical_dt / limit", bound / limit, 1.0, 0.0);
    EXPECT_LE(bound, limit * (1.0 + 1e-12));
    EXPECT_GE(bound, 0.5 * limit);
}

TEST(TimeStep, DensePackingAtAutomaticStepStaysBounded) {
    SceneSettings set;   // automatic step, safety 0.5; no damping of any kind
    set.track_energy = true;
    Material grain;      // mu 0.5: the shear-rotation modes are the stiffest
    Material wall = mat(2650, 5e9, 2.5e9, 0.5);   // 10x stiffer walls
    LatticeDef def;
    def.nx = def.ny = 16;
    def.overlap = 0.02;
    def.jitter = 0.01;
    def.spin = 100.0;
    const auto disks = lattice_disks(def);
    Scene s = build_scene(set, {grain, wall}, disks, box_walls(shrunk(outline(disks), 1e-5), 2e-3, 1));
    s.step(1);
    const double e0 = s.energy().initial_stored;
    double ke_max = 0.0, e_max = 0.0;
    for (int c = 0; c < 200; ++c) {
        s.step(100);
        ke_max = std::max(ke_max, s.energy().kinetic);
        e_max = std::max(e_max, s.energy().stored());
    }
    std::printf("automatic dt %.4g s over %llu steps; %zu contacts\n", s.dt(),
                static_cast<unsigned long long>(s.steps()), s.contact_count());
    report("largest stored energy / initial", e_max / e0, 1.0, 1e-2);
    report("largest kinetic energy / initial stored", ke_max / e0, 1.0, 0.0);
    ASSERT_GT(s.contact_count(), 500u);
    // Without damping only slip removes energy, and the scheme's energy error
    // is a bounded O((w dt)^2) ripple; an unstable mode would grow without bound.
    EXPECT_LT(e_max, 1.01 * e0);
    EXPECT_LT(ke_max, 1.01 * e0);
}

}  // namespace
}  // namespace grainlab::testing
