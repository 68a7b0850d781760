// The Hertz-Mindlin model (core/model_hertz_mindlin.cpp) against theory:
// Hertz's collision duration and static overlap, restitution 1 undamped and,
// damped, that of an independent integration of the model's own equation, the
// energy ledger closed undamped, the time step following the stiffness at the
// overlap, Mindlin's tangential stiffness and the Coulomb and rolling caps.
// Hertz: fe = K delta^(3/2), K = (4/3) E* sqrt(R*), k_n = 2 E* sqrt(R* delta);
// 1/E* = sum (1 - nu^2)/E; Mindlin: k_t = 8 G* sqrt(R* delta), 1/G* = sum (2 - nu)/G.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "core/measure.hpp"
#include "scenes.hpp"

namespace grainlab::testing {
namespace {

Material hertz(double density, double young, double poisson, double friction = 0.0, double z = 0.0) {
    Material m;
    m.model = "hertz_mindlin";
    m.density = density;
    m["young"] = young, m["poisson"] = poisson, m["friction"] = friction, m["damping_ratio"] = z;
    return m;
}

double e_star(const Material& a, const Material& b) {
    return 1.0 / ((1 - a["poisson"] * a["poisson"]) / a["young"] + (1 - b["poisson"] * b["poisson"]) / b["young"]);
}

double g_star(const Material& a, const Material& b) {
    auto g = [](const Material& m) { return m["young"] / (2.0 * (1.0 + m["poisson"])); };
    return 1.0 / ((2 - a["poisson"]) / g(a) + (2 - b["poisson"]) / g(b));
}

// The model's collision, m x'' = -K x^(3/2) - 2 z sqrt(m k_n(x)) x' from x = 0,
// x' = v0 until x returns to 0, by RK4 with 2e5 steps per collision (error
// ~(h/t_c)^4, far below the tolerances): the restitution and the duration.
struct Reference {
    double restitution, duration;
};

Reference integrate(double m, double es, double rs, double z, double v0, double t_guess) {
    const double K = 4.0 / 3.0 * es * std::sqrt(rs);
    auto accel = [&](double x, double v) {
        const double xp = std::max(x, 0.0);
        const double kn = 2.0 * es * std::sqrt(rs * xp);
        return (-K * xp * std::sqrt(xp) - 2.0 * z * std::sqrt(m * kn) * v) / m;
    };
    const double h = t_guess / 2e5;
    double x = 0.0, v = v0, t = 0.0;
    for (int k = 0; k < 1000000; ++k) {
        const double k1x = v, k1v = accel(x, v);
        const double k2x = v + 0.5 * h * k1v, k2v = accel(x + 0.5 * h * k1x, v + 0.5 * h * k1v);
        const double k3x = v + 0.5 * h * k2v, k3v = accel(x + 0.5 * h * k2x, v + 0.5 * h * k2v);
        const double k4x = v + h * k3v, k4v = accel(x + h * k3x, v + h * k3v);
        const double xn = x + h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
        const double vn = v + h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
        if (k > 0 && xn <= 0.0) {
            const double f = x / (x - xn);   // the crossing, linearly
            return {-(v + f * (vn - v)) / v0, t + f * h};
        }
        x = xn, v = vn, t += h;
    }
    ADD_FAILURE() << "the reference collision did not end";
    return {0.0, 0.0};
}

struct Collision : BinaryCollision {
    double kinetic_before = 0.0;
    double hertz_duration = 0.0;   // undamped closed form
    Reference reference;
};

Collision collide(double z) {
    const Material m1 = hertz(2650.0, 7e10, 0.25, 0.0, z), m2 = hertz(1500.0, 3e10, 0.3, 0.0, z);
    const double r1 = 1.0e-3, r2 = 1.5e-3, v0 = 1.0, gap = 1e-6;
    const double mass1 = disk_mass(m1.density, r1), mass2 = disk_mass(m2.density, r2);
    const double ms = mass1 * mass2 / (mass1 + mass2), rs = r1 * r2 / (r1 + r2), es = e_star(m1, m2);
    // Johnson (1985) §11.4: delta_max from (1/2) m v^2 = (8/15) E* sqrt(R*) delta^(5/2), and
    // t_c = 2 delta_max / v0 int_0^1 (1 - x^(5/2))^(-1/2) dx = 2 delta_max / v0 (2/5) B(2/5, 1/2).
    const double delta_max = std::pow(15.0 * ms * v0 * v0 / (16.0 * es * std::sqrt(rs)), 0.4);
    const double integral = 0.4 * std::tgamma(0.4) * std::sqrt(kPi) / std::tgamma(0.9);
    Collision out;
    out.hertz_duration = 2.0 * integral * delta_max / v0;
    out.reference = integrate(ms, es, rs, z, v0, out.hertz_duration);

    SceneSettings set;
    set.dt = out.hertz_duration / 2000.0;
    set.track_energy = true;
    static_cast<BinaryCollision&>(out) = binary_collision(m1, m2, r1, r2, v0, gap, set);
    out.kinetic_before = 0.5 * ms * v0 * v0;
    return out;
}

TEST(HertzMindlin, UndampedCollisionDurationRestitutionEnergy) {
    const Collision c = collide(0.0);
    report("duration / Hertz t_c", c.duration / c.hertz_duration, 1.0, 1e-4);
    report("reference duration / Hertz t_c", c.reference.duration / c.hertz_duration, 1.0, 1e-6);
    report("restitution", c.restitution, 1.0, 1e-6);
    report("|energy imbalance| / KE_rel", std::fabs(c.imbalance) / c.kinetic_before, 0.0, 1e-6);
    // The integration of the model's equation reproduces the closed form (checks both).
    EXPECT_NEAR(c.reference.duration / c.hertz_duration, 1.0, 1e-6);
    EXPECT_NEAR(c.reference.restitution, 1.0, 1e-9);
    // 2000 steps per contact: the leapfrog's phase error is O((w dt)^2) ~ 2.5e-6
    // (w dt ~ pi / 2000); the entry and exit, interpolated linearly within a
    // step where the force starts like delta^(3/2), add O((dt / t_c)^2) more.
    // Measured 1.3e-7; 1e-4 keeps the margin and still fails a 1% wrong E*.
    EXPECT_NEAR(c.duration / c.hertz_duration, 1.0, 1e-4);
    // Undamped: e = 1. The discrete energy is conserved to O((w dt)^2) ~ 2.5e-6
    // over the contact (not exactly: the spring is not linear); measured 4e-9 of
    // e and 8e-9 of the energy, which tells that the ledger's elastic energy
    // (2/5) fe delta is the spring's.
    EXPECT_NEAR(c.restitution, 1.0, 1e-6);
    EXPECT_LT(std::fabs(c.imbalance), 1e-6 * c.kinetic_before);
}

class HertzDamped : public ::testing::TestWithParam<double> {};

TEST_P(HertzDamped, RestitutionFollowsTheModelsEquation) {
    const double z = GetParam();
    const Collision c = collide(z);
    std::printf("z = %g\n", z);
    std::printf("reference restitution %.6f, duration %.6g s\n", c.reference.restitution, c.reference.duration);
    report("restitution / reference", c.restitution / c.reference.restitution, 1.0, 2e-3);
    report("duration / reference", c.duration / c.reference.duration, 1.0, 2e-3);
    EXPECT_LT(c.reference.restitution, 1.0 - z);   // it does damp (e = 0.707 at z = 0.1, 0.335 at 0.3)
    // The dashpot reads the half-step velocity: a lag of dt/2, O(z w dt) ~ 5e-4 at
    // 2000 steps per contact (measured 3e-5 at z = 0.1, 3e-4 at 0.3); 2e-3 leaves
    // room and still tells z from 1.01 z (e changes by ~3.5e-3 relative at z = 0.1).
    EXPECT_NEAR(c.restitution / c.reference.restitution, 1.0, 2e-3);
    EXPECT_NEAR(c.duration / c.reference.duration, 1.0, 2e-3);
    // The ledger books the dashpot's loss, (1 - e^2) of the collision energy.
    const double loss = (1 - c.restitution * c.restitution) * c.kinetic_before;
    // The trapezoid rule's O((w dt)^2) (measured 4e-7).
    report("dashpot loss / ((1 - e^2) KE_rel)", c.viscous / loss, 1.0, 1e-5);
    EXPECT_NEAR(c.viscous / loss, 1.0, 1e-5);
    EXPECT_LT(std::fabs(c.imbalance), 1e-5 * c.viscous);
}

INSTANTIATE_TEST_SUITE_P(Ratios, HertzDamped, ::testing::Values(0.1, 0.3));

// A disk pressed between two walls at overlap delta on each: the small
// oscillation's omega^2 = 2 k_n(delta) / m. The bound must follow the stiffness
// at the overlap (k_n ~ delta^(1/2): 16x the overlap halves the step), and be
// sharp: the scheme is bounded just below it and diverges just above.
Scene pressed(double delta, const SceneSettings& set) {
    return disk_between_walls(hertz(2650.0, 7e10, 0.25), 1e-3, delta, set);
}

double pressed_limit(double delta) {
    const Material m = hertz(2650.0, 7e10, 0.25);
    const double r = 1e-3, kn = 2.0 * e_star(m, m) * std::sqrt(r * delta);
    return 2.0 / std::sqrt(2.0 * kn / disk_mass(m.density, r));
}

TEST(HertzMindlin, TimeStepFollowsTheStiffnessAtTheOverlap) {
    const double delta = 1e-6;
    SceneSettings set;
    set.skin = 1e-3 * delta;   // the bound takes k_n at delta + skin: (1 + 1e-3)^(1/4) above k_n(delta)
    Scene a = pressed(delta, set), b = pressed(16.0 * delta, set);
    const double dt_a = a.step_bound().critical_dt, dt_b = b.step_bound().critical_dt;
    report("critical_dt / (2 / omega)", dt_a / pressed_limit(delta), 1.0, 1e-3);
    report("critical_dt(16 delta) / critical_dt(delta)", dt_b / dt_a, 0.5, 1e-3);
    // Gershgorin is exact here (one row per wall, no coupling); the skin's margin
    // lowers it by 2.5e-4.
    EXPECT_LE(dt_a, pressed_limit(delta) * (1 + 1e-12));
    EXPECT_GE(dt_a, pressed_limit(delta) * (1 - 1e-3));
    EXPECT_NEAR(dt_b / dt_a, 0.5, 1e-3);
    SceneSettings below = set, above = set;
    below.dt = 0.98 * pressed_limit(delta);
    above.dt = 1.02 * pressed_limit(delta);
    const double bounded = largest_excursion(pressed(delta, below), 400);
    const double diverged = largest_excursion(pressed(delta, above), 30);   // x1.49 per step, still linear
    report("excursion at 0.98 x limit (400 steps)", bounded, 0.0, 10.0);
    report("excursion at 1.02 x limit (30 steps)", diverged, 0.0, 1e3);
    EXPECT_LT(bounded, 10.0);     // the mode's amplitude is 1/sqrt(1 - (w dt / 2)^2) ~ 5
    EXPECT_GT(diverged, 1e3);
}

// A disk on a floor under gravity: Hertz's static overlap (m g / K)^(2/3);
// then one step at speed v along the floor loads the shear spring by
// k_t v dt with Mindlin's k_t = 8 G* sqrt(R* delta); sliding, |fs| = mu fn;
// spinning, the rolling torque is mu_r R fn (the paper's law on top).
struct Floor {
    Scene scene;
    double mass, delta_theory, kt_theory;
};

Floor floor_disk(double mu, double rolling_friction) {
    Material m = hertz(2650.0, 7e10, 0.25, mu);
    m["rolling_friction"] = rolling_friction;
    const double r = 1e-3, g = 9.81, mass = disk_mass(m.density, r);
    SceneSettings set;
    set.gravity = {0.0, -g};
    set.local_damping = 0.7;
    Floor f{Scene(set), mass, 0.0, 0.0};
    f.scene.add_material(m);
    const double K = 4.0 / 3.0 * e_star(m, m) * std::sqrt(r);
    f.delta_theory = std::pow(mass * g / K, 2.0 / 3.0);
    f.kt_theory = 8.0 * g_star(m, m) * std::sqrt(r * f.delta_theory);
    DiskDef d;
    d.y = r - f.delta_theory, d.radius = r;
    f.scene.add_disk(d);
    WallDef w;
    w.a = {-1, 0}, w.b = {1, 0};
    f.scene.add_wall(w);
    f.scene.step(3000);   // settles (local damping) at the automatic step
    return f;
}

TEST(HertzMindlin, StaticOverlapMindlinStiffnessAndCaps) {
    Floor f = floor_disk(0.4, 0.0);
    const double delta = 1e-3 - f.scene.disks().kin[0].y;
    report("static overlap / (m g / K)^(2/3)", delta / f.delta_theory, 1.0, 1e-6);
    // Settled: the residual motion is below 1e-6 of the overlap.
    EXPECT_NEAR(delta / f.delta_theory, 1.0, 1e-6);
    const double v = 1e-6, dt = f.scene.dt();   // small: the shear spring sticks
    f.scene.set_velocity(0, {v, 0.0});
    f.scene.set_omega(0, 0.0);
    f.scene.step(1);
    const ContactInfo c = f.scene.contacts().at(0);
    // n points down, t = perp(n) = +x: moving to +x loads the spring to -k_t v dt.
    report("shear force / (-k_t v dt)", c.fs / (-f.kt_theory * v * dt), 1.0, 1e-6);
    EXPECT_NEAR(c.fs / (-f.kt_theory * v * dt), 1.0, 1e-6);   // k_t at the settled overlap, ~1e-10 off
    EXPECT_NEAR(c.ks / f.kt_theory, 1.0, 1e-6);
    EXPECT_FALSE(c.sliding);
    f.scene.set_velocity(0, {0.5, 0.0});
    f.scene.step(20);
    const ContactInfo s = f.scene.contacts().at(0);
    EXPECT_TRUE(s.sliding);
    EXPECT_NEAR(-s.fs / (0.4 * s.fn), 1.0, 1e-12);   // both of one contact stage: round-off

    Floor spin = floor_disk(0.4, 0.1);
    spin.scene.set_omega(0, 20.0);
    spin.scene.step(50);
    const ContactInfo r = spin.scene.contacts().at(0);
    report("rolling torque / (-mu_r R fn)", r.rolling / (-0.1 * 1e-3 * r.fn), 1.0, 1e-12);
    EXPECT_NEAR(r.rolling / (-0.1 * 1e-3 * r.fn), 1.0, 1e-12);
}

}  // namespace
}  // namespace grainlab::testing
