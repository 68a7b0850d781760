// The scene keeps its own invariants: bindings and tests change it through
// intent methods (set_position, set_fixity, set_wall_motion, servo and
// shear-cell changes, set_material) that do what the change implies, and no
// more: a servo's convergence count restarts, masses follow a density, a
// rebuild comes only where something needs one.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "core/effects.hpp"
#include "core/error.hpp"
#include "scenes.hpp"

namespace grainlab::testing {
namespace {

// Two resting disks far apart and a floor: nothing moves, so no rebuild
// happens unless a change asks for one.
Scene still_scene(double dt) {
    SceneSettings set;
    set.dt = dt;
    Scene s(set);
    Material m;
    m.density = 2000.0;
    s.add_material(m);
    DiskDef d;
    d.radius = 1e-3, d.x = 0.0, d.y = 0.01;
    s.add_disk(d);
    d.x = 0.05;
    s.add_disk(d);
    WallDef w;
    w.a = {-0.1, 0.0}, w.b = {0.1, 0.0};
    s.add_wall(w);
    ServoDef servo;
    servo.walls = {0};
    servo.target = 1e3;
    s.add_servo(servo);
    s.step(1);
    return s;
}

TEST(Intent, ServoChangesRestartItsConvergenceCount) {
    Scene s = still_scene(1e-6);
    s.step(5);
    // No contact on the floor: the measured stress is 0, the error -1 each step.
    ASSERT_DOUBLE_EQ(s.servo(0).max_error, 1.0);
    s.enable_servo(0, false);
    EXPECT_FALSE(s.servo(0).enabled);
    EXPECT_EQ(s.servo(0).max_error, 0.0);
    EXPECT_EQ(s.servo(0).steps_within, 0u);
    s.step(2);
    EXPECT_DOUBLE_EQ(s.servo(0).max_error, 1.0);   // a disabled servo still measures
    s.set_servo_target(0, 2e3);
    EXPECT_EQ(s.servo(0).def.target, 2e3);
    EXPECT_EQ(s.servo(0).max_error, 0.0);
    EXPECT_THROW(s.enable_servo(7, true), InputError);
}

TEST(Intent, SetMaterialRefreshesMassesAndRebuildsOnlyForTheAutomaticStep) {
    for (const double dt : {1e-6, 0.0}) {
        Scene s = still_scene(dt);
        const std::uint64_t rebuilds = s.stage_times().rebuilds;
        const double mass = body(s, 0).m;
        Material m = s.materials().materials[0];
        m.density *= 3.0;
        m["friction"] = 0.0;
        s.set_material(0, m);
        // m = rho pi r^2: the factor 3 exactly (one rounding of the product).
        EXPECT_NEAR(body(s, 0).m, 3.0 * mass, 1e-15 * mass);
        EXPECT_EQ(s.disks().inv_mass[s.disk_row(0)], 1.0 / body(s, 0).m);
        s.step(1);
        // A fixed step needs no rebuild; the automatic one is chosen again from the new material.
        EXPECT_EQ(s.stage_times().rebuilds, rebuilds + (dt > 0 ? 0u : 1u)) << "dt " << dt;
    }
}

TEST(Intent, PositionAndFixityRebuildBeforeTheNextStep) {
    Scene s = still_scene(1e-6);
    const std::uint64_t rebuilds = s.stage_times().rebuilds;
    s.set_position(1, {0.0015, 0.01});   // now overlapping disk 0 by 0.5 mm
    EXPECT_EQ(s.contact_counts().disk_disk, 0u);   // not a candidate pair yet
    s.set_fixity(0, kFixX | kFixY | kFixRotation);
    s.step(1);
    EXPECT_EQ(s.stage_times().rebuilds, rebuilds + 1);
    EXPECT_EQ(s.contact_counts().disk_disk, 1u);
    EXPECT_TRUE(has(s.effects(), kFixity));
    EXPECT_EQ(body(s, 0).x, 0.0);   // held
    EXPECT_GT(body(s, 1).vx, 0.0);  // pushed away from the held disk
    EXPECT_THROW(s.set_position(1, {NAN, 0.0}), InputError);
    EXPECT_THROW(s.set_fixity(0, 99u), InputError);
}

TEST(Intent, WallMotionSetsWhatIsGivenAndNamesABadComponent) {
    Scene s = still_scene(1e-6);
    WallMotion m;
    m.velocity = Vec2{0.0, 0.5};
    s.set_wall_motion(0, m);
    WallMotion turn;
    turn.omega = 0.25;
    turn.pivot = Vec2{0.1, 0.0};
    s.set_wall_motion(0, turn);
    EXPECT_EQ(s.wall(0).velocity.y, 0.5);   // kept: not given the second time
    EXPECT_EQ(s.wall(0).omega, 0.25);
    EXPECT_EQ(s.wall(0).pivot.x, 0.1);
    WallMotion bad;
    bad.velocity = Vec2{0.0, INFINITY};
    try {
        s.set_wall_motion(0, bad);
        FAIL() << "expected an InputError";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("vy must be finite, got inf"), std::string::npos) << e.what();
    }
    EXPECT_EQ(s.wall(0).velocity.y, 0.5);
}

}  // namespace
}  // namespace grainlab::testing
