// Runs are reproducible bit for bit: the same scene stepped twice hashes the
// same, however the steps are batched; a perturbation of one coordinate by 1e-12 m changes the hash.
#include <gtest/gtest.h>

#include "core/state_hash.hpp"
#include "scenes.hpp"

namespace grainlab::testing {
namespace {

// Every effect on: friction, viscous and local damping, gravity, a moving wall.
Scene busy_scene(double perturbation, int chunk = 3000) {
    SceneSettings set;
    set.gravity = {0.0, -9.81};
    set.local_damping = 0.3;
    set.track_energy = true;
    Material disk;
    disk["damping_ratio"] = 0.1;
    Scene s = gas_box(set, disk, Material{}, 200, 1.0, 21);
    shift_row(s, s.disk_row(7), {perturbation, 0.0});
    s.set_wall_motion(3, wall_velocity({0.0, -0.2}));
    for (int n = 0; n < 3000; n += chunk) s.step(static_cast<std::uint64_t>(chunk));
    return s;
}

TEST(Determinism, SameSceneSameBitsPerturbedSceneDiffers) {
    const Scene a = busy_scene(0.0), b = busy_scene(0.0), c = busy_scene(1e-12);
    ASSERT_GT(a.energy().friction, 0.0);   // there were frictional contacts
    // Equal hashes of the full state (bit patterns), and spot checks of the bits.
    EXPECT_EQ(state_hash(a), state_hash(b));
    EXPECT_EQ(body(a, 50).x, body(b, 50).x);
    EXPECT_EQ(a.energy().friction, b.energy().friction);
    EXPECT_NE(state_hash(a), state_hash(c));
    EXPECT_NE(body(a, 7).x, body(c, 7).x);
}

TEST(Determinism, BatchingOfStepsDoesNotChangeTheBits) {
    const std::uint64_t whole = state_hash(busy_scene(0.0, 3000));
    EXPECT_EQ(whole, state_hash(busy_scene(0.0, 1)));
    EXPECT_EQ(whole, state_hash(busy_scene(0.0, 250)));
}

}  // namespace
}  // namespace grainlab::testing
