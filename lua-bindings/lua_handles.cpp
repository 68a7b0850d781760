// Methods of the Disk, Wall, Material, Clump, ClumpTemplate and Servo handles
// (the ShearCell's are in lua_shear.cpp): thin wrappers (check, call the core, push).
#include <cmath>

#include "core/error.hpp"
#include "lua-bindings/lua_types.hpp"
#include "lua-bindings/lua_util.hpp"

namespace grainlab::lua {

Session& check_session(lua_State* L, int index, const char* where) {
    auto* box = static_cast<SceneBox*>(check_udata(L, index, kSceneType, where));
    if (!box->session) raise(L, std::string(where) + ": the scene was closed");
    return *box->session;
}

Handle& check_handle(lua_State* L, int index, const char* type, const char* where) {
    index = lua_absindex(L, index);
    auto* h = static_cast<Handle*>(check_udata(L, index, type, where));
    // The handle's scene (its user value) may already be finalized, its Session
    // deleted: Lua runs finalizers in the reverse order of creation, so an
    // object older than the scene can use the handle in its __gc (at lua_close
    // every finalizer runs).
    lua_getiuservalue(L, index, 1);
    const auto* box = static_cast<const SceneBox*>(lua_touserdata(L, -1));
    lua_pop(L, 1);
    if (!box || box->session != h->session) raise(L, std::string(where) + ": the scene was closed");
    return *h;
}

std::uint32_t handle_arg(lua_State* L, int index, const char* type, const Session& s, const std::string& where) {
    const Handle& h = check_handle(L, index, type, where.c_str());
    if (h.session != &s) raise(L, where + " belongs to another scene");
    return h.id;
}

std::uint32_t handle_option(lua_State* L, Options& o, const char* key, const char* type, const Session& s) {
    o.push(key);
    const std::uint32_t id = handle_arg(L, -1, type, s, o.where() + ": " + key);
    lua_pop(L, 1);
    return id;
}

void push_handle(lua_State* L, int scene_index, const char* type, std::uint32_t id) {
    scene_index = lua_absindex(L, scene_index);
    auto* box = static_cast<SceneBox*>(lua_touserdata(L, scene_index));
    auto* h = static_cast<Handle*>(lua_newuserdatauv(L, sizeof(Handle), 1));
    *h = {box->session, id};
    luaL_setmetatable(L, type);
    lua_pushvalue(L, scene_index);
    lua_setiuservalue(L, -2, 1);
}

namespace {

// The disk a handle names, or a Lua error if it was removed.
const DiskKin& disk_view(lua_State* L, const char* where, const Scene** scene = nullptr, std::size_t* row = nullptr) {
    Handle& h = check_handle(L, 1, kDiskType, where);
    const Scene& s = h.session->scene;
    const std::size_t r = s.disk_row(h.id);
    if (scene) *scene = &s;
    if (row) *row = r;
    return s.disks().kin[r];
}

int disk_id(lua_State* L) {
    lua_pushinteger(L, check_handle(L, 1, kDiskType, "disk:id").id);
    return 1;
}

int disk_position(lua_State* L) {
    const DiskKin& d = disk_view(L, "disk:position");
    lua_pushnumber(L, d.x);
    lua_pushnumber(L, d.y);
    return 2;
}

int disk_velocity(lua_State* L) {
    const DiskKin& d = disk_view(L, "disk:velocity");
    lua_pushnumber(L, d.vx);
    lua_pushnumber(L, d.vy);
    return 2;
}

int disk_omega(lua_State* L) {
    lua_pushnumber(L, disk_view(L, "disk:omega").w);
    return 1;
}

int disk_radius(lua_State* L) {
    lua_pushnumber(L, disk_view(L, "disk:radius").r);
    return 1;
}

int disk_mass(lua_State* L) {
    lua_pushnumber(L, disk_view(L, "disk:mass").m);
    return 1;
}

int disk_angle(lua_State* L) {
    const Scene* s = nullptr;
    std::size_t row = 0;
    disk_view(L, "disk:angle", &s, &row);
    lua_pushnumber(L, s->disks().angle[row]);
    return 1;
}

double finite_arg(lua_State* L, int index, const char* where, const char* what) {
    const double v = luaL_checknumber(L, index);
    if (!std::isfinite(v)) raise(L, std::string(where) + ": " + what + " must be finite");
    return v;
}

int disk_set_velocity(lua_State* L) {
    const double vx = finite_arg(L, 2, "disk:set_velocity", "vx");
    const double vy = finite_arg(L, 3, "disk:set_velocity", "vy");
    Handle& h = check_handle(L, 1, kDiskType, "disk:set_velocity");
    h.session->scene.set_velocity(h.id, {vx, vy});
    return 0;
}

int disk_set_omega(lua_State* L) {
    const double w = finite_arg(L, 2, "disk:set_omega", "omega");
    Handle& h = check_handle(L, 1, kDiskType, "disk:set_omega");
    h.session->scene.set_omega(h.id, w);
    return 0;
}

int disk_set_position(lua_State* L) {
    const double x = finite_arg(L, 2, "disk:set_position", "x");
    const double y = finite_arg(L, 3, "disk:set_position", "y");
    Handle& h = check_handle(L, 1, kDiskType, "disk:set_position");
    h.session->scene.set_position(h.id, {x, y});
    return 0;
}

// disk:fix{x = true, y = false, rotation = true}: hold those degrees of freedom.
int disk_fix(lua_State* L) {
    const std::uint32_t f = read_fixity(L, 2, "disk:fix");
    Handle& h = check_handle(L, 1, kDiskType, "disk:fix");
    h.session->scene.set_fixity(h.id, f);
    return 0;
}

// disk:apply{fx = 0, fy = 0, torque = 0}: a constant load added every step.
int disk_apply(lua_State* L) {
    Options o(L, 2, "disk:apply");
    const Vec2 f{o.number("fx", 0.0), o.number("fy", 0.0)};
    const double t = o.number("torque", 0.0);
    o.done();
    Handle& h = check_handle(L, 1, kDiskType, "disk:apply");
    h.session->scene.set_applied_load(h.id, f, t);
    return 0;
}

int disk_remove(lua_State* L) {
    Handle& h = check_handle(L, 1, kDiskType, "disk:remove");
    if (h.session->runner.running()) raise(L, "disk:remove: bodies cannot be removed while the scene runs");
    h.session->scene.remove_disk(h.id);
    return 0;
}

int disk_exists(lua_State* L) {
    Handle& h = check_handle(L, 1, kDiskType, "disk:exists");
    lua_pushboolean(L, h.session->scene.has_disk(h.id));
    return 1;
}

int disk_tostring(lua_State* L) {
    Handle& h = check_handle(L, 1, kDiskType, "disk");
    lua_pushfstring(L, "grainlab.Disk(%d)", int(h.id));
    return 1;
}

const Wall& wall(lua_State* L, const char* where) {
    Handle& h = check_handle(L, 1, kWallType, where);
    return h.session->scene.wall(h.id);
}

int wall_id(lua_State* L) {
    lua_pushinteger(L, check_handle(L, 1, kWallType, "wall:id").id);
    return 1;
}

// wall:ends() -> ax, ay, bx, by: a point comes back as its coordinates, as d:position() does.
int wall_ends(lua_State* L) {
    const Wall& w = wall(L, "wall:ends");
    for (const double v : {w.a.x, w.a.y, w.b.x, w.b.y}) lua_pushnumber(L, v);
    return 4;
}

int wall_force(lua_State* L) {
    const Wall& w = wall(L, "wall:force");
    lua_pushnumber(L, w.force.x);
    lua_pushnumber(L, w.force.y);
    return 2;
}

int wall_moment(lua_State* L) {
    lua_pushnumber(L, wall(L, "wall:moment").moment);
    return 1;
}

int wall_velocity(lua_State* L) {
    const Wall& w = wall(L, "wall:velocity");
    lua_pushnumber(L, w.velocity.x);
    lua_pushnumber(L, w.velocity.y);
    return 2;
}

int wall_set_velocity(lua_State* L) {
    const double vx = finite_arg(L, 2, "wall:set_velocity", "vx");
    const double vy = finite_arg(L, 3, "wall:set_velocity", "vy");
    Handle& h = check_handle(L, 1, kWallType, "wall:set_velocity");
    WallMotion m;
    m.velocity = Vec2{vx, vy};
    h.session->scene.set_wall_motion(h.id, m);
    return 0;
}

// wall:set_omega(w [, {px, py}]): angular velocity about the pivot (moved if given).
int wall_set_omega(lua_State* L) {
    const double w = finite_arg(L, 2, "wall:set_omega", "omega");
    WallMotion m;
    m.omega = w;
    if (!lua_isnoneornil(L, 3)) m.pivot = to_vec2(L, 3, "wall:set_omega: pivot");
    Handle& h = check_handle(L, 1, kWallType, "wall:set_omega");
    h.session->scene.set_wall_motion(h.id, m);
    return 0;
}

int wall_tostring(lua_State* L) {
    Handle& h = check_handle(L, 1, kWallType, "wall");
    lua_pushfstring(L, "grainlab.Wall(%d)", int(h.id));
    return 1;
}

const ClumpStore& clump_view(lua_State* L, const char* where, std::size_t& index) {
    Handle& h = check_handle(L, 1, kClumpType, where);
    index = h.session->scene.clump_index(h.id);
    return h.session->scene.clumps();
}

int clump_id(lua_State* L) {
    lua_pushinteger(L, check_handle(L, 1, kClumpType, "clump:id").id);
    return 1;
}

int clump_position(lua_State* L) {
    std::size_t k = 0;
    const ClumpStore& c = clump_view(L, "clump:position", k);
    lua_pushnumber(L, c.pos[k].x);
    lua_pushnumber(L, c.pos[k].y);
    return 2;
}

int clump_velocity(lua_State* L) {
    std::size_t k = 0;
    const ClumpStore& c = clump_view(L, "clump:velocity", k);
    lua_pushnumber(L, c.vel[k].x);
    lua_pushnumber(L, c.vel[k].y);
    return 2;
}

int clump_omega(lua_State* L) {
    std::size_t k = 0;
    lua_pushnumber(L, clump_view(L, "clump:omega", k).w[k]);
    return 1;
}

int clump_angle(lua_State* L) {
    std::size_t k = 0;
    lua_pushnumber(L, clump_view(L, "clump:angle", k).angle[k]);
    return 1;
}

int clump_mass(lua_State* L) {
    std::size_t k = 0;
    lua_pushnumber(L, clump_view(L, "clump:mass", k).mass[k]);
    return 1;
}

int clump_inertia(lua_State* L) {
    std::size_t k = 0;
    lua_pushnumber(L, clump_view(L, "clump:inertia", k).inertia[k]);
    return 1;
}

// clump:members() -> {{x =, y =, radius =}, ...}: the member disks now (#: their count).
int clump_members(lua_State* L) {
    std::size_t k = 0;
    const ClumpStore& c = clump_view(L, "clump:members", k);
    const DiskStore& d = check_handle(L, 1, kClumpType, "clump:members").session->scene.disks();
    lua_createtable(L, int(c.first[k + 1] - c.first[k]), 0);
    for (std::uint32_t m = c.first[k]; m < c.first[k + 1]; ++m) {
        const DiskKin& q = d.kin[c.member_row[m]];
        lua_createtable(L, 0, 3);
        set_number(L, "x", q.x);
        set_number(L, "y", q.y);
        set_number(L, "radius", q.r);
        lua_rawseti(L, -2, lua_Integer(m - c.first[k] + 1));
    }
    return 1;
}

// clump:set_velocity(vx, vy [, omega])
int clump_set_velocity(lua_State* L) {
    const double vx = finite_arg(L, 2, "clump:set_velocity", "vx");
    const double vy = finite_arg(L, 3, "clump:set_velocity", "vy");
    Handle& h = check_handle(L, 1, kClumpType, "clump:set_velocity");
    const std::size_t k = h.session->scene.clump_index(h.id);
    const double w = lua_isnoneornil(L, 4) ? h.session->scene.clumps().w[k] : finite_arg(L, 4, "clump:set_velocity", "omega");
    h.session->scene.set_clump_velocity(h.id, {vx, vy}, w);
    return 0;
}

int clump_apply(lua_State* L) {
    Options o(L, 2, "clump:apply");
    const Vec2 f{o.number("fx", 0.0), o.number("fy", 0.0)};
    const double t = o.number("torque", 0.0);
    o.done();
    Handle& h = check_handle(L, 1, kClumpType, "clump:apply");
    h.session->scene.set_applied_load(h.id, f, t);
    return 0;
}

int clump_tostring(lua_State* L) {
    Handle& h = check_handle(L, 1, kClumpType, "clump");
    lua_pushfstring(L, "grainlab.Clump(%d)", int(h.id));
    return 1;
}

int template_properties(lua_State* L) {
    Handle& h = check_handle(L, 1, kTemplateType, "template:properties");
    const ClumpTemplate& t = h.session->scene.clump_templates().at(h.id);
    lua_createtable(L, 0, 4);
    set_number(L, "area", t.area);
    set_number(L, "polar_moment", t.polar_moment);
    set_number(L, "equal_area_radius", t.equal_area_radius);
    lua_pushinteger(L, lua_Integer(t.members.size()));
    lua_setfield(L, -2, "members");
    return 1;
}

const Servo& servo(lua_State* L, const char* where) {
    Handle& h = check_handle(L, 1, kServoType, where);
    return h.session->scene.servo(h.id);
}

int servo_stress(lua_State* L) {
    lua_pushnumber(L, servo(L, "servo:stress").stress);
    return 1;
}

int servo_target(lua_State* L) {
    lua_pushnumber(L, servo(L, "servo:target").def.target);
    return 1;
}

int servo_set_stress(lua_State* L) {
    const double v = finite_arg(L, 2, "servo:set_stress", "stress");
    Handle& h = check_handle(L, 1, kServoType, "servo:set_stress");
    h.session->scene.set_servo_target(h.id, v);
    return 0;
}

// servo:set{stress =, max_speed =, alpha =, tolerance =, hold =, enabled =, mean =}:
// the fields given change, the others stay; convergence is counted anew.
int servo_set(lua_State* L) {
    Handle& h = check_handle(L, 1, kServoType, "servo:set");
    Options o(L, 2, "servo:set");
    ServoChange c;
    if (o.has("stress")) c.target = o.number("stress");
    if (o.has("alpha")) c.alpha = o.number("alpha");
    if (o.has("max_speed")) c.max_speed = o.number("max_speed");
    if (o.has("tolerance")) c.tolerance = o.number("tolerance");
    if (o.has("hold")) {
        const std::int64_t hold = o.integer("hold");
        require(hold > 0, "servo:set", "hold", "> 0", hold);
        c.hold = std::uint64_t(hold);
    }
    if (o.has("enabled")) c.enabled = o.boolean("enabled", true);
    if (o.has("mean")) c.mean = o.boolean("mean", false);
    o.done();
    h.session->scene.change_servo(h.id, c);
    return 0;
}

// servo:get() -> {stress =, alpha =, max_speed =, tolerance =, hold =, enabled =, mean =}: the settings
// (stress is the target), what servo:set takes.
int servo_get(lua_State* L) {
    const Servo& s = servo(L, "servo:get");
    lua_createtable(L, 0, 6);
    const std::pair<const char*, double> fields[] = {{"stress", s.def.target},
                                                     {"alpha", s.def.alpha},
                                                     {"max_speed", s.def.max_speed},
                                                     {"tolerance", s.def.tolerance}};
    for (const auto& [k, v] : fields) {
        lua_pushnumber(L, v);
        lua_setfield(L, -2, k);
    }
    lua_pushinteger(L, lua_Integer(s.def.hold));
    lua_setfield(L, -2, "hold");
    lua_pushboolean(L, s.enabled);
    lua_setfield(L, -2, "enabled");
    lua_pushboolean(L, s.def.mean);
    lua_setfield(L, -2, "mean");
    return 1;
}

// servo:wall_stresses() -> {sigma_1, ...}: each wall's measured stress at the last step.
int servo_wall_stresses(lua_State* L) {
    const Servo& s = servo(L, "servo:wall_stresses");
    lua_createtable(L, int(s.wall_stress.size()), 0);
    for (std::size_t k = 0; k < s.wall_stress.size(); ++k) {
        lua_pushnumber(L, s.wall_stress[k]);
        lua_rawseti(L, -2, lua_Integer(k + 1));
    }
    return 1;
}

// servo:max_error(): the largest relative error of the mean stress over every
// step since the servo was created or last changed (servo:set, set_stress, enable).
int servo_max_error(lua_State* L) {
    lua_pushnumber(L, servo(L, "servo:max_error").max_error);
    return 1;
}

int servo_max_wall_error(lua_State* L) {
    lua_pushnumber(L, servo(L, "servo:max_wall_error").max_wall_error());
    return 1;
}

int servo_converged(lua_State* L) {
    lua_pushboolean(L, servo(L, "servo:converged").converged());
    return 1;
}

// servo:enable(false) stops driving the walls (they keep their velocity); it still measures.
int servo_enable(lua_State* L) {
    luaL_checktype(L, 2, LUA_TBOOLEAN);
    Handle& h = check_handle(L, 1, kServoType, "servo:enable");
    h.session->scene.enable_servo(h.id, lua_toboolean(L, 2) != 0);
    return 0;
}

int servo_error(lua_State* L) {
    lua_pushnumber(L, servo(L, "servo:error").error());
    return 1;
}

// material:set{friction = 0, ...}: change some properties of a material (e.g.
// switch friction off to relax a sample); the rest stay as they are.
int material_set(lua_State* L) {
    Handle& h = check_handle(L, 1, kMaterialType, "material:set");
    Scene& scene = h.session->scene;
    Material m = scene.materials().materials.at(h.id);
    Options o(L, 2, "material:set");
    read_material(o, m);
    o.done();
    scene.set_material(h.id, m);
    return 0;
}

int material_get(lua_State* L) {
    Handle& h = check_handle(L, 1, kMaterialType, "material:get");
    const Material& m = h.session->scene.materials().materials.at(h.id);
    const ContactModel& model = m.contact_model();
    lua_createtable(L, 0, int(model.params.size()) + 2);
    lua_pushstring(L, m.model.c_str());
    lua_setfield(L, -2, "model");
    lua_pushnumber(L, m.density);
    lua_setfield(L, -2, "density");
    for (const ParamSpec& p : model.params) {
        lua_pushnumber(L, m[p.name]);
        lua_setfield(L, -2, p.name);
    }
    return 1;
}

int material_id(lua_State* L) {
    lua_pushinteger(L, check_handle(L, 1, kMaterialType, "material:id").id);
    return 1;
}

void add_tostring(lua_State* L, const char* type, lua_CFunction f) {
    luaL_getmetatable(L, type);
    lua_pushcfunction(L, f);
    lua_setfield(L, -2, "__tostring");
    lua_pop(L, 1);
}

}  // namespace

void register_handles(lua_State* L) {
    const luaL_Reg disk_methods[] = {{"id", guarded<disk_id>},
                                     {"position", guarded<disk_position>},
                                     {"velocity", guarded<disk_velocity>},
                                     {"omega", guarded<disk_omega>},
                                     {"radius", guarded<disk_radius>},
                                     {"mass", guarded<disk_mass>},
                                     {"angle", guarded<disk_angle>},
                                     {"set_velocity", guarded<disk_set_velocity>},
                                     {"set_omega", guarded<disk_set_omega>},
                                     {"set_position", guarded<disk_set_position>},
                                     {"fix", guarded<disk_fix>},
                                     {"apply", guarded<disk_apply>},
                                     {"remove", guarded<disk_remove>},
                                     {"exists", guarded<disk_exists>},
                                     {nullptr, nullptr}};
    new_metatable(L, kDiskType, disk_methods);
    add_tostring(L, kDiskType, guarded<disk_tostring>);
    const luaL_Reg wall_methods[] = {{"id", guarded<wall_id>},
                                     {"ends", guarded<wall_ends>},
                                     {"force", guarded<wall_force>},
                                     {"moment", guarded<wall_moment>},
                                     {"velocity", guarded<wall_velocity>},
                                     {"set_velocity", guarded<wall_set_velocity>},
                                     {"set_omega", guarded<wall_set_omega>},
                                     {nullptr, nullptr}};
    new_metatable(L, kWallType, wall_methods);
    add_tostring(L, kWallType, guarded<wall_tostring>);
    const luaL_Reg material_methods[] = {{"id", guarded<material_id>},
                                         {"set", guarded<material_set>},
                                         {"get", guarded<material_get>},
                                         {nullptr, nullptr}};
    new_metatable(L, kMaterialType, material_methods);
    const luaL_Reg clump_methods[] = {{"id", guarded<clump_id>},
                                      {"position", guarded<clump_position>},
                                      {"velocity", guarded<clump_velocity>},
                                      {"omega", guarded<clump_omega>},
                                      {"angle", guarded<clump_angle>},
                                      {"mass", guarded<clump_mass>},
                                      {"inertia", guarded<clump_inertia>},
                                      {"members", guarded<clump_members>},
                                      {"set_velocity", guarded<clump_set_velocity>},
                                      {"apply", guarded<clump_apply>},
                                      {nullptr, nullptr}};
    new_metatable(L, kClumpType, clump_methods);
    add_tostring(L, kClumpType, guarded<clump_tostring>);
    const luaL_Reg template_methods[] = {{"properties", guarded<template_properties>}, {nullptr, nullptr}};
    new_metatable(L, kTemplateType, template_methods);
    const luaL_Reg servo_methods[] = {{"stress", guarded<servo_stress>},
                                      {"target", guarded<servo_target>},
                                      {"set_stress", guarded<servo_set_stress>},
                                      {"converged", guarded<servo_converged>},
                                      {"error", guarded<servo_error>},
                                      {"enable", guarded<servo_enable>},
                                      {"set", guarded<servo_set>},
                                      {"get", guarded<servo_get>},
                                      {"wall_stresses", guarded<servo_wall_stresses>},
                                      {"max_wall_error", guarded<servo_max_wall_error>},
                                      {"max_error", guarded<servo_max_error>},
                                      {nullptr, nullptr}};
    new_metatable(L, kServoType, servo_methods);
}

}  // namespace grainlab::lua
