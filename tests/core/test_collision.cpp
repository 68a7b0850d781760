// Binary head-on collision of two free disks against the linear
// spring(-dashpot) solution: x'' + 2 z w x' + w^2 x = 0 with w^2 = k / m_eff,
// k the series stiffness and m_eff = m1 m2 / (m1 + m2). With the full linear
// dashpot (it may pull) the overlap returns to zero at t = pi / (w sqrt(1 - z^2))
// and the normal restitution is exp(-pi z / sqrt(1 - z^2)).
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "scenes.hpp"

namespace grainlab::testing {
namespace {

// The collision as measured (duration with entry and exit interpolated,
// restitution, the ledger after it) and the theory's.
struct CollisionResult : BinaryCollision {
    double theory_duration = 0.0;
    double theory_restitution = 0.0;
    double kinetic_before = 0.0;
};

CollisionResult collide(double z) {
    Material m1, m2;
    m1.density = 2650.0, m1["kn"] = 5e8, m1["friction"] = 0.0, m1["damping_ratio"] = z;
    m2.density = 1500.0, m2["kn"] = 2e8, m2["friction"] = 0.0, m2["damping_ratio"] = z;
    const double r1 = 1.0e-3, r2 = 1.5e-3, v0 = 1.0, gap = 1e-5;
    const double mass1 = disk_mass(m1.density, r1), mass2 = disk_mass(m2.density, r2);
    const double m_eff = mass1 * mass2 / (mass1 + mass2), k = series_k(m1["kn"], m2["kn"]);
    const double w = std::sqrt(k / m_eff);

    CollisionResult out;
    out.theory_duration = kPi / (w * std::sqrt(1.0 - z * z));
    out.theory_restitution = std::exp(-kPi * z / std::sqrt(1.0 - z * z));

    SceneSettings set;
    set.dt = kPi * std::sqrt(m_eff / k) / 500.0;   // 500 steps per undamped contact
    set.track_energy = true;
    static_cast<BinaryCollision&>(out) = binary_collision(m1, m2, r1, r2, v0, gap, set);
    out.kinetic_before = 0.5 * m_eff * v0 * v0;   // of the relative motion, all a contact can take
    return out;
}

TEST(Collision, UndampedDurationAndRestitution) {
    const CollisionResult r = collide(0.0);
    report("undamped duration / theory", r.duration / r.theory_duration, 1.0, 1e-2);
    report("undamped restitution", r.restitution, 1.0, 1e-3);
    // Leapfrog frequency error at w dt = pi/500 is (w dt)^2/24 ~ 2e-6; 1% is the spec.
    EXPECT_NEAR(r.duration / r.theory_duration, 1.0, 1e-2);
    // Linear spring + leapfrog conserves the discrete energy; only the two kinks
    // at entry and exit cost O((w dt)^2). 0.1% is the spec.
    EXPECT_NEAR(r.restitution, 1.0, 1e-3);
}

class DampedCollision : public ::testing::TestWithParam<double> {};

TEST_P(DampedCollision, RestitutionAndDuration) {
    const double z = GetParam();
    const CollisionResult r = collide(z);
    std::printf("z = %g\n", z);
    report("damped restitution / theory", r.restitution / r.theory_restitution, 1.0, 1e-2);
    report("damped duration / theory", r.duration / r.theory_duration, 1.0, 1e-2);
    // The dashpot reads the half-step velocity: a lag of dt/2, O(z w dt) ~ 2e-3
    // relative at w dt = pi/500; the spec asks 1%.
    EXPECT_NEAR(r.restitution / r.theory_restitution, 1.0, 1e-2)
        << "z = " << z << " restitution " << r.restitution << " theory " << r.theory_restitution;
    EXPECT_NEAR(r.duration / r.theory_duration, 1.0, 1e-2)
        << "z = " << z << " duration " << r.duration << " theory " << r.theory_duration;
    // The dashpot's loss is (1 - e^2) of the collision energy, and the ledger
    // must book it: its only error is the scheme's O((w dt)^2) ~ 4e-5 (measured
    // 1e-5 to 2e-5). Missing the last contact step's dashpot work cost 6e-4 to 1.5e-3.
    const double loss = (1 - r.restitution * r.restitution) * r.kinetic_before;
    report("dashpot loss / ((1 - e^2) KE_rel)", r.viscous / loss, 1.0, 1e-4);
    report("|imbalance| / dashpot loss", std::fabs(r.imbalance) / r.viscous, 0.0, 1e-4);
    EXPECT_NEAR(r.viscous / loss, 1.0, 1e-4);
    EXPECT_LT(std::fabs(r.imbalance), 1e-4 * r.viscous);
}

INSTANTIATE_TEST_SUITE_P(Ratios, DampedCollision, ::testing::Values(0.1, 0.3));

// Coincident centres: one rule (core/contact_normal.hpp) for the contact
// kernels, Scene::contact_counts and Scene::for_each_contact. Two disks at one
// centre are a contact of overlap r1 + r2 pushed apart along x (it divided by
// zero: NaN forces); a disk centred on a wall line is pushed to the wall's
// left side. Counted, visited and stepped alike.
TEST(Collision, CoincidentCentresAreOneContactEverywhere) {
    Material m;
    m.density = 2650.0, m["kn"] = 1e6, m["friction"] = 0.0;
    SceneSettings set;
    set.dt = 1e-7;
    Scene s(set);
    s.add_material(m);
    DiskDef a;
    a.x = 0.01, a.y = 0.02, a.radius = 1e-3;
    DiskDef b = a;
    b.radius = 1.5e-3;
    DiskDef c;
    c.x = 0.1, c.y = 0.0, c.radius = 1e-3;
    const std::uint32_t ia = s.add_disk(a), ib = s.add_disk(b), ic = s.add_disk(c);
    WallDef w;
    w.a = {0.09, 0.0}, w.b = {0.11, 0.0};   // along +x: its left side is +y
    s.add_wall(w);
    s.step_bound();   // builds the pair list

    const ContactCounts counts = s.contact_counts();
    EXPECT_EQ(counts.disk_disk, 1u);
    EXPECT_EQ(counts.disk_wall, 1u);
    std::size_t visited = 0;
    s.for_each_contact([&](const ContactInfo& ci) {
        ++visited;
        EXPECT_TRUE(std::isfinite(ci.normal.x) && std::isfinite(ci.normal.y));
        if (ci.body_b >= 0) {
            EXPECT_EQ(ci.normal.x, 1.0);
            EXPECT_EQ(ci.normal.y, 0.0);
            EXPECT_DOUBLE_EQ(ci.overlap, a.radius + b.radius);
        } else {
            EXPECT_EQ(ci.normal.x, 0.0);
            EXPECT_EQ(ci.normal.y, -1.0);   // from the disk towards the wall
            EXPECT_DOUBLE_EQ(ci.overlap, c.radius);
        }
    });
    EXPECT_EQ(visited, counts.total());
    EXPECT_EQ(s.contact_count(), visited);

    // One step from rest: v = F dt / m with F = k (r1 + r2) for the pair
    // (series stiffness k = kn / 2), k r for the wall contact.
    s.step(1);
    const double k = series_k(m["kn"], m["kn"]);
    const double fa = k * (a.radius + b.radius), fc = k * c.radius;
    // Round-off only: a few ulps of the products, 1e-12 relative is far above it.
    auto near = [](double got, double want) { EXPECT_NEAR(got, want, 1e-12 * std::fabs(want)); };
    near(body(s, ia).vx, -fa * set.dt / disk_mass(m.density, a.radius));
    near(body(s, ib).vx, fa * set.dt / disk_mass(m.density, b.radius));
    EXPECT_EQ(body(s, ia).vy, 0.0);
    near(body(s, ic).vy, fc * set.dt / disk_mass(m.density, c.radius));
    EXPECT_EQ(body(s, ic).vx, 0.0);
}

}  // namespace
}  // namespace grainlab::testing
