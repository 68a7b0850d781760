// Lua side of the simple-shear cell and of the region measurements: convert,
// call the core, push plain numbers.
//   scene:shear_cell{bottom =, right =, top =, left =, omega =, ramp_time = 0, hold_mid_height = true} -> cell
//   scene:shear_cells() -> {cell, ...} (after grainlab.restore)
//   cell:gamma(), cell:phase(), cell:elapsed(), cell:omega(), cell:set_omega(w), cell:hold(bool)
//   cell:geometry() -> {height =, width =, gamma =, area =, corners = {{x, y} x 4}}
//   cell:boundary_gradient() -> L_xx, L_xy, L_yx, L_yy (d v_i / d x_j of the walls' motion)
//   scene:velocity_gradient(region) -> L_xx, L_xy, L_yx, L_yy, bodies, rms residual
//   scene:region_stress(region) -> sxx, syy, sxy (Love-Weber over the bodies inside, compression > 0)
//   grainlab.principal(sxx, syy, sxy) -> theta [deg] of the major direction to +x in (-90, 90], major, minor
//   grainlab.inset(region, band) -> region
// A region is a counter-clockwise convex polygon {{x, y}, ...}.
#include <cmath>

#include "core/error.hpp"
#include "core/field_measure.hpp"
#include "core/measure.hpp"
#include "core/shear_cell.hpp"
#include "lua-bindings/lua_shear.hpp"
#include "lua-bindings/lua_types.hpp"
#include "lua-bindings/lua_util.hpp"

namespace grainlab::lua {

int push_stress(lua_State* L, const StressTensor& t) {
    lua_pushnumber(L, t.xx);
    lua_pushnumber(L, t.yy);
    lua_pushnumber(L, 0.5 * (t.xy + t.yx));
    return 3;
}

namespace {

constexpr const char* kShearCellType = "grainlab.ShearCell";

int scene_shear_cell(lua_State* L) {
    Session& s = check_session(L, 1, "scene:shear_cell");
    Options o(L, 2, "scene:shear_cell");
    ShearCellDef d;
    d.bottom = handle_option(L, o, "bottom", kWallType, s);
    d.right = handle_option(L, o, "right", kWallType, s);
    d.top = handle_option(L, o, "top", kWallType, s);
    d.left = handle_option(L, o, "left", kWallType, s);
    d.omega = o.number("omega");
    d.ramp_time = o.number("ramp_time", 0.0);
    d.hold_mid_height = o.boolean("hold_mid_height", true);
    o.done();
    push_handle(L, 1, kShearCellType, s.scene.add_shear_cell(d));
    return 1;
}

// scene:shear_cells() -> {cell, ...} in creation order (a restored scene's handles).
int scene_shear_cells(lua_State* L) {
    Session& s = check_session(L, 1, "scene:shear_cells");
    const std::size_t n = s.scene.shear_cells().size();
    lua_createtable(L, int(n), 0);
    for (std::size_t k = 0; k < n; ++k) {
        push_handle(L, 1, kShearCellType, std::uint32_t(k));
        lua_rawseti(L, -2, lua_Integer(k + 1));
    }
    return 1;
}

ConvexRegion region_arg(lua_State* L, int index, const char* where) {
    luaL_checktype(L, index, LUA_TTABLE);
    std::vector<Vec2> v;
    for (lua_Integer k = 1; k <= luaL_len(L, index); ++k) {
        lua_rawgeti(L, index, k);
        v.push_back(to_vec2(L, -1, std::string(where) + ": region[" + std::to_string(k) + "]"));
        lua_pop(L, 1);
    }
    return convex_region(std::move(v), where);
}

void push_region(lua_State* L, const std::vector<Vec2>& vertices) {
    lua_createtable(L, int(vertices.size()), 0);
    for (std::size_t k = 0; k < vertices.size(); ++k) {
        push_vec2(L, vertices[k]);
        lua_rawseti(L, -2, lua_Integer(k + 1));
    }
}

int push_tensor(lua_State* L, const Tensor2& t) {
    lua_pushnumber(L, t.xx);
    lua_pushnumber(L, t.xy);
    lua_pushnumber(L, t.yx);
    lua_pushnumber(L, t.yy);
    return 4;
}

int scene_velocity_gradient(lua_State* L) {
    Session& s = check_session(L, 1, "scene:velocity_gradient");
    const VelocityFit f = body_velocity_gradient(s.scene, region_arg(L, 2, "scene:velocity_gradient"));
    push_tensor(L, f.gradient);
    lua_pushinteger(L, lua_Integer(f.bodies));
    lua_pushnumber(L, f.rms_residual);
    return 6;
}

int scene_region_stress(lua_State* L) {
    Session& s = check_session(L, 1, "scene:region_stress");
    return push_stress(L, contact_stress(s.scene, region_arg(L, 2, "scene:region_stress")));
}

const ShearCell& cell(lua_State* L, const char* where) {
    Handle& h = check_handle(L, 1, kShearCellType, where);
    return h.session->scene.shear_cell(h.id);
}
const std::vector<Wall>& walls_of(lua_State* L) { return check_handle(L, 1, kShearCellType, "cell").session->scene.walls(); }

int cell_gamma(lua_State* L) {
    lua_pushnumber(L, cell(L, "cell:gamma").gamma());
    return 1;
}
int cell_phase(lua_State* L) {
    lua_pushnumber(L, cell(L, "cell:phase").phase);
    return 1;
}
int cell_elapsed(lua_State* L) {
    lua_pushnumber(L, cell(L, "cell:elapsed").elapsed);
    return 1;
}
// The current w, after the ramp.
int cell_omega(lua_State* L) {
    const ShearCell& c = cell(L, "cell:omega");
    lua_pushnumber(L, c.running ? c.def.omega * c.rate_factor(c.elapsed) : 0.0);
    return 1;
}
int cell_set_omega(lua_State* L) {
    const double w = luaL_checknumber(L, 2);
    Handle& h = check_handle(L, 1, kShearCellType, "cell:set_omega");
    h.session->scene.set_shear_rate(h.id, w);
    return 0;
}
// cell:restart{omega =, ramp_time = 0}: w and its ramp from now, running.
int cell_restart(lua_State* L) {
    Handle& h = check_handle(L, 1, kShearCellType, "cell:restart");
    Options o(L, 2, "cell:restart");
    const double w = o.number("omega"), ramp = o.number("ramp_time", 0.0);
    o.done();
    h.session->scene.restart_shear_cell(h.id, w, ramp);
    return 0;
}
// cell:hold(true) stops the shear (gamma stays); hold(false) resumes it.
int cell_hold(lua_State* L) {
    luaL_checktype(L, 2, LUA_TBOOLEAN);
    Handle& h = check_handle(L, 1, kShearCellType, "cell:hold");
    h.session->scene.hold_shear_cell(h.id, lua_toboolean(L, 2) != 0);
    return 0;
}
int cell_geometry(lua_State* L) {
    const ShearCellGeometry g = shear_cell_geometry(cell(L, "cell:geometry"), walls_of(L));
    lua_createtable(L, 0, 5);
    lua_pushnumber(L, g.height);
    lua_setfield(L, -2, "height");
    lua_pushnumber(L, g.width);
    lua_setfield(L, -2, "width");
    lua_pushnumber(L, g.gamma);
    lua_setfield(L, -2, "gamma");
    lua_pushnumber(L, g.area());
    lua_setfield(L, -2, "area");
    push_region(L, {g.corners[0], g.corners[1], g.corners[2], g.corners[3]});
    lua_setfield(L, -2, "corners");
    return 1;
}
int cell_boundary_gradient(lua_State* L) {
    return push_tensor(L, boundary_velocity_gradient(cell(L, "cell:boundary_gradient"), walls_of(L)));
}

int principal_direction(lua_State* L) {
    const double xx = luaL_checknumber(L, 1), yy = luaL_checknumber(L, 2), xy = luaL_checknumber(L, 3);
    const Principal p = principal(Tensor2{xx, xy, xy, yy});
    lua_pushnumber(L, p.theta * 180.0 / M_PI);
    lua_pushnumber(L, p.major);
    lua_pushnumber(L, p.minor);
    return 3;
}

int inset_region(lua_State* L) {
    const ConvexRegion r = region_arg(L, 1, "grainlab.inset");
    push_region(L, inset(r, luaL_checknumber(L, 2)).vertices);
    return 1;
}

}  // namespace

void register_shear(lua_State* L) {
    const luaL_Reg cell_methods[] = {{"gamma", guarded<cell_gamma>},
                                     {"phase", guarded<cell_phase>},
                                     {"elapsed", guarded<cell_elapsed>},
                                     {"omega", guarded<cell_omega>},
                                     {"set_omega", guarded<cell_set_omega>},
                                     {"hold", guarded<cell_hold>},
                                     {"restart", guarded<cell_restart>},
                                     {"geometry", guarded<cell_geometry>},
                                     {"boundary_gradient", guarded<cell_boundary_gradient>},
                                     {nullptr, nullptr}};
    new_metatable(L, kShearCellType, cell_methods);
    // The scene's methods for the cell and the region measurements, beside register_scene's.
    const luaL_Reg scene_methods[] = {{"shear_cell", guarded<scene_shear_cell>},
                                      {"shear_cells", guarded<scene_shear_cells>},
                                      {"velocity_gradient", guarded<scene_velocity_gradient>},
                                      {"region_stress", guarded<scene_region_stress>},
                                      {nullptr, nullptr}};
    luaL_getmetatable(L, kSceneType);
    lua_getfield(L, -1, "__index");
    luaL_setfuncs(L, scene_methods, 0);
    lua_pop(L, 2);
}

void add_measure_functions(lua_State* L) {
    const luaL_Reg functions[] = {{"principal", guarded<principal_direction>},
                                  {"inset", guarded<inset_region>},
                                  {nullptr, nullptr}};
    luaL_setfuncs(L, functions, 0);
}

}  // namespace grainlab::lua
