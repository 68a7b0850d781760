// Bad input is refused with an InputError whose message names the field.
#include <array>
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "core/archive.hpp"
#include "core/error.hpp"
#include "core/state_hash.hpp"
#include "scenes.hpp"

namespace grainlab::testing {
namespace {

template <typename F>
std::string error_of(F&& f) {
    try {
        f();
    } catch (const InputError& e) {
        return e.what();
    }
    return "(no InputError thrown)";
}

#define EXPECT_MENTIONS(message, word) EXPECT_NE((message).find(word), std::string::npos) << (message)

TEST(Validation, NegativeRadiusNamesRadius) {
    Scene s;
    s.add_material(Material{});
    DiskDef d;
    d.radius = -1.0;
    EXPECT_MENTIONS(error_of([&] { s.add_disk(d); }), "radius");
    d.radius = 0.0;
    EXPECT_MENTIONS(error_of([&] { s.add_disk(d); }), "radius");
    EXPECT_EQ(s.disks().size(), 0u);   // nothing half-added
}

TEST(Validation, MaterialFieldsAreNamed) {
    Scene s;
    Material m;
    m["kn"] = 0.0;
    EXPECT_MENTIONS(error_of([&] { s.add_material(m); }), "kn");
    m = Material{};
    m["friction"] = -0.1;
    EXPECT_MENTIONS(error_of([&] { s.add_material(m); }), "friction");
    EXPECT_EQ(s.materials().size(), 0u);
}

// Contact models: an unknown model or parameter names what is wrong and lists
// what there is; each declared check is applied; one model per scene.
TEST(Validation, ContactModelErrorsListTheValidNames) {
    Scene s;
    Material m;
    m.model = "no_such_model";
    const std::string unknown = error_of([&] { s.add_material(m, "scene:material"); });
    EXPECT_MENTIONS(unknown, "scene:material");
    EXPECT_MENTIONS(unknown, "no_such_model");
    for (const ContactModel* model : contact_models()) EXPECT_MENTIONS(unknown, model->name);
    Material linear;
    const std::string param = error_of([&] { linear["young"] = 1e9; });
    EXPECT_MENTIONS(param, "young");
    for (const ParamSpec& p : linear.contact_model().params) EXPECT_MENTIONS(param, p.name);
    // Every declared check: a value outside it is refused, naming the parameter and the rule.
    for (const ParamSpec& p : linear.contact_model().params) {
        Material bad;
        bad[p.name] = p.check == Check::kFraction ? 1.0 : -1.0;
        const std::string e = error_of([&] { s.add_material(bad); });
        EXPECT_MENTIONS(e, p.name);
        EXPECT_MENTIONS(e, describe(p.check));
    }
    EXPECT_EQ(s.materials().size(), 0u);
}

// A checkpoint from before the contact models (no model name, the per-pair
// normal force absent) loads as the linear model with its 6 values, and steps
// on to the same state as the scene it was saved from.
TEST(Validation, CheckpointWithoutModelNameLoadsAsLinear) {
    Scene s;
    Material m;
    m["kn"] = 1e6, m["friction"] = 0.3;
    s.add_material(m);
    DiskDef d;
    d.radius = 1e-3;
    s.add_disk(d);
    d.x = 1.9e-3;
    s.add_disk(d);
    s.step(3);
    Archive a = save_scene(s);
    a.texts.erase("materials.0.model");
    a.blobs.erase("disk_pairs.normal");
    a.blobs.erase("wall_pairs.normal");
    std::unique_ptr<Scene> old = load_scene(a);
    EXPECT_EQ(old->materials().materials[0].model, "linear");
    EXPECT_EQ(old->materials().materials[0]["kn"], 1e6);
    EXPECT_EQ(old->materials().materials[0]["friction"], 0.3);
    s.step(5);
    old->step(5);
    EXPECT_EQ(state_hash(*old), state_hash(s));
}

TEST(Validation, RemovedBodyIdSaysWasRemoved) {
    Scene s;
    s.add_material(Material{});
    DiskDef d;
    d.radius = 1e-3;
    const auto a = s.add_disk(d);
    d.x = 1.0;
    const auto b = s.add_disk(d);
    s.remove_disk(a);
    EXPECT_FALSE(s.has_disk(a));
    EXPECT_MENTIONS(error_of([&] { s.disk_row(a); }), "was removed");
    EXPECT_MENTIONS(error_of([&] { s.remove_disk(a); }), "was removed");
    // The other body is still reachable, now in row 0.
    EXPECT_EQ(s.disk_row(b), 0u);
    EXPECT_EQ(s.disks().kin[0].x, 1.0);
}

// A vector or a range is checked component by component: the error names the
// component that is wrong and gives its own value (it used to name "velocity"
// with the value of vx whichever component was NaN).
TEST(Validation, CompoundFieldsNameEachComponentWithItsValue) {
    const double nan = std::nan("");
    Scene s;
    s.add_material(Material{});
    DiskDef d;
    d.radius = 1e-3;
    d.vx = 0.25, d.vy = nan;
    EXPECT_MENTIONS(error_of([&] { s.add_disk(d); }), "disk: vy must be finite, got nan");
    d.vy = 0.0, d.omega = INFINITY;
    EXPECT_MENTIONS(error_of([&] { s.add_disk(d); }), "disk: omega must be finite, got inf");
    d.omega = 0.0, d.y = -INFINITY;
    EXPECT_MENTIONS(error_of([&] { s.add_disk(d); }), "disk: y must be finite, got -inf");
    WallDef w;
    w.a = {0.0, 0.0}, w.b = {1.0, nan};
    EXPECT_MENTIONS(error_of([&] { s.add_wall(w); }), "wall: to y must be finite, got nan");
    SceneSettings set;
    set.gravity = {-9.81, nan};
    EXPECT_MENTIONS(error_of([&] { validate(set, "scene"); }), "scene: gravity y must be finite, got nan");
    set.gravity = {};
    set.domain = std::array<double, 4>{0.0, 0.0, 1.0, -2.0};
    EXPECT_MENTIONS(error_of([&] { validate(set, "scene"); }), "domain ymax must be > ymin = 0, got -2");
    EXPECT_MENTIONS(error_of([&] { s.set_applied_load(0, {0.0, 0.0}, nan); }), "disk:apply: torque must be finite, got nan");
    EXPECT_EQ(s.disks().size(), 0u);
    EXPECT_EQ(s.walls().size(), 0u);
}

}  // namespace
}  // namespace grainlab::testing
