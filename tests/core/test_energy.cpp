// Energy: conservation in an undamped frictionless box, and the closure of the
// ledger (stored change + dissipated - supplied = 0) when energy is lost to
// friction and damping or supplied by gravity and a moving wall.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "core/random.hpp"
#include "scenes.hpp"

namespace grainlab::testing {
namespace {

Material smooth() {
    Material m;
    m["friction"] = 0.0;
    return m;
}

TEST(Energy, UndampedFrictionlessBoxConservesEnergy) {
    SceneSettings set;
    set.track_energy = true;
    // At the automatic step (safety 0.5, w dt ~ 0.9 per contact, ~3.5 steps per
    // collision) every contact onset and end costs O((w dt)^2) of the pair's
    // energy and the gas heats up: measured and printed, not asserted.
    Scene automatic = gas_box(set, smooth(), smooth(), 300, 1.0, 11);
    automatic.step(1);
    const double dt_auto = automatic.dt();
    automatic.step(20000);
    report("relative energy drift after 2e4 steps at the automatic step (information)",
           automatic.energy().stored() / automatic.energy().initial_stored - 1.0, 0.0, 0.0);
    // The conservation test proper runs at 1/30 of it (w dt ~ 0.03): measured
    // drift over 1e5 steps 1.2e-5 (largest excursion 2.2e-5); at 1/20 of the
    // step drifts of 2e-5 to 5e-5 with excursions up to 9.8e-5, at 1/6 1e-3.
    set.dt = dt_auto / 30.0;
    Scene s = gas_box(set, smooth(), smooth(), 300, 1.0, 11);
    s.step(1);   // the first tracked step sets the reference
    const double e0 = s.energy().initial_stored;
    ASSERT_GT(e0, 0.0);
    double worst = 0.0;
    std::size_t contacts = 0;
    const int chunks = 100, per_chunk = 1000;   // 1e5 steps
    for (int c = 0; c < chunks; ++c) {
        s.step(per_chunk);
        worst = std::max(worst, std::fabs(s.energy().stored() - e0) / e0);
        contacts += s.contact_count();
    }
    const double drift = (s.energy().stored() - e0) / e0;
    std::printf("dt %.4g s (automatic %.4g s), %llu steps, %llu pair-list rebuilds, %.1f contacts on average\n", s.dt(),
                dt_auto, static_cast<unsigned long long>(s.steps()),
                static_cast<unsigned long long>(s.stage_times().rebuilds), double(contacts) / chunks);
    ASSERT_GT(contacts, 1u * chunks);   // a colliding gas (~2500 collisions), not free flight
    report("relative energy drift after 1e5 steps", drift, 0.0, 1e-4);
    report("largest relative energy excursion", worst, 0.0, 1e-4);
    // The spec's bound. Leapfrog with linear springs conserves the ledger's
    // energy exactly; only contact onsets and ends (force kinks) cost O((w dt)^2).
    EXPECT_LT(std::fabs(drift), 1e-4);
    EXPECT_LT(worst, 1e-4);
    EXPECT_EQ(s.energy().dissipated(), 0.0);
    EXPECT_EQ(s.energy().supplied(), 0.0);
}

// The ledger's snapshot against an independent computation:
// kinetic 1/2 m v(n-1/2).v(n+1/2) + 1/2 I w(n-1/2) w(n+1/2), elastic 1/2 k overlap^2
// from the positions at step n (those the step starts from).
TEST(Energy, LedgerSnapshotMatchesIndependentSums) {
    SceneSettings set;
    set.track_energy = true;
    Scene s = gas_box(set, smooth(), smooth(), 300, 1.0, 12);
    // A snapshot with contacts in it: in a dilute gas that depends on the
    // build's arithmetic (the sanitizer build has none at step 3000), so step on
    // until there are some.
    s.step(3000);
    for (int tries = 0; tries < 1000 && brute_force_contacts(s).size() < 3; ++tries) s.step(10);
    const std::vector<DiskKin> before = s.disks().kin;   // by row; matched by id below
    const std::vector<std::uint32_t> before_ids = s.disks().id;
    double elastic = 0.0;
    for (const RefContact& c : brute_force_contacts(s)) elastic += 0.5 * c.kn * c.overlap * c.overlap;
    ASSERT_GT(elastic, 0.0);
    s.step(1);
    double kinetic = 0.0;
    for (std::size_t k = 0; k < before.size(); ++k) {
        const DiskKin &a = before[k], &b = body(s, before_ids[k]);
        kinetic += 0.5 * a.m * (a.vx * b.vx + a.vy * b.vy) + 0.5 * (0.5 * a.m * a.r * a.r) * a.w * b.w;
    }
    report("ledger kinetic / independent", s.energy().kinetic / kinetic, 1.0, 1e-12);
    report("ledger elastic / independent", s.energy().elastic / elastic, 1.0, 1e-9);
    // Sums of a few hundred positive terms: round-off ~1e-15.
    EXPECT_NEAR(s.energy().kinetic / kinetic, 1.0, 1e-12);
    // Overlaps ~1e-6 m from centres ~1e-2 m lose ~1e-10 to cancellation.
    EXPECT_NEAR(s.energy().elastic / elastic, 1.0, 1e-9);
}

void print_ledger(const EnergyLedger& e) {
    std::printf("stored %.6g -> %.6g; friction %.6g, local damping %.6g, viscous %.6g, wall work %.6g, "
                "boundary work %.6g; imbalance %.4g\n",
                e.initial_stored, e.stored(), e.friction, e.local_damping, e.viscous_damping, e.wall_work,
                e.boundary_work, e.imbalance());
}

// Oblique collisions of two spinning frictional disks, one at a time: stick,
// slip and the normal rotating during contact. The ledger's friction loss must
// match the energy that went missing, to the scheme's O((w dt)^2).
TEST(Energy, FrictionalCollisionsCloseTheLedger) {
    Material m;   // mu 0.5
    const double r = 1e-3, mass = disk_mass(m.density, r);
    const double omega = std::sqrt(series_k(m["kn"], m["kn"]) / (0.5 * mass));
    Random rng(3);
    double imbalance = 0.0, friction = 0.0, kinetic = 0.0;
    for (int n = 0; n < 40; ++n) {
        SceneSettings set;
        set.track_energy = true;
        set.dt = 0.02 / omega;   // ~160 steps per contact
        Scene s(set);
        s.add_material(m);
        DiskDef a, b;
        a.radius = b.radius = r;
        a.vx = 0.5, b.vx = -0.5;
        a.omega = rng.uniform(-500.0, 500.0), b.omega = rng.uniform(-500.0, 500.0);
        b.y = rng.uniform(0.0, 1.9 * r);   // impact parameter
        b.x = std::sqrt(std::pow(2 * r + 1e-5 + 1e-7 * rng.uniform(), 2) - b.y * b.y);
        s.add_disk(a);
        s.add_disk(b);
        s.step(1500);
        ASSERT_EQ(s.contact_count(), 0u);   // the collision is over
        imbalance += s.energy().imbalance();
        friction += s.energy().friction;
        kinetic += s.energy().initial_stored;
    }
    std::printf("40 collisions: friction took %.4g of %.4g J\n", friction, kinetic);
    ASSERT_GT(friction, 0.02 * kinetic);   // slip took a real share
    report("|imbalance| / friction loss", std::fabs(imbalance) / friction, 0.0, 5e-3);
    // Measured 5e-4 at w dt = 0.02. Booking the slip as cap (|s_trial| - cap) / ks
    // (exact only for steady sliding) left an O(w dt) error: 1.7e-2 at w dt = 0.01.
    EXPECT_LT(std::fabs(imbalance), 5e-3 * friction);
}

double potential(const Scene& s, Vec2 g) {
    double e = 0.0;
    for (const DiskKin& k : s.disks().kin) e -= k.m * (g.x * k.x + g.y * k.y);
    return e;
}

// What the ledger can be held to. Its bookkeeping is exact for the scheme
// (trapezoid work of every force against the leapfrog kinetic energy), so the
// imbalance is the scheme's own energy error, O((w dt)^2) per contact onset and
// end. In a colliding gas at the automatic step that is measured at 3.4% of
// the dissipated energy (gravity, friction, local damping) and 1.3% (moving
// wall, friction, viscous); 0.65% and 0.15% at a third of the step, 0.23% and
// 0.05% at a fifth (dt_safety 0.1).
// So the gas cases run at dt_safety 0.1, and a dense packing with lasting
// contacts is held to 1% at the automatic step.

TEST(Energy, BalanceClosesWithFrictionLocalDampingAndGravity) {
    SceneSettings set;
    set.track_energy = true;
    set.gravity = {0.0, -9.81};
    set.local_damping = 0.1;   // small, so that friction's share is large too
    set.dt_safety = 0.1;
    Scene s = gas_box(set, Material{}, Material{}, 300, 1.0, 13);
    const double pe0 = potential(s, set.gravity);
    s.step(200000);   // the gas collapses to a heap on the floor
    const EnergyLedger& e = s.energy();
    print_ledger(e);
    ASSERT_GT(e.friction, 0.05 * e.dissipated());   // both losses are exercised
    ASSERT_GT(e.local_damping, 0.05 * e.dissipated());
    ASSERT_LT(e.gravity_potential, pe0 - 0.1 * e.dissipated());   // and gravity supplied energy
    EXPECT_NEAR(e.gravity_potential, potential(s, set.gravity), 1e-3 * pe0);   // ledger vs direct sum, one step apart
    const double scale = e.dissipated() + e.supplied();
    report("|imbalance| / (dissipated + supplied)", std::fabs(e.imbalance()) / scale, 0.0, 1e-2);
    EXPECT_LT(std::fabs(e.imbalance()), 1e-2 * scale);   // the spec's 1%
}

TEST(Energy, BalanceClosesWithMovingWallFrictionAndViscousDamping) {
    SceneSettings set;
    set.track_energy = true;
    set.dt_safety = 0.1;
    Material disk;
    disk["damping_ratio"] = 0.2;
    Scene s = gas_box(set, disk, Material{}, 300, 1.0, 14);
    s.step(5000);
    // The top wall (id 3) moves down, compressing the gas.
    s.set_wall_motion(3, wall_velocity({0.0, -0.3}));
    s.step(150000);
    const EnergyLedger& e = s.energy();
    print_ledger(e);
    ASSERT_GT(e.wall_work, 0.1 * e.dissipated());   // the wall does significant work
    ASSERT_GT(e.friction, 0.05 * e.dissipated());
    ASSERT_GT(e.viscous_damping, 0.05 * e.dissipated());
    const double scale = e.dissipated() + e.supplied();
    report("|imbalance| / (dissipated + supplied)", std::fabs(e.imbalance()) / scale, 0.0, 1e-2);
    EXPECT_LT(std::fabs(e.imbalance()), 1e-2 * scale);   // the spec's 1%
}

// A 16 x 16 lattice of jittered disks in a box, at the automatic step, with
// every loss on: gravity, local damping, friction (walls 0.3), viscous damping.
// `driven`: one disk driven through the packing at a held velocity.
Scene lattice_packing(bool driven) {
    SceneSettings set;   // automatic step
    set.track_energy = true;
    set.gravity = {0.0, -9.81};
    set.local_damping = 0.3;
    Material grain;   // mu 0.5
    grain["damping_ratio"] = 0.1;
    Material wall;
    wall["friction"] = 0.3;
    LatticeDef def;
    def.nx = def.ny = 16;
    def.jitter = 0.002;
    def.speed = 0.01;
    auto disks = lattice_disks(def);
    if (driven) disks[120].vx = 0.02, disks[120].vy = 0.0, disks[120].fixity = kFixX | kFixY;
    return build_scene(set, {grain, wall}, disks, box_walls(outline(disks), 2e-3, 1));
}

TEST(Energy, BalanceClosesAtAutomaticStepForCompressedPacking) {
    // One disk driven through the packing at a held velocity: boundary work.
    Scene s = lattice_packing(true);
    s.step(1);
    s.set_wall_motion(3, wall_velocity({0.0, -0.05}));   // the top wall compresses the packing
    s.step(20000);
    const EnergyLedger& e = s.energy();
    print_ledger(e);
    ASSERT_GT(s.contact_count(), 400u);
    ASSERT_GT(e.wall_work, 0.0);
    ASSERT_GT(e.boundary_work, 0.0);
    ASSERT_GT(e.friction, 0.05 * e.dissipated());
    ASSERT_GT(e.local_damping, 1e-3 * e.dissipated());   // all four terms are exercised
    ASSERT_GT(e.viscous_damping, 1e-3 * e.dissipated());
    const double scale = e.dissipated() + e.supplied();
    report("|imbalance| / (dissipated + supplied)", std::fabs(e.imbalance()) / scale, 0.0, 1e-2);
    report("|imbalance| / dissipated", std::fabs(e.imbalance()) / e.dissipated(), 0.0, 1e-2);
    EXPECT_LT(std::fabs(e.imbalance()), 1e-2 * scale);   // the spec's 1%
    // Most of the wall's work is stored elastically; against the losses alone it is still below 1%.
    EXPECT_LT(std::fabs(e.imbalance()), 1e-2 * e.dissipated());
}


// The ledger's imbalance without its end term: after step n the wall work
// holds the first half of the trapezoid of the move made in that step,
// F_n . dx_n / 2, whose second half (F_n+1 . dx_n / 2) comes with the next
// step. That half is booked ahead of the springs and the bodies, so a wall
// that stops removes it from the snapshot: a jump of half a step's work that
// is the snapshot's, not an error of the balance.
double settled_imbalance(const Scene& s) {
    double ahead = 0.0;   // wall work booked for the move not yet finished
    for (const Wall& w : s.walls()) ahead -= dot(w.force, 0.5 * w.last_shift) + w.moment * 0.5 * w.last_turn;
    return s.energy().imbalance() + ahead;
}

// A wall stopped and started again abruptly, between steps (as a protocol
// does): the contacts must see the velocity of the wall's last move, the one
// that brought the geometry where it is, and not the new one for the coming
// step. With the new one, the stop's step left out of every contact on the
// wall the shear displacement of the wall's whole last move (v dt), and the
// ledger booked its work, F v dt, that nobody did (the issue: 32% of the
// stopped phase's dissipation in a 300-disk box). Here the floor of a
// compressed packing slides, stops and starts again under it; each phase is
// held to the spec's 1% of what it dissipated (measured: a few 1e-4 after the
// fix, 41% for the stop before it).
TEST(Energy, BalanceClosesThroughAStopAndStartOfAWall) {
    Scene s = lattice_packing(false);
    s.step(1);
    s.set_wall_motion(3, wall_velocity({0.0, -0.05}));   // the top wall compresses the packing
    s.step(5000);
    s.set_wall_motion(3, wall_velocity({0.0, 0.0}));
    ASSERT_GT(s.contact_count(), 400u);
    const char* names[] = {"floor slides", "floor stopped", "floor started again"};
    const Vec2 velocities[] = {{0.05, 0.0}, {0.0, 0.0}, {0.05, 0.0}};
    for (int phase = 0; phase < 3; ++phase) {
        const double dissipated0 = s.energy().dissipated(), imbalance0 = settled_imbalance(s);
        s.set_wall_motion(2, wall_velocity(velocities[phase]));
        s.step(4000);
        const double dissipated = s.energy().dissipated() - dissipated0;
        const double imbalance = settled_imbalance(s) - imbalance0;
        std::printf("%s: dissipated %.6g J, imbalance %.4g J\n", names[phase], dissipated, imbalance);
        ASSERT_GT(dissipated, 0.0);
        report("|imbalance| / dissipated over the phase", std::fabs(imbalance) / dissipated, 0.0, 1e-2);
        EXPECT_LT(std::fabs(imbalance), 1e-2 * dissipated) << names[phase];
    }
}

}  // namespace
}  // namespace grainlab::testing
