// Hard cases stay numerically stable (SPEC.md, "Hard cases stay numerically
// stable"). Each case asserts
//   - bounded energy: the kinetic and the stored energy never exceed a bound
//     derived from the initial state (and the work the walls supply),
//   - no non-finite state and no body leaving its box,
//   - the number the case is about, against mechanics worked out here,
// and prints "[hard case] ..." lines with the energy bound, the largest
// energies measured and the step count, for the notes.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/clump_template.hpp"
#include "core/error.hpp"
#include "core/fill.hpp"
#include "core/measure.hpp"
#include "core/random.hpp"
#include "core/servo.hpp"
#include "scenes.hpp"

namespace grainlab::testing {
namespace {

constexpr double kG = 9.81;

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The paper's grain material (Table 2): kn 5e8, ks 2.5e8, mu 0.5, rho 2650.
Material paper_material() { return Material{}; }

// Mean disk area for radii uniform in [rmin, rmax].
double mean_disk_area(double rmin, double rmax) { return kPi * (rmin * rmin + rmin * rmax + rmax * rmax) / 3.0; }

// A counter-clockwise box (bottom, right, top, left), so that each wall's
// inward normal points into the box, as a servo needs. Each wall reaches
// `extend` past the corners (0: neighbouring walls share their end points).
struct BoxWalls {
    std::uint32_t bottom, right, top, left;
};
BoxWalls add_ccw_box(Scene& s, const Rect& b, double extend, std::uint32_t mat_bottom, std::uint32_t mat_right,
                     std::uint32_t mat_top, std::uint32_t mat_left) {
    auto add = [&](Vec2 a, Vec2 c, std::uint32_t mat) {
        WallDef w;
        const Vec2 along = (1.0 / norm(c - a)) * (c - a);
        w.a = a - extend * along;
        w.b = c + extend * along;
        w.material = mat;
        return s.add_wall(w);
    };
    BoxWalls ids;
    ids.bottom = add({b.xmin, b.ymin}, {b.xmax, b.ymin}, mat_bottom);
    ids.right = add({b.xmax, b.ymin}, {b.xmax, b.ymax}, mat_right);
    ids.top = add({b.xmax, b.ymax}, {b.xmin, b.ymax}, mat_top);
    ids.left = add({b.xmin, b.ymax}, {b.xmin, b.ymin}, mat_left);
    return ids;
}

// The box between the four walls' current lines (the walls may move).
Rect current_box(Scene& s, const BoxWalls& ids) {
    const Wall &bottom = s.wall(ids.bottom), &right = s.wall(ids.right), &top = s.wall(ids.top),
               &left = s.wall(ids.left);
    return {left.a.x, bottom.a.y, right.a.x, top.a.y};
}

// Normal load of the bodies on a wall, along its outward normal (compression > 0).
double wall_normal_force(const Wall& w) { return -dot(w.force, w.inward_normal()); }

// Watches a run: the largest kinetic and stored energies of the ledger, and
// the worst ratios of each to the bound at that time (a bound may grow with
// the work supplied by the walls); non-finite states and bodies whose centre
// is outside the box, over every body row (clump members included).
struct Watch {
    double ke_max = 0.0, stored_max = -INFINITY, speed_max = 0.0;
    double ke_ratio = 0.0, stored_ratio = -INFINITY;   // worst energy / bound
    double bound = 0.0;                                 // at the last sample
    std::size_t non_finite = 0, outside = 0, samples = 0;
    std::uint64_t first_bad_step = 0;
    void sample(const Scene& s, const Rect& box, double energy_bound) {
        const EnergyLedger& e = s.energy();
        ++samples;
        bound = energy_bound;
        ke_max = std::max(ke_max, e.kinetic);
        stored_max = std::max(stored_max, e.stored());
        ke_ratio = std::max(ke_ratio, e.kinetic / energy_bound);
        stored_ratio = std::max(stored_ratio, e.stored() / energy_bound);
        std::size_t bad = 0, out = 0;
        for (const DiskKin& d : s.disks().kin) {
            bad += !(std::isfinite(d.x) && std::isfinite(d.y) && std::isfinite(d.vx) && std::isfinite(d.vy) &&
                     std::isfinite(d.w));
            out += !(d.x > box.xmin && d.x < box.xmax && d.y > box.ymin && d.y < box.ymax);
            speed_max = std::max(speed_max, std::hypot(d.vx, d.vy));
        }
        if ((bad || out) && non_finite + outside == 0) first_bad_step = s.steps();
        non_finite += bad;
        outside += out;
    }
};

// The engine's own guard as well: a body outside `box` grown by `margin`
// stops the run with a RunError (checked at each pair-list build).
SceneSettings guarded(SceneSettings set, const Rect& box, double margin) {
    set.domain = std::array<double, 4>{box.xmin - margin, box.ymin - margin, box.xmax + margin, box.ymax + margin};
    return set;
}

void print_case(const char* name, const Watch& w, Scene& s, double seconds) {
    const StepBound b = s.step_bound();
    std::printf("[hard case] %s: energy bound %.6g J; largest kinetic %.6g J (<= %.4g of the bound), largest "
                "stored %.6g J (<= %.9g of the bound); fastest body %.3g m/s; %llu steps, dt %.4g s (critical bound "
                "%.4g s); %zu samples, non-finite %zu, outside %zu; %.2f s\n",
                name, w.bound, w.ke_max, w.ke_ratio, w.stored_max, w.stored_ratio, w.speed_max,
                static_cast<unsigned long long>(s.steps()), s.dt(), b.critical_dt, w.samples, w.non_finite, w.outside,
                seconds);
}

void expect_clean(const Watch& w, const char* label) {
    EXPECT_GT(w.samples, 0u) << label;
    EXPECT_EQ(w.non_finite, 0u) << label << ": first at step " << w.first_bad_step;
    EXPECT_EQ(w.outside, 0u) << label << ": first at step " << w.first_bad_step;
}

// Largest overlap over the smaller radius among disk-disk contacts (free disks only).
double largest_overlap_ratio(const Scene& s) {
    double worst = 0.0;
    for (const RefContact& c : brute_force_contacts(s)) {
        if (c.b < 0) continue;
        const double r = std::min(body(s, c.a).r, body(s, std::uint32_t(c.b)).r);
        worst = std::max(worst, c.overlap / r);
    }
    return worst;
}

// Distance-based overlaps of the disks with wall `w` (an all-disks search).
struct WallOverlaps {
    std::size_t contacts = 0;
    double sum = 0.0, largest_over_radius = 0.0;
};
WallOverlaps overlaps_on(const Scene& s, const Wall& w) {
    WallOverlaps o;
    for (const DiskKin& d : s.disks().kin) {
        const Vec2 ab = w.b - w.a, p{d.x, d.y};
        const double t = std::clamp(dot(p - w.a, ab) / dot(ab, ab), 0.0, 1.0);
        const double dist = norm(w.a + t * ab - p);
        if (dist >= d.r) continue;
        ++o.contacts;
        o.sum += d.r - dist;
        o.largest_over_radius = std::max(o.largest_over_radius, (d.r - dist) / d.r);
    }
    return o;
}

// ---------------------------------------------------------------------------
// 1. Large initial overlaps from radius expansion in one go

// 200 disks placed without overlap at 1/1.15 of their radii (solid fraction
// 0.45), then grown by 1.15 in a single scale_radii: neighbours that were
// close overlap by up to ~0.3 r. Local damping 0.7, automatic step, fixed
// frictional walls. No wall moves and there is no gravity, so the only energy
// there is is the elastic energy E0 of the overlaps: the kinetic energy, and
// the stored (kinetic + elastic) energy, must stay below E0 while it is
// released, and no body may be thrown out of the box.
TEST(HardCase, LargeOverlapsFromRadiusExpansionReleaseWithoutEjection) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::size_t count = 200;
    const double rmin = 0.75e-3, rmax = 1e-3, growth = 1.15, fill_fraction = 0.45;
    const double side = std::sqrt(double(count) * mean_disk_area(rmin / growth, rmax / growth) / fill_fraction);
    const Rect box{0.0, 0.0, side, side};
    SceneSettings set;
    set.local_damping = 0.7;
    set.track_energy = true;
    Scene s(guarded(set, box, rmax));
    s.add_material(paper_material());
    add_ccw_box(s, box, rmax, 0, 0, 0, 0);
    FillDef f;
    f.xmax = f.ymax = side;
    f.count = count, f.rmin = rmin / growth, f.rmax = rmax / growth, f.seed = 11;
    fill_disks(s, f);
    s.scale_radii(growth);
    const double overlap0 = largest_overlap_ratio(s);
    const std::size_t contacts0 = brute_force_contacts(s).size();
    s.step(1);   // the ledger's reference: elastic energy of the overlaps, nothing moves yet
    const double e0 = s.energy().initial_stored;
    ASSERT_GT(e0, 0.0);
    ASSERT_EQ(s.energy().kinetic, 0.0);
    Watch w;
    // Every step while the overlaps spring apart (the kinetic peak comes within
    // a few contact periods), then every 100 steps.
    for (int n = 0; n < 1000; ++n) {
        s.step(1);
        w.sample(s, box, e0);
    }
    for (int c = 0; c < 290 && w.non_finite + w.outside == 0; ++c) {
        s.step(100);
        w.sample(s, box, e0);
    }
    const EnergyLedger& e = s.energy();
    std::printf("%zu disks, side %.4g m, %zu contacts after the expansion, largest overlap %.3f r; elastic "
                "energy %.4g J -> %.4g J, kinetic now %.3g J; dissipated %.4g J (local damping %.4g, friction "
                "%.4g), imbalance %.3g J\n",
                count, side, contacts0, overlap0, e0, e.elastic, e.kinetic, e.dissipated(), e.local_damping,
                e.friction, e.imbalance());
    print_case("1 large overlaps (scale_radii 1.15 at once)", w, s, seconds_since(t0));
    report("largest kinetic energy / initial elastic energy", w.ke_ratio, 0.0, 1.0);
    report("largest stored energy / initial elastic energy", w.stored_ratio, 1.0, 0.0);
    ASSERT_GT(overlap0, 0.2);   // the case is about large overlaps
    expect_clean(w, "large overlaps");
    EXPECT_LT(w.ke_ratio, 1.0);
    EXPECT_LE(w.stored_ratio, 1.0);
    EXPECT_LT(e.elastic, 1e-2 * e0);   // released, and dissipated:
    EXPECT_LT(e.kinetic, 1e-3 * e0);
}

// ---------------------------------------------------------------------------
// 2. Stiff rolling springs on the smallest grains

// The paper's RL set on its smallest grains: monodisperse 0.75 mm disks with
// k_r = 500 N m per body (250 per contact in series), mu_r 0.14, kn 5e8,
// ks 2.5e8, mu 0.5, walls of the same material. A jammed 48-disk packing
// (radius expansion, relaxed) is kicked with random velocities and spins and
// run undamped for 2e5 steps at the automatic step. One rolling spring on one
// disk, sqrt(k_r / I), is 1.9x as fast as one normal spring, sqrt(k_n / m):
// the step must follow the rolling rows. Energy leaves only through Coulomb
// slip and plastic rolling, so the stored energy must never exceed its
// initial value.
TEST(HardCase, StiffRollingSpringsOnSmallDisksStayBounded) {
    const auto t0 = std::chrono::steady_clock::now();
    Material m = paper_material();
    m["rolling_friction"] = 0.14;
    m["rolling_stiffness"] = 500.0;
    const std::size_t count = 48;
    const double r = 0.75e-3, final_fraction = 0.80, fill_fraction = 0.45;
    const double side = std::sqrt(double(count) * kPi * r * r / final_fraction);
    const double growth = std::sqrt(final_fraction / fill_fraction);
    const Rect box{0.0, 0.0, side, side};
    SceneSettings set;
    set.local_damping = 0.7;
    Scene s(guarded(set, box, r));
    Material frictionless = m;
    frictionless["friction"] = 0.0, frictionless["rolling_friction"] = 0.0;
    s.add_material(frictionless);   // grown without friction, as grainlab.sample does
    add_ccw_box(s, box, r, 0, 0, 0, 0);
    FillDef f;
    f.xmax = f.ymax = side;
    f.count = count, f.rmin = f.rmax = r / growth, f.seed = 21;
    fill_disks(s, f);
    for (int k = 0; k < 30; ++k) {
        s.scale_radii(std::pow(growth, 1.0 / 30.0));
        s.step(1000);
    }
    s.set_material(0, m);
    s.step(20000);
    // A rattler keeps its speed between the rare collisions with its cage,
    // where the local damping acts: relax on until it has been caught (the
    // kicks bring ~5e-5 J; the assert below wants under 1e-3 of that).
    for (int k = 0; k < 40 && kinetic_energy(s) > 1e-8; ++k) s.step(10000);
    const double ke_relaxed = kinetic_energy(s);
    // The test: undamped, kicked.
    s.set_local_damping(0.0);
    s.set_track_energy(true);
    Random rng(22);
    for (std::uint32_t id : s.disks().id) {
        s.set_velocity(id, {0.02 * rng.uniform(-1.0, 1.0), 0.02 * rng.uniform(-1.0, 1.0)});
        s.set_omega(id, 50.0 * rng.uniform(-1.0, 1.0));
    }
    const double ke0 = kinetic_energy(s);   // of the kicks
    const std::uint64_t start = s.steps();
    s.step(1);
    const double e0 = s.energy().initial_stored;
    const std::size_t contacts0 = s.contact_count();
    Watch w;
    for (int c = 0; c < 200; ++c) {
        s.step(1000);
        w.sample(s, box, e0);
        if (w.non_finite + w.outside) break;
    }
    const EnergyLedger& e = s.energy();
    const double inertia = disk_inertia(m.density, r);
    const double kr = series_k(m["rolling_stiffness"], m["rolling_stiffness"]);
    const double single_rolling = 2.0 / std::sqrt(kr / inertia);   // one rolling spring on one disk
    const double single_normal = 2.0 / std::sqrt(series_k(m["kn"], m["kn"]) / disk_mass(m.density, r));
    std::printf("%zu disks of %.3g m, %zu contacts; dt %.4g s; one rolling spring 2/sqrt(k_r/I) = %.4g s, one "
                "normal spring 2/sqrt(k_n/m) = %.4g s; kinetic energy before the kicks %.3g J, of the kicks %.4g "
                "J; stored %.6g J -> %.6g J, dissipated: friction %.4g J, rolling %.4g J; imbalance %.3g J; %llu "
                "steps in the test\n",
                count, r, contacts0, s.dt(), single_rolling, single_normal, ke_relaxed, ke0, e0, e.stored(),
                e.friction, e.rolling, e.imbalance(), static_cast<unsigned long long>(s.steps() - start));
    print_case("2 stiff rolling springs (k_r 500 N m, r 0.75 mm)", w, s, seconds_since(t0));
    // The elastic energy of the jammed packing dominates the stored energy, so
    // the sharp measure is the rise of the stored energy in units of the kicks'.
    const double rise = (w.stored_max - e0) / ke0;
    report("largest rise of the stored energy / kinetic energy of the kicks", rise, 0.0, 1e-3);
    report("largest kinetic energy / kinetic energy of the kicks", w.ke_max / ke0, 0.5, 1.0);
    ASSERT_GT(contacts0, count);   // a packing
    ASSERT_LT(ke_relaxed, 1e-3 * ke0);   // relaxed before the kicks
    expect_clean(w, "stiff rolling springs");
    EXPECT_LT(s.dt(), single_rolling);   // the rolling rows limit the step
    EXPECT_LT(w.stored_ratio, 1.0);
    EXPECT_LT(rise, 1e-3);
    // The packing sits at a minimum of its elastic energy: kinetic energy can only come from the kicks.
    EXPECT_LT(w.ke_max, ke0);
    EXPECT_GT(e.rolling, 0.0);   // the rolling law was exercised in its plastic range
    EXPECT_GE(s.steps() - start, 200000u);
}

// ---------------------------------------------------------------------------
// 3. Soft walls against stiff particles

// 100 frictional grains (kn 5e8) in a box whose four walls are frictionless
// and `ratio` times as stiff (1/10 and 1/1000). The grains fall under gravity
// while the top wall comes down at 0.1 m/s until the soft bottom wall carries
// the target force, chosen so that its overlaps are ~0.2 r (sigma = 0.1
// k_contact), then stops; the packing relaxes. Then:
//   - the geometric overlaps on the bottom wall, summed, times the series
//     stiffness kn_grain kn_wall / (kn_grain + kn_wall), equal the bottom
//     wall's normal force;
//   - the bottom carries the top's force plus the weight (frictionless sides);
//   - the energy never exceeds its initial value plus the moving wall's work.
void soft_walls(double ratio, const char* label) {
    const auto t0 = std::chrono::steady_clock::now();
    Material grain = paper_material();
    grain["damping_ratio"] = 0.2;
    Material wall = grain;
    wall["kn"] = ratio * grain["kn"], wall["ks"] = ratio * grain["ks"], wall["friction"] = 0.0;
    const double k_contact = series_k(grain["kn"], wall["kn"]);
    const std::size_t count = 100;
    const double rmin = 0.75e-3, rmax = 1e-3, width = 16e-3;
    const double height = double(count) * mean_disk_area(rmin, rmax) / (0.4 * width);
    const Rect box{0.0, 0.0, width, height};
    SceneSettings set;
    set.gravity = {0.0, -kG};
    set.track_energy = true;
    Scene s(guarded(set, box, rmax));
    s.add_material(grain);
    s.add_material(wall);
    const BoxWalls walls = add_ccw_box(s, box, 2.0 * rmax, 1, 1, 1, 1);
    FillDef f;
    f.xmax = width, f.ymax = height;
    f.count = count, f.rmin = rmin, f.rmax = rmax, f.seed = 31;
    fill_disks(s, f);
    double weight = 0.0;
    for (const DiskKin& d : s.disks().kin) weight += d.m * kG;
    const double sigma = 0.1 * k_contact;   // overlap 2 r sigma / k ~ 0.2 r for contacts 2 r apart
    const double target = sigma * width;
    s.step(1);
    const double e0 = s.energy().initial_stored;
    Watch w;
    s.set_wall_motion(walls.top, wall_velocity({0.0, -0.1}));
    std::uint64_t stop_step = 0;
    while (s.steps() < 400000) {
        s.step(50);
        w.sample(s, box, e0 + s.energy().supplied());
        if (w.non_finite + w.outside) break;
        if (wall_normal_force(s.wall(walls.bottom)) >= target) break;
    }
    stop_step = s.steps();
    s.set_wall_motion(walls.top, wall_velocity({0.0, 0.0}));
    // Settle until at rest for the balance below: fb - ft - W is the rate of
    // change of the bodies' momentum, and a body of ~5 mg ringing on a contact
    // (w ~ sqrt(k/m) ~ 1e5/s) with kinetic energy E carries a force of ~w
    // sqrt(2 m E), under 1e-3 W only for E < ~1e-13 J. 4e4 steps do it for
    // most histories; some (another summation order) ring on for longer.
    for (int c = 0; (c < 400 || (c < 4000 && s.energy().kinetic > 1e-13)) && w.non_finite + w.outside == 0; ++c) {
        s.step(100);
        w.sample(s, box, e0 + s.energy().supplied());
    }
    // The wall force of a step comes from the positions at its start.
    const WallOverlaps o = overlaps_on(s, s.wall(walls.bottom));
    s.step(1);
    const Wall& bottom = s.wall(walls.bottom);
    const Wall& top = s.wall(walls.top);
    const double fb = wall_normal_force(bottom), ft = wall_normal_force(top);
    // The balance over a window of steps: mean(fb - ft) - W = dP / T, P the
    // bodies' momentum, which a body ringing with energy E (see above) changes
    // by at most ~2 sqrt(2 m E), ~1e-9 kg m/s at 1e-13 J: over 2000 steps
    // under 1e-6 N, against the 1e-3 W = 6e-3 N asserted. (fb and ft are
    // ~1e4 W each, so one step's difference carries the ringing: 1.3e-3 W
    // seen in the sanitizer build's history at 7.5e-14 J.)
    double balance = 0.0;
    constexpr int kWindow = 2000;
    for (int k = 0; k < kWindow; ++k) {
        s.step(1);
        balance += (wall_normal_force(s.wall(walls.bottom)) - wall_normal_force(s.wall(walls.top))) / kWindow;
    }
    const EnergyLedger& e = s.energy();
    std::printf("%s: wall kn %.4g N/m (contact %.4g N/m); the top wall stopped at step %llu, %.4g m from the "
                "floor; bottom force %.6g N (target %.6g N), top %.6g N, weight %.6g N; %zu contacts on the "
                "floor, largest overlap %.3f r; kinetic now %.3g J, imbalance %.3g J of %.4g J supplied\n",
                label, wall["kn"], k_contact, static_cast<unsigned long long>(stop_step), top.a.y, fb, target, ft,
                weight, o.contacts, o.largest_over_radius, e.kinetic, e.imbalance(), e.supplied());
    print_case(label, w, s, seconds_since(t0));
    report("series stiffness x sum of floor overlaps / floor force", k_contact * o.sum / fb, 1.0, 1e-6);
    report("(floor force - top force) / weight, one step", (fb - ft) / weight, 1.0, 1e-3);
    report("(floor force - top force) / weight, mean of 2000 steps", balance / weight, 1.0, 1e-3);
    expect_clean(w, label);
    EXPECT_LT(w.ke_ratio, 1.0) << label;
    // (1e-4: round-off, and the ledger books half a step of the wall's work ahead.)
    EXPECT_LT(w.stored_ratio, 1.0 + 1e-4) << label;
    ASSERT_GT(o.contacts, 3u) << label;
    EXPECT_GT(o.largest_over_radius, 0.05) << label;   // soft: the overlaps are large
    EXPECT_NEAR(k_contact * o.sum / fb, 1.0, 1e-6) << label;
    EXPECT_NEAR(balance / weight, 1.0, 1e-3) << label;
}

TEST(HardCase, SoftWallsOneTenthOfParticleStiffness) { soft_walls(0.1, "3 soft walls, kn 1:10"); }

TEST(HardCase, SoftWallsOneThousandthOfParticleStiffness) { soft_walls(1e-3, "3 soft walls, kn 1:1000"); }

// ---------------------------------------------------------------------------
// 4. Clumps with nearly coincident (delta 0.05) and nearly separate (1.99) members

// Area and polar moment about the origin of the union of two disks of radius
// a centred at (-c, 0) and (c, 0), from the strip integral: for x >= 0 the
// section is the nearer disk's, |y| <= h = a cos t at x = c + a sin t, so
//   area = 2 int 2 h dx,  polar = 2 int (2 h x^2 + 2 h^3 / 3) dx,  dx = a cos t dt,
// t from asin(-c / a) to pi / 2: smooth integrands, composite Simpson.
struct Area2 {
    double area, polar;
};
Area2 binary_union_by_strips(double a, double c) {
    const int n = 4000;   // even
    const double t0 = std::asin(-c / a), t1 = 0.5 * kPi, ht = (t1 - t0) / n;
    double area = 0.0, polar = 0.0;
    for (int k = 0; k <= n; ++k) {
        const double t = t0 + k * ht, h = a * std::cos(t), x = c + a * std::sin(t), jac = a * std::cos(t);
        const double wk = (k == 0 || k == n) ? 1.0 : (k % 2 ? 4.0 : 2.0);
        area += wk * 2.0 * h * jac;
        polar += wk * (2.0 * h * x * x + 2.0 * h * h * h / 3.0) * jac;
    }
    return {2.0 * area * ht / 3.0, 2.0 * polar * ht / 3.0};
}

// R1 / R2 of a binary clump of spacing delta with the area of a disk of radius R2 (SPEC.md).
double r1_over_r2(double delta) {
    return std::sqrt(kPi / (2.0 * kPi - 2.0 * std::acos(0.5 * delta) + delta * std::sqrt(1.0 - 0.25 * delta * delta)));
}

// 30 clumps of each shape (equal-area radius 0.75 - 1.0 mm, random
// orientations) poured under gravity into a 24 x 16 mm box at the automatic
// step, frictional (mu 0.5) with a viscous ratio of 0.2, for 1.6e5 steps.
// Bounds: the stored energy (potential from the floor, elastic, kinetic) never
// exceeds its initial value, and the kinetic energy never exceeds the
// potential energy released so far. The clumps' mass and inertia equal those
// of the union of their two members, by strip quadrature.
TEST(HardCase, ClumpsWithNearlyCoincidentAndNearlySeparateMembers) {
    const auto t0 = std::chrono::steady_clock::now();
    const double width = 0.024, height = 0.016, rmin = 0.75e-3, rmax = 1e-3;
    const Rect box{0.0, 0.0, width, height};
    SceneSettings set;
    set.gravity = {0.0, -kG};
    set.track_energy = true;
    Scene s(guarded(set, box, rmax));
    Material grain = paper_material();
    grain["damping_ratio"] = 0.2;
    s.add_material(grain);
    add_ccw_box(s, box, 2.0 * rmax, 0, 0, 0, 0);
    const double deltas[2] = {0.05, 1.99};
    std::uint32_t tmpl[2];
    for (int k = 0; k < 2; ++k) tmpl[k] = s.add_clump_template(binary_clump_template(deltas[k]));
    FillDef f;
    f.xmax = width, f.rmin = rmin, f.rmax = rmax, f.count = 30;
    f.ymin = 0.0, f.ymax = 0.5 * height, f.clump_template = tmpl[0], f.seed = 41;
    fill_disks(s, f);
    f.ymin = 0.5 * height, f.ymax = height, f.clump_template = tmpl[1], f.seed = 42;
    fill_disks(s, f);

    // Mass and inertia of every clump against the union of its members.
    const ClumpStore& cs = s.clumps();
    double worst_mass = 0.0, worst_inertia = 0.0, worst_area = 0.0;
    for (std::size_t c = 0; c < cs.size(); ++c) {
        const double delta = deltas[cs.tmpl[c] == tmpl[0] ? 0 : 1];
        const double r2 = cs.scale[c] * s.clump_templates()[cs.tmpl[c]].equal_area_radius;
        const double r1 = r1_over_r2(delta) * r2;
        const Area2 u = binary_union_by_strips(r1, 0.5 * delta * r1);
        worst_area = std::max(worst_area, std::fabs(u.area / (kPi * r2 * r2) - 1.0));   // equal area
        worst_mass = std::max(worst_mass, std::fabs(cs.mass[c] / (grain.density * u.area) - 1.0));
        worst_inertia = std::max(worst_inertia, std::fabs(cs.inertia[c] / (grain.density * u.polar) - 1.0));
        // Members: radius R1, centres delta R1 apart, about the centroid.
        const std::uint32_t m0 = cs.first[c];
        ASSERT_EQ(cs.first[c + 1] - m0, 2u);
        const DiskKin& a = s.disks().kin[cs.member_row[m0]];
        const DiskKin& b = s.disks().kin[cs.member_row[m0 + 1]];
        EXPECT_NEAR(a.r / r1, 1.0, 1e-12);
        EXPECT_NEAR(std::hypot(a.x - b.x, a.y - b.y) / (delta * r1), 1.0, 1e-9);
    }
    report("worst |union area / (pi R2^2) - 1| (SPEC's R1/R2)", worst_area, 0.0, 1e-9);
    report("worst |clump mass / (rho x union area) - 1|", worst_mass, 0.0, 1e-9);
    report("worst |clump inertia / (rho x union polar moment) - 1|", worst_inertia, 0.0, 1e-9);
    EXPECT_LT(worst_area, 1e-9);
    EXPECT_LT(worst_mass, 1e-9);
    EXPECT_LT(worst_inertia, 1e-9);

    s.step(1);
    const double e0 = s.energy().initial_stored, pe0 = s.energy().gravity_potential;
    Watch w;
    double worst_excess = -INFINITY;   // kinetic - released potential, over e0
    for (int c = 0; c < 160; ++c) {
        s.step(1000);
        w.sample(s, box, e0);
        if (c % 20 == 19)
            std::printf("  step %llu: kinetic %.4g J, %zu contacts\n", static_cast<unsigned long long>(s.steps()),
                        s.energy().kinetic, s.contact_count());
        worst_excess = std::max(worst_excess, (s.energy().kinetic - (pe0 - s.energy().gravity_potential)) / e0);
        if (w.non_finite + w.outside) break;
    }
    const StepBound b = s.step_bound();
    const EnergyLedger& e = s.energy();
    std::printf("60 clumps (30 at delta 0.05, 30 at 1.99): dt %.4g s, critical bound %.4g s; %zu contacts; "
                "potential released %.4g J, dissipated %.4g J, kinetic now %.3g J, imbalance %.3g J\n",
                s.dt(), b.critical_dt, s.contact_count(), pe0 - e.gravity_potential, e.dissipated(), e.kinetic,
                e.imbalance());
    print_case("4 clumps delta 0.05 and 1.99, pour", w, s, seconds_since(t0));
    report("largest (kinetic - released potential) / initial stored", worst_excess, 0.0, 0.0);
    expect_clean(w, "clump pour");
    EXPECT_LE(s.dt(), 0.8 * 1.1 * b.critical_dt);   // the automatic step, with its 10% growth hysteresis
    EXPECT_LT(w.stored_ratio, 1.0 + 1e-9);
    EXPECT_LE(worst_excess, 1e-12);   // round-off of the sums
    EXPECT_GT(s.contact_count(), s.body_count());   // a packing formed
    EXPECT_LT(e.kinetic, 1e-2 * (pe0 - e.gravity_potential));   // settling, not heating up
}

// ---------------------------------------------------------------------------
// 5. A disk at a wall's end point and at the joint of two walls

// One disk of radius 1 mm on walls (segments) under gravity `g`, its centre at
// `centre`; local damping settles it. Walls and disk share the paper's material
// (contact stiffness k = kn / 2) with friction `mu`.
struct OnWalls {
    Scene scene;
    std::uint32_t id = 0;
    double mass = 0.0, k = 0.0;
};
constexpr double kDiskR = 1e-3;
OnWalls disk_on_walls(const std::vector<std::array<Vec2, 2>>& segments, Vec2 centre, Vec2 g, double damping,
                      double mu = 0.5, Vec2 velocity = {0.0, 0.0}) {
    SceneSettings set;
    set.gravity = g;
    set.local_damping = damping;
    set.track_energy = true;
    OnWalls o{Scene(guarded(set, {-0.05, -0.05, 0.05, 0.05}, 0.0))};
    Material m = paper_material();
    m["friction"] = mu;
    o.scene.add_material(m);
    for (const auto& seg : segments) {
        WallDef w;
        w.a = seg[0], w.b = seg[1];
        o.scene.add_wall(w);
    }
    DiskDef d;
    d.x = centre.x, d.y = centre.y, d.radius = kDiskR, d.vx = velocity.x, d.vy = velocity.y;
    o.id = o.scene.add_disk(d);
    o.mass = disk_mass(m.density, kDiskR);
    o.k = series_k(m["kn"], m["kn"]);
    return o;
}

// Runs `steps` steps watching the energy against its initial value (the
// potential counted from y = 0) and prints the contacts the disk ends with.
Watch settle_on_walls(OnWalls& o, int steps, const char* label) {
    const auto t0 = std::chrono::steady_clock::now();
    o.scene.step(1);
    Watch w;
    const double e0 = o.scene.energy().initial_stored;
    for (int n = 0; n < steps; n += 10) {
        o.scene.step(10);
        w.sample(o.scene, {-0.05, -0.05, 0.05, 0.05}, e0);
    }
    print_case(label, w, o.scene, seconds_since(t0));
    for (const ContactInfo& c : o.scene.contacts())
        std::printf("  contact with wall %lld: normal (%.6f, %.6f), fn %.8g N = %.8f m g, overlap %.6g m\n",
                    static_cast<long long>(-1 - c.body_b), c.normal.x, c.normal.y, c.fn,
                    c.fn / (o.mass * kG), c.fn / o.k);
    return w;
}

// Expect one contact along `normal` carrying the weight alone, at the static
// overlap m g / k of a single contact.
void expect_single_support(OnWalls& o, Vec2 normal, const char* label) {
    const std::vector<ContactInfo> c = o.scene.contacts();
    const double weight = o.mass * kG;
    double sum_fn = 0.0;
    for (const ContactInfo& ci : c) sum_fn += ci.fn;
    const DiskKin& d = body(o.scene, o.id);
    report("contacts carrying the disk", double(c.size()), 1.0, 0.0);
    report("total normal force / m g", sum_fn / weight, 1.0, 1e-6);
    ASSERT_EQ(c.size(), 1u) << label << ": one support, one contact";
    EXPECT_NEAR(c[0].fn / weight, 1.0, 1e-6) << label;
    EXPECT_NEAR(c[0].normal.x, normal.x, 1e-9) << label;
    EXPECT_NEAR(c[0].normal.y, normal.y, 1e-9) << label;
    const double overlap = kDiskR - std::hypot(d.x, d.y);   // the support point is the origin
    report("overlap / (m g / k)", overlap / (weight / o.k), 1.0, 1e-6);
    EXPECT_NEAR(overlap / (weight / o.k), 1.0, 1e-6) << label;
}

double static_overlap(const OnWalls& o) { return o.mass * kG / o.k; }

// The disk's centre above the end point (0, 0) of the one wall [(-0.02, 0), (0, 0)].
TEST(HardCase, DiskAtWallEndPointCarriesItsWeight) {
    OnWalls o = disk_on_walls({{Vec2{-0.02, 0.0}, Vec2{0.0, 0.0}}}, {0.0, kDiskR}, {0.0, -kG}, 0.7);
    shift_row(o.scene, 0, {0.0, -static_overlap(o)});
    const Watch w = settle_on_walls(o, 3000, "5 disk at a wall's end point");
    expect_clean(w, "end point");
    EXPECT_LE(w.stored_ratio, 1.0 + 1e-12);
    expect_single_support(o, {0.0, -1.0}, "end point");
    EXPECT_EQ(body(o.scene, o.id).x, 0.0);   // the end point's normal is vertical: no drift
}

// Two collinear walls [(-0.02, 0), (0, 0)] and [(0, 0), (0.02, 0)] make one
// flat floor; the disk rests on their joint. One floor, one contact: the
// disk must rest at m g / k, not at m g / (2 k) with half its weight on each.
TEST(HardCase, DiskAtJointOfCollinearWallsCarriesItsWeightOnce) {
    OnWalls o = disk_on_walls({{Vec2{-0.02, 0.0}, Vec2{0.0, 0.0}}, {Vec2{0.0, 0.0}, Vec2{0.02, 0.0}}},
                              {0.0, kDiskR}, {0.0, -kG}, 0.7);
    shift_row(o.scene, 0, {0.0, -static_overlap(o)});
    const Watch w = settle_on_walls(o, 3000, "5 disk at the joint of two collinear walls");
    expect_clean(w, "collinear joint");
    EXPECT_LE(w.stored_ratio, 1.0 + 1e-12);
    expect_single_support(o, {0.0, -1.0}, "collinear joint");
}

// An L corner seen from outside (a step edge): the floor [(-0.02, 0), (0, 0)]
// and the wall [(0, 0), (0, -0.02)] going down from its end. The disk balanced
// on the corner point touches one point: one contact.
TEST(HardCase, DiskOnConvexCornerOfTwoWallsCarriesItsWeightOnce) {
    OnWalls o = disk_on_walls({{Vec2{-0.02, 0.0}, Vec2{0.0, 0.0}}, {Vec2{0.0, 0.0}, Vec2{0.0, -0.02}}},
                              {0.0, kDiskR}, {0.0, -kG}, 0.7);
    shift_row(o.scene, 0, {0.0, -static_overlap(o)});
    const Watch w = settle_on_walls(o, 3000, "5 disk on the convex corner of an L");
    expect_clean(w, "convex corner");
    EXPECT_LE(w.stored_ratio, 1.0 + 1e-12);
    expect_single_support(o, {0.0, -1.0}, "convex corner");
}

// The inside of an L: the floor [(0.02, 0), (0, 0)] and the wall [(0, 0),
// (0, 0.02)] from its end, gravity pointing into the corner at 45 degrees.
// Two faces, two contacts, each carrying m g / sqrt(2) at its own static
// overlap (frictionless, so that statics fixes both forces).
TEST(HardCase, DiskInConcaveCornerOfTwoWallsLeansOnBoth) {
    const double gc = kG / std::sqrt(2.0);
    OnWalls o = disk_on_walls({{Vec2{0.02, 0.0}, Vec2{0.0, 0.0}}, {Vec2{0.0, 0.0}, Vec2{0.0, 0.02}}},
                              {kDiskR, kDiskR}, {-gc, -gc}, 0.7, 0.0);
    const double share = o.mass * gc / o.k;
    shift_row(o.scene, 0, {-share, -share});
    const Watch w = settle_on_walls(o, 3000, "5 disk in the concave corner of an L");
    expect_clean(w, "concave corner");
    EXPECT_LE(w.stored_ratio, 1.0 + 1e-12);
    const std::vector<ContactInfo> c = o.scene.contacts();
    ASSERT_EQ(c.size(), 2u);
    for (const ContactInfo& ci : c) {
        report("concave corner: contact force / (m g / sqrt 2)", ci.fn / (o.mass * gc), 1.0, 1e-6);
        EXPECT_NEAR(ci.fn / (o.mass * gc), 1.0, 1e-6);
    }
}

// A frictionless disk sliding at 0.1 m/s along the floor made of the two
// collinear walls, across their joint: a flat floor pushes up with m g all the
// way. Measured: the floor's total vertical force, every step.
TEST(HardCase, DiskSlidingAcrossJointOfCollinearWallsFeelsAFlatFloor) {
    const auto t0 = std::chrono::steady_clock::now();
    OnWalls o = disk_on_walls({{Vec2{-0.02, 0.0}, Vec2{0.0, 0.0}}, {Vec2{0.0, 0.0}, Vec2{0.02, 0.0}}},
                              {-2e-3, kDiskR}, {0.0, -kG}, 0.0, 0.0, {0.1, 0.0});
    shift_row(o.scene, 0, {0.0, -static_overlap(o)});
    o.scene.step(1);
    Watch w;
    const double e0 = o.scene.energy().initial_stored, weight = o.mass * kG;
    double f_lo = INFINITY, f_hi = 0.0, vy_max = 0.0;
    while (body(o.scene, o.id).x < 2e-3) {
        o.scene.step(1);
        double fy = 0.0;
        for (const Wall& wl : o.scene.walls()) fy -= wl.force.y;   // the floor's push on the disk
        f_lo = std::min(f_lo, fy / weight), f_hi = std::max(f_hi, fy / weight);
        vy_max = std::max(vy_max, std::fabs(body(o.scene, o.id).vy));
        w.sample(o.scene, {-0.05, -0.05, 0.05, 0.05}, e0);
    }
    print_case("5 disk sliding across the joint of two collinear walls", w, o.scene, seconds_since(t0));
    std::printf("  floor force / m g in [%.9f, %.9f]; largest |vy| %.3g m/s\n", f_lo, f_hi, vy_max);
    report("largest floor force / m g", f_hi, 1.0, 1e-6);
    report("smallest floor force / m g", f_lo, 1.0, 1e-6);
    expect_clean(w, "sliding across the joint");
    EXPECT_LE(w.stored_ratio, 1.0 + 1e-9);   // frictionless, undamped: conserved
    EXPECT_NEAR(f_hi, 1.0, 1e-6);
    EXPECT_NEAR(f_lo, 1.0, 1e-6);
}

// ---------------------------------------------------------------------------
// 6. A servo-controlled wall with a single contact

// One disk (r 1 mm, no gravity) on a fixed floor under a servo-controlled
// top wall, both of the disk's material; target: a force F = 1000 N on the
// top wall (stress F / L on its length L). The servo's gain assumes the one
// contact on its wall (K_c = k); the disk between two contacts in series
// gives the wall k / 2, so quasi-statically the error shrinks by (1 - alpha /
// 2) per step, while the disk itself vibrates at sqrt(2 k / m), about a
// quarter of the step rate. Measured: the servo reaches the target within
// 0.5% and holds it, the error's amplitude over successive windows does not
// grow, the floor carries the same force, and the energy stays below its
// initial value plus the servo wall's work.
void single_contact_servo(double damping, const char* label) {
    const auto t0 = std::chrono::steady_clock::now();
    const double r = 1e-3, length = 4e-3, force = 1000.0;
    SceneSettings set;
    set.local_damping = damping;
    set.track_energy = true;
    const Rect box{-0.5 * length, 0.0, 0.5 * length, 2.2 * r};
    Scene s(guarded(set, box, r));
    const Material m = paper_material();
    s.add_material(m);
    WallDef floor, top;
    floor.a = {-0.5 * length, 0.0}, floor.b = {0.5 * length, 0.0};      // inward normal up
    top.a = {0.5 * length, 2.1 * r}, top.b = {-0.5 * length, 2.1 * r};  // inward normal down
    const std::uint32_t floor_id = s.add_wall(floor), top_id = s.add_wall(top);
    DiskDef d;
    d.y = r, d.radius = r;
    s.add_disk(d);
    ServoDef sd;
    sd.walls = {top_id};
    sd.target = force / length;
    sd.alpha = 0.5;
    sd.max_speed = 0.05;
    sd.hold = 200;
    const std::uint32_t servo = s.add_servo(sd);
    s.step(1);
    const double e0 = s.energy().initial_stored;
    Watch w;
    // Error amplitude per window of 100 steps, from the first contact on.
    std::vector<double> window_max;
    double current = 0.0;
    int in_window = 0;
    std::uint64_t first_contact = 0, converged_at = 0;
    // The servo wall's work on the disk, independently of the ledger: the
    // trapezoid rule under which leapfrog conserves KE + elastic energy with a
    // linear spring, -(F_n + F_n+1) / 2 . (w_n+1 - w_n), F the disk's push on the wall.
    // (`rectangle`: the force of a step times that step's displacement, what
    // the ledger booked before: it misses sum (F_n+1 - F_n).dw_n / 2, which
    // does not telescope for a wall that brakes as its force grows.)
    double work = 0.0, rectangle = 0.0, ledger_gap = 0.0;
    Vec2 last_force = s.wall(top_id).force, last_shift{0.0, 0.0};
    while (s.steps() < 200000) {
        const Vec2 before = s.wall(top_id).a;
        s.step(1);
        const Wall& tw = s.wall(top_id);
        work -= 0.5 * dot(last_force + tw.force, last_shift);
        last_force = tw.force, last_shift = tw.a - before;
        rectangle -= dot(tw.force, last_shift);
        // The ledger books this step's force with half of this step's displacement ahead.
        ledger_gap = std::max(ledger_gap, std::fabs(s.energy().supplied() - work + 0.5 * dot(tw.force, last_shift)));
        if (s.steps() % 10 == 0) w.sample(s, box, e0 + work);
        if (first_contact == 0) {
            if (s.wall(top_id).contacts == 0) continue;
            first_contact = s.steps();
        }
        current = std::max(current, std::fabs(s.servo(servo).error()));
        if (++in_window == 100) window_max.push_back(current), current = 0.0, in_window = 0;
        if (converged_at == 0 && s.servo(servo).converged()) converged_at = s.steps();
        if (converged_at && s.steps() >= converged_at + 5000) break;
    }
    const double k = series_k(m["kn"], m["kn"]);
    const double err = s.servo(servo).error();
    const double floor_force = wall_normal_force(s.wall(floor_id)), top_force = wall_normal_force(s.wall(top_id));
    const double overlap_top = body(s, 0).y + r - s.wall(top_id).a.y;
    std::printf("%s: first contact at step %llu, converged (error < %.2g for %llu steps) at step %llu; error "
                "%.3g; top force %.8g N, floor force %.8g N; top overlap %.6g m vs F / k = %.6g m\n",
                label, static_cast<unsigned long long>(first_contact), sd.tolerance,
                static_cast<unsigned long long>(sd.hold), static_cast<unsigned long long>(converged_at), err,
                top_force, floor_force, overlap_top, force / k);
    std::printf("  largest |error| per 100 steps:");
    for (std::size_t n = 0; n < window_max.size() && n < 12; ++n) std::printf(" %.3g", window_max[n]);
    std::printf(" ... %.3g\n", window_max.back());
    print_case(label, w, s, seconds_since(t0));
    std::printf("  servo wall's work: %.8g J (trapezoid), ledger %.8g J (largest gap %.3g of the work), "
                "rectangle rule %.8g J (%.3g of the work)\n",
                work, s.energy().supplied(), ledger_gap / work, rectangle, rectangle / work - 1.0);
    report("servo force / target", top_force / force, 1.0, 5e-3);
    report("floor force / target", floor_force / force, 1.0, 5e-3);
    expect_clean(w, label);
    EXPECT_LT(w.ke_ratio, 1.0) << label;
    EXPECT_LT(w.stored_ratio, 1.0 + 1e-6) << label;
    ASSERT_GT(converged_at, 0u) << label;
    EXPECT_NEAR(top_force / force, 1.0, 5e-3) << label;
    EXPECT_NEAR(floor_force / force, 1.0, 5e-3) << label;
    EXPECT_NEAR(overlap_top / (force / k), 1.0, 5e-3) << label;
    EXPECT_LT(ledger_gap, 1e-8 * work) << label;   // the ledger's wall work is the trapezoid's
    // No growing oscillation: after the first windows every window's amplitude
    // stays below the largest of the first three.
    ASSERT_GT(window_max.size(), 10u);
    const double early = std::max({window_max[0], window_max[1], window_max[2]});
    for (std::size_t n = 3; n < window_max.size(); ++n) EXPECT_LE(window_max[n], early) << label << ", window " << n;
    EXPECT_LT(window_max.back(), 5e-3) << label;
}

TEST(HardCase, ServoWallWithSingleContactUndamped) { single_contact_servo(0.0, "6 servo, one contact, undamped"); }

TEST(HardCase, ServoWallWithSingleContactLocalDamping) {
    single_contact_servo(0.7, "6 servo, one contact, local damping 0.7");
}

// ---------------------------------------------------------------------------
// 7. A sample at 100 MPa

// 150 grains (0.75 - 1.0 mm) generated by radius expansion without friction
// in a box of four frictionless walls reaching past the corners, then
// consolidated with friction 0.5 by two servos (lateral and axial, PFC's
// gain, alpha 0.5) to 100 MPa. With the paper's kn = 5e8 a contact would
// overlap by ~70% of a radius at this stress; the grains here are 20x stiffer
// (kn 1e10, ks 5e9, walls alike), so that the overlaps are a few percent.
// Held for 5000 more steps. Measured: the Love-Weber contact stress over the
// box between the walls against the target (2%), the overlaps, and the
// energy against its initial value plus the walls' work.
TEST(HardCase, SampleConsolidatedTo100MPa) {
    const auto t0 = std::chrono::steady_clock::now();
    Material grain = paper_material();
    grain["kn"] = 1e10, grain["ks"] = 5e9;
    Material wall = grain;
    wall["friction"] = 0.0;
    const std::size_t count = 150;
    const double rmin = 0.75e-3, rmax = 1e-3, target = 100e6;
    const double side = std::sqrt(double(count) * mean_disk_area(rmin, rmax) / 0.8);
    const Rect box0{0.0, 0.0, side, side};
    SceneSettings set;
    set.local_damping = 0.7;
    Scene s(guarded(set, box0, rmax));
    Material frictionless = grain;
    frictionless["friction"] = 0.0;
    s.add_material(frictionless);
    s.add_material(wall);
    const BoxWalls walls = add_ccw_box(s, box0, 0.25 * side, 1, 1, 1, 1);
    const double growth = std::sqrt(0.8 / 0.45);
    FillDef f;
    f.xmax = f.ymax = side;
    f.count = count, f.rmin = rmin / growth, f.rmax = rmax / growth, f.seed = 71;
    fill_disks(s, f);
    for (int k = 0; k < 20; ++k) {
        s.scale_radii(std::pow(growth, 1.0 / 20.0));
        s.step(500);
    }
    s.step(5000);
    s.set_material(0, grain);
    s.set_track_energy(true);
    ServoDef lateral, axial;
    lateral.walls = {walls.left, walls.right}, lateral.span = std::make_pair(walls.bottom, walls.top);
    axial.walls = {walls.bottom, walls.top}, axial.span = std::make_pair(walls.left, walls.right);
    for (ServoDef* d : {&lateral, &axial}) d->target = target, d->alpha = 0.5, d->max_speed = 0.2, d->hold = 500;
    const std::uint32_t sx = s.add_servo(lateral), sy = s.add_servo(axial);
    s.step(1);
    const double e0 = s.energy().initial_stored;
    const std::uint64_t start = s.steps();
    Watch w;
    std::uint64_t converged_at = 0;
    while (s.steps() < start + 300000) {
        s.step(100);
        w.sample(s, current_box(s, walls), e0 + s.energy().supplied());
        if (w.non_finite + w.outside) break;
        if (s.servo(sx).converged() && s.servo(sy).converged()) {
            converged_at = s.steps();
            break;
        }
    }
    ASSERT_GT(converged_at, 0u) << "servo errors " << s.servo(sx).error() << ", " << s.servo(sy).error();
    double worst_error = 0.0;
    for (int c = 0; c < 50; ++c) {
        s.step(100);
        w.sample(s, current_box(s, walls), e0 + s.energy().supplied());
        worst_error = std::max({worst_error, std::fabs(s.servo(sx).error()), std::fabs(s.servo(sy).error())});
    }
    const Rect b = current_box(s, walls);
    const double area = (b.xmax - b.xmin) * (b.ymax - b.ymin);
    const StressTensor st = contact_stress(s, area);
    double mean_overlap = 0.0, largest = 0.0;
    std::size_t n = 0;
    for (const RefContact& c : brute_force_contacts(s)) {
        if (c.b < 0) continue;
        const double r = std::min(body(s, c.a).r, body(s, std::uint32_t(c.b)).r);
        mean_overlap += c.overlap / r, largest = std::max(largest, c.overlap / r), ++n;
    }
    mean_overlap /= double(n);
    const EnergyLedger& e = s.energy();
    std::printf("%zu grains at 100 MPa: converged at step %llu (%llu servo steps), then 5000 steps with the "
                "servo error below %.3g; box %.5g x %.5g m (from %.5g), porosity %.4f; %zu grain contacts, overlap "
                "mean %.4f r, largest %.4f r; contact stress xx %.6g, yy %.6g, xy %.4g, yx %.4g Pa; servo stresses %.6g, "
                "%.6g Pa; kinetic now %.3g J, imbalance %.3g J of %.4g J supplied\n",
                count, static_cast<unsigned long long>(converged_at),
                static_cast<unsigned long long>(converged_at - start), worst_error, b.xmax - b.xmin, b.ymax - b.ymin,
                side, 1.0 - s.solid_area() / area, n, mean_overlap, largest, st.xx, st.yy, st.xy, st.yx,
                s.servo(sx).stress, s.servo(sy).stress, e.kinetic, e.imbalance(), e.supplied());
    print_case("7 sample at 100 MPa", w, s, seconds_since(t0));
    report("contact stress xx / target", st.xx / target, 1.0, 2e-2);
    report("contact stress yy / target", st.yy / target, 1.0, 2e-2);
    expect_clean(w, "100 MPa");
    EXPECT_LT(w.ke_ratio, 1.0);
    EXPECT_LT(w.stored_ratio, 1.0 + 1e-4);   // as in case 3
    EXPECT_LT(worst_error, 5e-3);   // held
    EXPECT_NEAR(st.xx / target, 1.0, 2e-2);
    EXPECT_NEAR(st.yy / target, 1.0, 2e-2);
    // Frictionless walls carry no shear, but their centres of pressure need not
    // face each other: xy ~ 2% here, the same as yx (moment balance at rest).
    EXPECT_LT(std::fabs(st.xy - st.yx), 1e-3 * target);
    EXPECT_GT(mean_overlap, 0.01);   // a few percent: the hard part
    EXPECT_LT(largest, 0.5);
}

// ---------------------------------------------------------------------------
// 8. A very polydisperse packing (radius ratio 10)

// 200 disks with radii uniform in 0.1 - 1.0 mm (masses over a range of 100)
// poured under gravity into a 24 mm box (solid fraction 0.4), frictional
// (mu 0.5) with a viscous ratio of 0.2, for 3e5 steps at the automatic step,
// whose bound the smallest disks set (their contact frequencies are 10x the
// largest disks'). The skin is 0.2 x the mean radius, about the smallest
// diameter. Bounds: the stored energy never exceeds its initial value
// (potential from the floor), the kinetic energy never exceeds the potential
// energy released so far; no escape.
TEST(HardCase, VeryPolydispersePackingStaysBounded) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::size_t count = 200;
    const double rmin = 0.1e-3, rmax = 1.0e-3;
    const double side = std::sqrt(double(count) * mean_disk_area(rmin, rmax) / 0.4);   // 24 mm
    const Rect box{0.0, 0.0, side, side};
    SceneSettings set;
    set.gravity = {0.0, -kG};
    set.track_energy = true;
    Scene s(guarded(set, box, rmax));
    Material grain = paper_material();
    grain["damping_ratio"] = 0.2;
    s.add_material(grain);
    add_ccw_box(s, box, 2.0 * rmax, 0, 0, 0, 0);
    FillDef f;
    f.xmax = f.ymax = side;
    f.count = count, f.rmin = rmin, f.rmax = rmax, f.seed = 81;
    fill_disks(s, f);
    s.step(1);
    const double e0 = s.energy().initial_stored, pe0 = s.energy().gravity_potential;
    Watch w;
    double worst_excess = -INFINITY;
    const int chunks = 300;
    for (int c = 0; c < chunks; ++c) {
        s.step(1000);
        w.sample(s, box, e0);
        worst_excess = std::max(worst_excess, (s.energy().kinetic - (pe0 - s.energy().gravity_potential)) / e0);
        if (w.non_finite + w.outside) break;
        if (c % 50 == 49)
            std::printf("  step %llu: kinetic %.4g J, %zu contacts, dt %.4g s\n",
                        static_cast<unsigned long long>(s.steps()), s.energy().kinetic, s.contact_count(), s.dt());
    }
    double r_lo = INFINITY, r_hi = 0.0;
    for (const DiskKin& d : s.disks().kin) r_lo = std::min(r_lo, d.r), r_hi = std::max(r_hi, d.r);
    const StepBound b = s.step_bound();
    const EnergyLedger& e = s.energy();
    const double k = series_k(grain["kn"], grain["kn"]);
    std::printf("%zu disks, radii %.4g - %.4g m (ratio %.1f); dt %.4g s, critical bound %.4g s (limiting body %u, "
                "radius %.3g m); one contact on the smallest / largest disk: 2/sqrt(k/m) = %.4g / %.4g s; skin %.4g "
                "m; %llu pair-list rebuilds; %zu contacts; potential released %.4g J, kinetic now %.3g J, imbalance "
                "%.3g J of %.4g J dissipated\n",
                count, r_lo, r_hi, r_hi / r_lo, s.dt(), b.critical_dt, b.limiting_body,
                s.has_disk(b.limiting_body) ? body(s, b.limiting_body).r : 0.0,
                2.0 / std::sqrt(k / disk_mass(grain.density, r_lo)), 2.0 / std::sqrt(k / disk_mass(grain.density, r_hi)),
                s.skin(), static_cast<unsigned long long>(s.stage_times().rebuilds), s.contact_count(),
                pe0 - e.gravity_potential, e.kinetic, e.imbalance(), e.dissipated());
    print_case("8 polydisperse 0.1 - 1.0 mm, pour", w, s, seconds_since(t0));
    report("largest (kinetic - released potential) / initial stored", worst_excess, 0.0, 0.0);
    expect_clean(w, "polydisperse");
    EXPECT_GT(r_hi / r_lo, 8.0);
    EXPECT_LE(s.dt(), 0.8 * 1.1 * b.critical_dt);
    EXPECT_LT(w.stored_ratio, 1.0 + 1e-9);
    EXPECT_LE(worst_excess, 1e-12);
    EXPECT_GT(s.contact_count(), count);   // a packing formed
    EXPECT_LT(e.kinetic, 1e-2 * (pe0 - e.gravity_potential));
}

// ---------------------------------------------------------------------------
// 9. Above the critical step

// A jammed lattice of 100 frictional disks (overlaps up to 2% of the spacing,
// spins of 10 rad/s) in a box of walls, with the domain guard 2 mm around the
// box, run at a fixed dt of 3x the rigorous critical bound: the leapfrog
// scheme amplifies the fastest modes every step, and the disks burst out of
// the box. The run must stop with a RunError within a bounded number of
// steps, whose message says what ("left the domain" or "non-finite state"),
// names the body and the step, and stepping on must raise again rather than
// go on from the broken state.
//
// (Without a domain nothing stops such a run: contacts are one-sided and the
// shear and rolling springs capped, so the state stays finite while the
// disks fly off at ~900 m/s; measured when this case was written: kinetic
// energy 7.5e-6 J -> 1e5 J in 10 steps, no error in 5000 steps.)
Scene lattice_in_box(double dt) {
    SceneSettings set;
    set.dt = dt;
    LatticeDef def;
    def.nx = def.ny = 10;
    def.overlap = 0.02;
    def.jitter = 0.01;
    def.spin = 10.0;
    const std::vector<DiskDef> disks = lattice_disks(def);
    const Rect box = shrunk(outline(disks), 1e-5);
    return build_scene(guarded(set, box, 2e-3), {paper_material()}, disks, box_walls(box, 2e-3, 0));
}

// The number after `word` in `text`, or -1.
long long number_after(const std::string& text, const std::string& word) {
    const std::size_t at = text.find(word);
    if (at == std::string::npos) return -1;
    return std::atoll(text.c_str() + at + word.size());
}

TEST(HardCase, AboveCriticalStepStopsWithRunErrorNamingBodyAndStep) {
    const auto t0 = std::chrono::steady_clock::now();
    Scene probe = lattice_in_box(0.0);
    const double critical = probe.step_bound().critical_dt;
    Scene s = lattice_in_box(3.0 * critical);
    const std::uint64_t limit = 5000;
    std::string what;
    try {
        while (s.steps() < limit) s.step(1);
    } catch (const RunError& e) {
        what = e.what();
    }
    const std::uint64_t steps_done = s.steps();
    std::size_t finite = 0;
    for (const DiskKin& d : s.disks().kin)
        finite += std::isfinite(d.x) && std::isfinite(d.y) && std::isfinite(d.vx) && std::isfinite(d.vy) &&
                  std::isfinite(d.w);
    bool raised_again = false;
    try {
        s.step(1);
    } catch (const RunError&) {
        raised_again = true;
    }
    std::printf("[hard case] 9 dt = 3 x critical: critical bound %.4g s, dt %.4g s; RunError after %llu steps "
                "(%.3f s): \"%s\"; %zu of %zu disks finite afterwards; stepping on raises again: %s\n",
                critical, s.dt(), static_cast<unsigned long long>(steps_done), seconds_since(t0), what.c_str(),
                finite, s.disks().size(), raised_again ? "yes" : "no");
    ASSERT_FALSE(what.empty()) << "no RunError in " << limit << " steps";
    EXPECT_LT(steps_done, 100u);
    EXPECT_TRUE(what.find("left the domain") != std::string::npos ||
                what.find("non-finite state") != std::string::npos)
        << what;
    // It names the step that produced the bad state and the body.
    const long long step = number_after(what, "step "), id = number_after(what, "body ");
    EXPECT_GE(step, static_cast<long long>(steps_done)) << what;
    EXPECT_LE(step, static_cast<long long>(steps_done) + 1) << what;
    ASSERT_GE(id, 0) << what;
    EXPECT_TRUE(s.has_disk(static_cast<std::uint32_t>(id))) << what;
    EXPECT_TRUE(raised_again);
}

}  // namespace
}  // namespace grainlab::testing
