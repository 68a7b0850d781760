// Rolling resistance (SPEC.md, "Rolling resistance"): the elastic-perfectly-
// plastic torque M -= k_r w_rel dt, capped at mu_r R_r F_n, against theory:
//   static: a disk under a torque T below the cap turns by T / k_r and stays;
//   plastic: above the cap it rolls, dissipating mu_r R_r F_n per radian;
//   a rolling disk stops after s = (1/2)(m + I/r^2) v0^2 / (mu_r m g);
//   below the cap the rolling spring is elastic and conserves energy;
//   the automatic step respects the rotational limit 2 / sqrt(k_r / I);
// and the "equivalent rolling friction" of a binary clump ("Equivalent rolling
// friction") against an independent quadrature of the union area.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <string>

#include <gtest/gtest.h>

#include "core/effects.hpp"
#include "core/error.hpp"
#include "core/fill.hpp"
#include "core/random.hpp"
#include "core/rolling_equivalence.hpp"
#include "scenes.hpp"

namespace grainlab::testing {
namespace {

constexpr double kG = 9.81;
constexpr double kR = 0.01;   // radius of the disk on the floor [m]

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Sliding friction 1.0 (a rolling disk never slips here) with rolling friction
// mu_r and the body's rolling stiffness kr (0: the contact uses k_s R_r^2).
Material rolling_material(double mu_r, double kr) {
    Material m;
    m["friction"] = 1.0;
    m["rolling_friction"] = mu_r;
    m["rolling_stiffness"] = kr;
    return m;
}

struct Floor {
    Scene scene;
    std::uint32_t id = 0;   // the disk
    double mass = 0.0, inertia = 0.0;
    double weight = 0.0;    // m g, the static normal force
    double arm = 0.0;       // r - overlap / 2, the shear force's lever arm
};

// One disk of radius kR on the wall y = 0 (x in [-1, 1]) under gravity, its
// centre at the static overlap m g / k_n so that F_n = m g from the first step.
Floor floor_scene(const SceneSettings& settings, const Material& disk, const Material& wall, double vx = 0.0,
                  double omega = 0.0) {
    SceneSettings set = settings;
    set.gravity = {0.0, -kG};
    Floor f{Scene(set)};
    f.scene.add_material(disk);
    f.scene.add_material(wall);
    f.mass = disk_mass(disk.density, kR);
    f.inertia = disk_inertia(disk.density, kR);
    f.weight = f.mass * kG;
    const double overlap = f.weight / series_k(disk["kn"], wall["kn"]);
    f.arm = kR - 0.5 * overlap;
    DiskDef d;
    d.y = kR - overlap, d.radius = kR, d.vx = vx, d.omega = omega, d.material = 0;
    f.id = f.scene.add_disk(d);
    WallDef w;
    w.a = {-1.0, 0.0}, w.b = {1.0, 0.0}, w.material = 1;
    f.scene.add_wall(w);
    return f;
}

double angle_of(const Scene& s, std::uint32_t id) { return s.disks().angle[s.disk_row(id)]; }

// The rolling torque of the single disk-wall contact (on the disk).
double wall_rolling_torque(const Scene& s) {
    EXPECT_EQ(s.wall_pairs().size(), 1u);
    return s.wall_pairs().rolling.at(0);
}

// --- 1. Below the cap: static elastic rotation k_r theta = T --------------------

// The torque T = 0.4 x cap is applied to a disk resting on the floor; local
// damping settles it. At rest the horizontal force balance makes the shear
// force vanish, so the torque balance is T + M_r = 0 with M_r = -k_r theta,
// theta the rotation since T was applied (the wall does not turn). The disk
// rolls without slip while it turns: dx = -arm theta.
void expect_static_rotation(double disk_kr, double wall_kr, double kr_contact, const char* label) {
    const double mu_r = 0.1;
    SceneSettings set;
    set.local_damping = 0.7;
    Floor f = floor_scene(set, rolling_material(mu_r, disk_kr), rolling_material(mu_r, wall_kr));
    f.scene.step(2000);   // already at the static overlap: nothing to settle
    const double theta0 = angle_of(f.scene, f.id), x0 = body(f.scene, f.id).x;
    const double cap = mu_r * kR * f.weight;   // R_r = r against a wall
    const double torque = 0.4 * cap;           // the dynamic overshoot stays below the cap
    f.scene.set_applied_load(f.id, {0.0, 0.0}, torque);
    double peak = 0.0;
    for (int c = 0; c < 400; ++c) {
        f.scene.step(100);
        peak = std::max(peak, std::fabs(wall_rolling_torque(f.scene)));
    }
    const double theta = angle_of(f.scene, f.id) - theta0, dx = body(f.scene, f.id).x - x0;
    const DiskKin& d = body(f.scene, f.id);
    std::printf("%s: k_r %.6g N m/rad, dt %.4g s, theta %.6g rad, dx %.6g m, residual |w| %.3g rad/s, |v| %.3g m/s,"
                " peak |M_r| / cap %.3f\n",
                label, kr_contact, f.scene.dt(), theta, dx, std::fabs(d.w), std::hypot(d.vx, d.vy), peak / cap);
    report("k_r theta / T", kr_contact * theta / torque, 1.0, 1e-2);
    report("rolling state -M_r / T", -wall_rolling_torque(f.scene) / torque, 1.0, 1e-2);
    report("translation -dx / (arm theta)", -dx / (f.arm * theta), 1.0, 1e-2);
    ASSERT_LT(peak, cap);   // elastic throughout
    EXPECT_NEAR(kr_contact * theta / torque, 1.0, 1e-2) << label;
    EXPECT_NEAR(-wall_rolling_torque(f.scene) / torque, 1.0, 1e-2) << label;
    EXPECT_NEAR(-dx / (f.arm * theta), 1.0, 1e-2) << label;   // rolled without slip
}

TEST(Rolling, StaticRotationUnderTorqueBelowCapExplicitStiffness) {
    // The wall has no rolling stiffness of its own: rigid in rolling, the contact takes the disk's.
    expect_static_rotation(10.0, 0.0, 10.0, "explicit k_r 10 on the disk, rigid wall");
}

TEST(Rolling, StaticRotationUnderTorqueBelowCapStiffnessesInSeries) {
    expect_static_rotation(10.0, 30.0, series_k(10.0, 30.0), "explicit k_r 10 (disk) and 30 (wall) in series");
}

TEST(Rolling, StaticRotationUnderTorqueBelowCapDefaultStiffness) {
    // Default k_r = k_s R_r^2: the pair's k_s (in series) and R_r = r against a wall.
    const Material m;
    expect_static_rotation(0.0, 0.0, series_k(m["ks"], m["ks"]) * kR * kR, "default k_r = k_s R_r^2");
}

// --- 2. Above the cap: rolling dissipation mu_r R_r F_n per radian --------------

// T = 2 x cap: the disk rolls (without slip, friction 1) with its rolling
// torque at the cap, where the plastic rolling work per radian of relative
// rotation is the cap itself.
void expect_plastic_rolling(double disk_kr, const char* label) {
    const double mu_r = 0.1;
    SceneSettings set;
    set.track_energy = true;   // no damping of any kind
    Floor f = floor_scene(set, rolling_material(mu_r, disk_kr), rolling_material(mu_r, 0.0));
    const double cap = mu_r * kR * f.weight;
    f.scene.set_applied_load(f.id, {0.0, 0.0}, 2.0 * cap);
    f.scene.step(1000);   // the torque reaches the cap within cap / (k_r w dt) steps
    const double e1 = f.scene.energy().rolling, theta1 = angle_of(f.scene, f.id);
    f.scene.step(5000);
    const double e2 = f.scene.energy().rolling, theta2 = angle_of(f.scene, f.id);
    const EnergyLedger& e = f.scene.energy();
    // (The rolling update of step n reads w(n-1/2), the angle adds w(n+1/2): while
    // the disk spins up, the window's loss and rotation are one step apart, dw dt / dtheta ~ 3e-4.)
    const double per_radian = (e2 - e1) / (theta2 - theta1);
    std::printf("%s: dt %.4g s, rotation over the window %.4g rad, final w %.4g rad/s, x %.4g m\n", label,
                f.scene.dt(), theta2 - theta1, body(f.scene, f.id).w, body(f.scene, f.id).x);
    report("rolling dissipation per radian / (mu_r R_r m g)", per_radian / cap, 1.0, 1e-2);
    // The ledger books the load's work T (w(n-1/2) + w(n+1/2)) dt / 2 at the step
    // it acts, half a step ahead of the kinetic energy 1/2 I w(n-1/2) w(n+1/2):
    // the snapshot's imbalance is T dt (w(n+1/2) - w_ref) / 2 (exact once the load
    // is removed), below one step of the load's work at the final spin.
    const double step_work = 2.0 * cap * f.scene.dt() * std::fabs(body(f.scene, f.id).w);
    report("rolling torque / cap", -wall_rolling_torque(f.scene) / cap, 1.0, 1e-6);
    report("ledger |imbalance| / one step of the load's work", std::fabs(e.imbalance()) / step_work, 0.5, 1.0);
    report("ledger |imbalance| / applied-load work", std::fabs(e.imbalance()) / e.boundary_work, 0.0, 0.0);
    ASSERT_GT(theta2 - theta1, 1.0);   // rolling, not rocking
    EXPECT_NEAR(per_radian / cap, 1.0, 1e-2) << label;
    // At the cap, opposing the rotation; F_n = m g up to a ~1e-9 ripple of the normal spring.
    EXPECT_NEAR(-wall_rolling_torque(f.scene) / cap, 1.0, 1e-6) << label;
    EXPECT_EQ(e.friction, 0.0) << label;   // no slip: the loss is the rolling one alone
    // The ledger closes: the applied torque's work went into kinetic energy and rolling loss.
    EXPECT_LT(std::fabs(e.imbalance()), step_work) << label;
}

TEST(Rolling, PlasticRollingDissipatesCapPerRadianExplicitStiffness) {
    expect_plastic_rolling(10.0, "explicit k_r 10");
}

TEST(Rolling, PlasticRollingDissipatesCapPerRadianDefaultStiffness) {
    expect_plastic_rolling(0.0, "default k_r = k_s R_r^2");
}

// --- 3. Rolling to a stop -------------------------------------------------------

// Rolling without slip at v0, the rolling torque at the cap decelerates the
// disk at a = mu_r m g r^2 / (I + m r^2) = (2/3) mu_r g (solid disk): it stops
// after s = (1/2)(m + I/r^2) v0^2 / (mu_r m g) = 3 v0^2 / (4 mu_r g), having
// dissipated its kinetic energy in rolling.
TEST(Rolling, RollingDiskStopsAtPredictedDistance) {
    const double mu_r = 0.1, v0 = 0.1;
    SceneSettings set;
    set.track_energy = true;   // no damping of any kind
    Floor f = floor_scene(set, rolling_material(mu_r, 0.0), rolling_material(mu_r, 0.0), v0, -v0 / kR);
    const double s_theory = 0.5 * (f.mass + f.inertia / (kR * kR)) * v0 * v0 / (mu_r * f.weight);
    const double ke0 = 0.5 * (f.mass + f.inertia / (kR * kR)) * v0 * v0;
    ASSERT_NEAR(s_theory, 3.0 * v0 * v0 / (4.0 * mu_r * kG), 1e-12);
    const double t_stop = v0 / (2.0 / 3.0 * mu_r * kG);
    const double x0 = body(f.scene, f.id).x;
    double x_max = x0;
    while (f.scene.time() < 1.5 * t_stop) {
        f.scene.step();
        x_max = std::max(x_max, body(f.scene, f.id).x);
    }
    const DiskKin& d = body(f.scene, f.id);
    std::printf("dt %.4g s, %llu steps; at 1.5 t_stop: v %.3g m/s, w %.3g rad/s\n", f.scene.dt(),
                static_cast<unsigned long long>(f.scene.steps()), d.vx, d.w);
    report("stopping distance / (3 v0^2 / (4 mu_r g))", (x_max - x0) / s_theory, 1.0, 2e-2);
    report("rolling dissipation / initial kinetic energy", f.scene.energy().rolling / ke0, 1.0, 2e-2);
    // Stopped: what is left is the elastic rocking of the springs (|w| r << v0).
    EXPECT_LT(std::fabs(d.vx), 1e-3 * v0);
    EXPECT_NEAR((x_max - x0) / s_theory, 1.0, 2e-2);
    EXPECT_NEAR(f.scene.energy().rolling / ke0, 1.0, 2e-2);
    EXPECT_EQ(f.scene.energy().friction, 0.0);   // rolled without slip
}

// --- 4. Elastic rolling spring: energy conservation ---------------------------

// Slow mode of a disk on the floor held by its shear spring ks (lever arm a)
// and rolling spring kr: M = diag(m, I), K = [[ks, ks a], [ks a, ks a^2 + kr]];
// det(K - lambda M) = 0 gives m I l^2 - (m (ks a^2 + kr) + I ks) l + ks kr = 0.
double slow_mode_omega(double m, double inertia, double ks, double kr, double a) {
    const double p = m * (ks * a * a + kr) + inertia * ks, q = ks * kr;
    const double lambda = (p - std::sqrt(p * p - 4.0 * m * inertia * q)) / (2.0 * m * inertia);
    return std::sqrt(lambda);
}

// A disk rolling (without slip) at a small spin w0 on the floor, mu_r so large
// that the cap is never reached: it rocks back and forth on its rolling
// spring. Normal, shear and rolling springs are linear, so the leapfrog
// ledger (kinetic 1/2 m v(n-1/2) v(n+1/2), springs at step n) conserves the
// stored energy to round-off. The scale is the rocking energy, not the
// stored total, which gravity's -m g y (1300x larger here) would dominate.
TEST(Rolling, ElasticRollingSpringConservesEnergy) {
    const double kr = 10.0, mu_r = 10.0, w0 = 1.0;
    SceneSettings set;   // the automatic step: w dt = 0.02 for the rocking mode
    set.track_energy = true;
    const Material disk = rolling_material(mu_r, kr), wall = rolling_material(mu_r, 0.0);
    Floor probe = floor_scene(set, disk, wall);
    Floor f = floor_scene(set, disk, wall, -w0 * probe.arm, w0);
    const double cap = mu_r * kR * f.weight;
    const double e_rock = 0.5 * (f.mass * w0 * w0 * f.arm * f.arm + f.inertia * w0 * w0);
    const double omega = slow_mode_omega(f.mass, f.inertia, series_k(disk["ks"], wall["ks"]), kr, f.arm);
    f.scene.step(1);   // the first tracked step sets the reference
    const double e0 = f.scene.energy().initial_stored;
    double worst = 0.0, peak = 0.0, last_angle = angle_of(f.scene, f.id);
    double first_crossing = -1.0, last_crossing = -1.0;
    int crossings = 0;
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < 100000; ++k) {
        f.scene.step();
        const double angle = angle_of(f.scene, f.id);
        if ((angle < 0.0) != (last_angle < 0.0)) {   // linear interpolation of the zero crossing
            const double t = f.scene.time() - f.scene.dt() * angle / (angle - last_angle);
            if (first_crossing < 0.0) first_crossing = t;
            last_crossing = t;
            ++crossings;
        }
        last_angle = angle;
        peak = std::max(peak, std::fabs(wall_rolling_torque(f.scene)));
        if (k % 100 == 0) worst = std::max(worst, std::fabs(f.scene.energy().stored() - e0) / e_rock);
    }
    const double runtime = seconds_since(t0);
    const double drift = (f.scene.energy().stored() - e0) / e_rock;
    const double period = 2.0 * (last_crossing - first_crossing) / (crossings - 1);
    std::printf("dt %.4g s (automatic; rocking w dt %.3g), 1e5 steps in %.2f s, %d half periods, peak |M_r| / cap "
                "%.3g, rocking energy %.4g J, stored %.4g J\n",
                f.scene.dt(), omega * f.scene.dt(), runtime, crossings - 1, peak / cap, e_rock, e0);
    report("energy drift after 1e5 steps / rocking energy", drift, 0.0, 1e-4);
    report("largest energy excursion / rocking energy", worst, 0.0, 1e-4);
    report("rocking period / 2 pi / omega_slow", period * omega / (2.0 * kPi), 1.0, 1e-3);
    ASSERT_GT(crossings, 100);   // it rocks
    ASSERT_LT(peak, 0.1 * cap);  // elastic: the cap is far
    EXPECT_LT(std::fabs(drift), 1e-4);
    EXPECT_LT(worst, 1e-4);
    EXPECT_EQ(f.scene.energy().rolling, 0.0);
    EXPECT_EQ(f.scene.energy().friction, 0.0);
    // The period tests k_r in the dynamics; leapfrog shifts it by (w dt)^2 / 24 ~ 2e-5.
    EXPECT_NEAR(period * omega / (2.0 * kPi), 1.0, 1e-3);
}

// --- 5. Stability with the paper's RL set -------------------------------------

// The paper's RL material: k_r = 500 N m per body, a contact stiffness in
// rolling of 250 N m between two grains, k_r / I ~ 2e11 s^-2 for r = 0.75 mm,
// stiffer than the normal springs (k_n / m ~ 5e10 s^-2): the rolling rows set the step.
Material rl_material() {
    Material m;
    m.density = 2650.0, m["kn"] = 5e8, m["ks"] = 2.5e8, m["friction"] = 0.5;
    m["rolling_friction"] = 0.14, m["rolling_stiffness"] = 500.0;
    return m;
}

// A held disk (x and y) touching a frictionless wall: its only mode is the
// rotation on the rolling spring, omega^2 = k_r,contact / I, exactly, and the
// leapfrog scheme is stable for dt < 2 / omega.
Scene held_disk_on_wall(const SceneSettings& set, double r) {
    Material m = rl_material();
    m["friction"] = 0.0;
    Scene s(set);
    s.add_material(m);
    DiskDef d;
    d.y = r - 1e-6, d.radius = r, d.omega = 1e-3, d.fixity = kFixX | kFixY;
    s.add_disk(d);
    WallDef w;
    w.a = {-1.0, 0.0}, w.b = {1.0, 0.0};
    s.add_wall(w);
    return s;
}

double largest_spin(Scene s) {
    double worst = 0.0;
    for (int k = 0; k < 400; ++k) {
        s.step();
        worst = std::max(worst, std::fabs(s.disks().kin[0].w) / 1e-3);
    }
    return worst;
}

TEST(Rolling, AutomaticStepBelowRotationalLimitOfRollingSpring) {
    const Material m = rl_material();
    const double r = 0.75e-3;
    const double kr = series_k(m["rolling_stiffness"], m["rolling_stiffness"]);   // disk and wall, 500 each
    const double limit = 2.0 / std::sqrt(kr / disk_inertia(m.density, r));
    SceneSettings automatic;
    automatic.dt_safety = 1.0;   // the automatic step is the bound itself
    Scene s = held_disk_on_wall(automatic, r);
    const double bound = s.step_bound().critical_dt;
    std::printf("held disk r %.3g m: critical_dt %.6g s, 2 / sqrt(k_r / I) %.6g s\n", r, bound, limit);
    report("critical_dt / (2 / sqrt(k_r / I))", bound / limit, 1.0, 0.0);
    EXPECT_LE(bound, limit * (1.0 + 1e-12));   // 1e-12: round-off of the row sums
    EXPECT_GE(bound, 0.5 * limit);
    // The limit is the true one: bounded just below it, divergent just above
    // (growth 1.49 per step at w dt = 2.04; 1e3 x the spin stays far below the cap).
    SceneSettings below, above;
    below.dt = 0.98 * limit, above.dt = 1.02 * limit;
    const double spin_below = largest_spin(held_disk_on_wall(below, r));
    const double spin_above = largest_spin(held_disk_on_wall(above, r));
    // (At safety 1, w dt = 2 exactly: a double eigenvalue -1, linear growth. The default safety is 0.8.)
    const double spin_auto = largest_spin(held_disk_on_wall(SceneSettings{}, r));
    report("largest spin / initial at 0.98 x limit", spin_below, 5.03, 10.0);
    report("largest spin / initial at 1.02 x limit", spin_above, 1e3, 0.0);
    report("largest spin / initial at the automatic step (safety 0.8)", spin_auto, 1.67, 10.0);
    EXPECT_LT(spin_below, 10.0);
    EXPECT_GT(spin_above, 1e3);
    EXPECT_LT(spin_auto, 10.0);
}

TEST(Rolling, DensePackingWithPaperRollingStiffnessStaysBounded) {
    const auto t0 = std::chrono::steady_clock::now();
    const Material m = rl_material();
    const std::size_t count = 64;
    const double rmin = 0.75e-3, rmax = 1.0e-3;
    const double mean_area = kPi * (rmin * rmin + rmin * rmax + rmax * rmax) / 3.0;
    const double fill_fraction = 0.45, final_fraction = 0.84;
    const double side = std::sqrt(double(count) * mean_area / final_fraction);
    const double growth = std::sqrt(final_fraction / fill_fraction);
    // Build: random placement of the disks shrunk by `growth`, then radius
    // expansion to 0.75 - 1.0 mm in 40 increments relaxed by local damping.
    SceneSettings set;
    set.local_damping = 0.7;
    Scene s(set);
    s.add_material(m);   // grains and walls alike (k_r 500 each: 250 per contact)
    for (const WallDef& w : box_walls({0.0, 0.0, side, side}, rmax, 0)) s.add_wall(w);
    FillDef fill;
    fill.xmax = fill.ymax = side;
    // Seed 5's packing, as built under the summation order of the 16-part
    // step, flutters (the kinetic energy grows ~100x over 0.5 s, drawn from the
    // elastic energy with the ledger closed, at the same rate at a half and a
    // quarter of the step: physics of that packing, not the integrator), and
    // so does seed 6's in the baseline x86-64 build (x60): the jammed packing's
    // elastic energy, ~e0, is far above the kicks' ke0, and an undamped
    // rearrangement may release it. So the test bounds the stored energy (an
    // unstable mode makes energy) and only reports the kinetic energy.
    fill.count = count, fill.rmin = rmin / growth, fill.rmax = rmax / growth, fill.seed = 6;
    fill_disks(s, fill);
    const int increments = 40;
    for (int k = 0; k < increments; ++k) {
        s.scale_radii(std::pow(growth, 1.0 / increments));
        s.step(2000);
    }
    s.step(20000);
    double r_lo = INFINITY, r_hi = 0.0;
    for (const DiskKin& d : s.disks().kin) r_lo = std::min(r_lo, d.r), r_hi = std::max(r_hi, d.r);
    // The test: no damping but friction and rolling plasticity, random velocities.
    s.set_local_damping(0.0);
    s.set_track_energy(true);
    Random rng(9);
    for (std::size_t k = 0; k < count; ++k) {
        const std::uint32_t id = s.disks().id[k];
        s.set_velocity(id, {0.01 * rng.uniform(-1.0, 1.0), 0.01 * rng.uniform(-1.0, 1.0)});
        s.set_omega(id, 20.0 * rng.uniform(-1.0, 1.0));
    }
    s.step(1);
    const double e0 = s.energy().initial_stored, ke0 = s.energy().kinetic;
    const std::size_t contacts0 = s.contact_count();
    const double build_time = seconds_since(t0);
    const auto t1 = std::chrono::steady_clock::now();
    double ke_max = 0.0, e_max = 0.0, ke_late = 0.0;
    bool finite = true, inside = true;
    const int chunks = 1000, per_chunk = 1000;   // 1e6 steps
    for (int c = 0; c < chunks; ++c) {
        s.step(per_chunk);
        const EnergyLedger& e = s.energy();
        ke_max = std::max(ke_max, e.kinetic);
        e_max = std::max(e_max, e.stored());
        if (c >= chunks - 100) ke_late = std::max(ke_late, e.kinetic);
        for (const DiskKin& d : s.disks().kin) {
            finite = finite && std::isfinite(d.x) && std::isfinite(d.y) && std::isfinite(d.w);
            inside = inside && d.x > 0.0 && d.x < side && d.y > 0.0 && d.y < side;
        }
        if (!finite || !inside) break;
    }
    const double run_time = seconds_since(t1);
    const StepBound bound = s.step_bound();
    const double kr = series_k(m["rolling_stiffness"], m["rolling_stiffness"]);
    const double single = 2.0 / std::sqrt(kr / disk_inertia(m.density, r_lo));
    std::printf("%zu disks, radii %.4g - %.4g m, box %.4g m; %zu contacts before, %zu after; build %.2f s, "
                "1e6 steps %.2f s\n",
                count, r_lo, r_hi, side, contacts0, s.contact_count(), build_time, run_time);
    std::printf("automatic dt %.4g s (critical %.4g s; one rolling contact on the smallest disk: 2/sqrt(k_r/I) "
                "%.4g s); %llu steps\n",
                s.dt(), bound.critical_dt, single, static_cast<unsigned long long>(s.steps()));
    std::printf("stored energy %.4g J, initial kinetic %.4g J; dissipated: friction %.4g J, rolling %.4g J\n", e0,
                ke0, s.energy().friction, s.energy().rolling);
    report("largest stored energy / initial", e_max / e0, 1.0, 1e-3);
    report("largest kinetic energy / initial kinetic", ke_max / ke0, 0.5, 1.0);
    report("largest kinetic energy over the last 1e5 steps / initial kinetic", ke_late / ke0, 0.5, 1.0);
    ASSERT_GT(contacts0, 3 * count / 2);   // jammed: ~4 contacts per disk
    EXPECT_TRUE(finite);
    EXPECT_TRUE(inside);
    EXPECT_LT(s.dt(), single);   // the rolling rows do limit the step
    // Stored energy only leaves (slip, plastic rolling); an unstable mode grows from round-off without bound.
    EXPECT_LT(e_max, (1.0 + 1e-3) * e0);
    EXPECT_GT(s.energy().rolling, 0.0);
}

// --- 6. Equivalent rolling friction of a binary clump --------------------------

// Adaptive Simpson quadrature.
template <typename F>
double simpson(const F& f, double a, double b, double fa, double fm, double fb, double whole, double tol, int depth) {
    const double m = 0.5 * (a + b), lm = 0.5 * (a + m), rm = 0.5 * (m + b);
    const double flm = f(lm), frm = f(rm);
    const double left = (m - a) / 6.0 * (fa + 4.0 * flm + fm), right = (b - m) / 6.0 * (fm + 4.0 * frm + fb);
    if (depth <= 0 || std::fabs(left + right - whole) <= 15.0 * tol) return left + right + (left + right - whole) / 15.0;
    return simpson(f, a, m, fa, flm, fm, left, 0.5 * tol, depth - 1) +
           simpson(f, m, b, fm, frm, fb, right, 0.5 * tol, depth - 1);
}

template <typename F>
double integrate(const F& f, double a, double b, double tol) {
    const double fa = f(a), fm = f(0.5 * (a + b)), fb = f(b);
    return simpson(f, a, b, fa, fm, fb, (b - a) / 6.0 * (fa + 4.0 * fm + fb), tol, 60);
}

// Area of the union of two unit disks centred at (-delta/2, 0) and (delta/2, 0),
// from its definition: at abscissa x the union's section is the longer of the
// two disks' chords (both are centred on y = 0), 2 max(h1, h2), h = sqrt(1 - (x - c)^2).
double union_area(double delta) {
    const auto section = [delta](double x) {
        double h = 0.0;
        for (double c : {-0.5 * delta, 0.5 * delta}) {
            const double u = 1.0 - (x - c) * (x - c);
            if (u > 0.0) h = std::max(h, std::sqrt(u));
        }
        return 2.0 * h;
    };
    const double end = 1.0 + 0.5 * delta;   // split at the kink x = 0
    return integrate(section, -end, 0.0, 1e-12) + integrate(section, 0.0, end, 1e-12);
}

TEST(Rolling, EquivalentRollingFrictionAgainstQuadratureOfUnionArea) {
    // The quadrature itself, where the union is known: one disk, two tangent disks.
    report("quadrature: union area at delta 0 / pi", union_area(0.0) / kPi, 1.0, 1e-9);
    report("quadrature: union area at delta 2 / 2 pi", union_area(2.0) / (2.0 * kPi), 1.0, 1e-9);
    ASSERT_NEAR(union_area(0.0), kPi, 1e-9);
    ASSERT_NEAR(union_area(2.0), 2.0 * kPi, 1e-9);
    // Equal area, pi R2^2 = A R1^2; equal rolling work, delta R1 = 2 pi mu_r R2.
    for (double delta : {0.2, 0.49, 0.79, 1.10, 1.45, 1.76, 1.99}) {
        const double ratio = std::sqrt(kPi / union_area(delta));
        const double mu_r = delta * ratio / (2.0 * kPi);
        const RollingEquivalence got = equivalent_rolling_friction(delta);
        std::printf("delta %.2f: mu_r %.6f (quadrature %.6f), R1/R2 %.8f (quadrature %.8f)\n", delta, got.mu_r, mu_r,
                    got.r1_over_r2, ratio);
        EXPECT_NEAR(got.mu_r, mu_r, 1e-4) << delta;
        // The quadrature is good to 1e-9 in area (checked above): 1e-6 leaves a margin of 1e3.
        EXPECT_NEAR(got.r1_over_r2, ratio, 1e-6) << delta;
    }
    // SPEC.md's table: exact-area values (rounded to 3 decimals) and the paper's printed ones.
    const double deltas[] = {0.49, 0.79, 1.10, 1.45, 1.76};
    const double exact[] = {0.068, 0.103, 0.136, 0.170, 0.201};
    const double paper[] = {0.07, 0.11, 0.14, 0.18, 0.20};
    double worst_exact = 0.0, worst_paper = 0.0;
    for (int k = 0; k < 5; ++k) {
        const double mu_r = equivalent_rolling_friction(deltas[k]).mu_r;
        worst_exact = std::max(worst_exact, std::fabs(mu_r - exact[k]));
        worst_paper = std::max(worst_paper, std::fabs(mu_r - paper[k]));
        EXPECT_NEAR(mu_r, exact[k], 6e-4) << deltas[k];   // rounding: 5e-4
        EXPECT_NEAR(mu_r, paper[k], 0.011) << deltas[k];   // the paper's values differ by up to 0.01
    }
    report("largest |mu_r - SPEC exact-area value|", worst_exact, 0.0, 6e-4);
    report("largest |mu_r - paper's printed value|", worst_paper, 0.0, 0.011);
    for (double bad : {-0.01, 2.01, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
        try {
            equivalent_rolling_friction(bad);
            ADD_FAILURE() << "no error for delta " << bad;
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find("delta"), std::string::npos) << e.what();
        }
    }
}

// --- 7. Rolling costs nothing unless used ---------------------------------------

TEST(Rolling, EffectMaskHasRollingOnlyWhenSomeMaterialHasRollingFriction) {
    Scene s;
    Material plain, stiff_only;
    stiff_only["rolling_stiffness"] = 500.0;   // a stiffness without friction does not switch rolling on
    s.add_material(plain);
    s.add_material(stiff_only);
    DiskDef a, b;
    a.radius = b.radius = 1e-3, b.x = 2e-3 - 1e-6, b.material = 1;
    s.add_disk(a);
    s.add_disk(b);
    s.step(1);
    EXPECT_FALSE(has(s.effects(), kRolling)) << "mu_r = 0 everywhere";
    EXPECT_TRUE(has(s.effects(), kFriction));
    Material rough = plain;
    rough["rolling_friction"] = 0.1;
    s.add_material(rough);   // used by no body yet: the mask follows the materials
    EXPECT_TRUE(has(s.effects(), kRolling)) << "one material with mu_r > 0";
    s.set_material(2, plain);
    EXPECT_FALSE(has(s.effects(), kRolling)) << "mu_r back to 0";
    s.set_material(0, rough);
    EXPECT_TRUE(has(s.effects(), kRolling)) << "a used material with mu_r > 0";
    std::printf("effect masks: without rolling friction 0x%x, with 0x%x\n", s.effects() & ~unsigned(kRolling),
                s.effects());
}

// --- 8. The rolling torque is persistent contact state --------------------------

// A compressed packing of RL grains with mu_r so large that the rolling
// springs stay elastic (a torque lost at a rebuild would not come back), plus
// a far-away disk moving at a held 1 m/s that forces a rebuild every
// skin / 2 of travel. dt is fixed: the automatic one depends on the candidate list.
Scene rolling_packing(double skin, double dt) {
    SceneSettings set;
    set.dt = dt, set.skin = skin;
    Material m = rl_material();
    m["rolling_friction"] = 5.0;
    LatticeDef def;
    def.nx = def.ny = 8;
    def.overlap = 0.03;
    def.jitter = 0.02;
    def.speed = 0.05;
    def.spin = 20.0;
    auto disks = lattice_disks(def);
    const auto walls = box_walls(shrunk(outline(disks), 0.01 * def.spacing), def.spacing, 0);
    DiskDef runner;
    runner.x = -0.05, runner.y = 0.0, runner.radius = 1e-3, runner.vx = 1.0, runner.fixity = kFixX | kFixY;
    disks.push_back(runner);
    return build_scene(set, {m}, disks, walls);
}

// Rolling torque on the body with the smaller id (disk pairs) or on the disk
// (wall pairs), per contact key: the engine's first body of a pair is its
// smaller row, which differs between the runs.
std::map<ContactKey, double> rolling_torques(const Scene& s) {
    std::map<ContactKey, double> out;
    const auto& ids = s.disks().id;
    for (std::size_t k = 0; k < s.disk_pairs().size(); ++k) {
        const DiskPair& p = s.disk_pairs().pairs[k];
        const std::uint32_t a = ids[p.i], b = ids[p.j];
        const double m = s.disk_pairs().rolling[k];
        if (m != 0.0) out[{std::min(a, b), std::max(a, b)}] = a < b ? m : -m;
    }
    for (std::size_t k = 0; k < s.wall_pairs().size(); ++k) {
        const WallPair& p = s.wall_pairs().pairs[k];
        const double m = s.wall_pairs().rolling[k];
        if (m != 0.0) out[{ids[p.disk], -1 - std::int64_t(s.walls()[p.wall].id)}] = m;
    }
    return out;
}

TEST(Rolling, RollingTorqueSurvivesPairListRebuilds) {
    Scene probe = rolling_packing(0.5e-3, 0.0);
    const double dt = 0.5 * probe.step_bound().critical_dt;
    Scene small = rolling_packing(1e-5, dt), large = rolling_packing(0.5e-3, dt);
    for (int k = 0; k < 10; ++k) {
        small.step(400);
        large.step(400);
        if (k == 4) small.remove_disk(17), large.remove_disk(17);   // a removal rewrites rows too
    }
    ASSERT_GT(small.stage_times().rebuilds, 100u);
    ASSERT_GT(small.stage_times().rebuilds, 10 * large.stage_times().rebuilds);
    const auto ms = rolling_torques(small), ml = rolling_torques(large);
    double m_max = 0.0, dm = 0.0, dx = 0.0;
    std::size_t elastic = 0;
    const Material m = rl_material();
    for (const auto& [key, torque] : ml) m_max = std::max(m_max, std::fabs(torque));
    for (const ContactInfo& c : large.contacts()) {
        const auto it = ml.find(key_of(c));
        const double ra = body(large, c.body_a).r;
        const double rr = c.body_b >= 0 ? ra * body(large, std::uint32_t(c.body_b)).r /
                                                  (ra + body(large, std::uint32_t(c.body_b)).r)
                                        : ra;
        if (it != ml.end() && std::fabs(it->second) < 0.5 * 5.0 * rr * c.fn) ++elastic;   // mu_r 5
    }
    for (const auto& [key, torque] : ms) {
        const auto it = ml.find(key);
        dm = std::max(dm, std::fabs(torque - (it == ml.end() ? 0.0 : it->second)));
    }
    for (const auto& [key, torque] : ml)
        if (ms.find(key) == ms.end()) dm = std::max(dm, std::fabs(torque));
    for (std::size_t k = 0; k < small.disks().size(); ++k) {
        const DiskKin &a = small.disks().kin[k], &b = body(large, small.disks().id[k]);
        dx = std::max(dx, std::hypot(a.x - b.x, a.y - b.y) / a.r);
    }
    std::printf("dt %.4g s, %llu steps; rebuilds %llu (skin 1e-5 m) vs %llu (skin 5e-4 m); %zu rolling contacts, "
                "%zu well below the cap; largest |M_r| %.4g N m (k_r %.0g)\n",
                dt, static_cast<unsigned long long>(small.steps()),
                static_cast<unsigned long long>(small.stage_times().rebuilds),
                static_cast<unsigned long long>(large.stage_times().rebuilds), ml.size(), elastic, m_max,
                m["rolling_stiffness"]);
    report("max rolling torque difference / max rolling torque", dm / m_max, 0.0, 1e-9);
    report("max position difference / r", dx, 0.0, 1e-9);
    ASSERT_GT(elastic, ml.size() / 2);   // elastic state: a lost torque would show
    EXPECT_EQ(ms.size(), ml.size());
    EXPECT_LT(dm / m_max, 1e-9);
    EXPECT_LT(dx, 1e-9);
}

}  // namespace
}  // namespace grainlab::testing
