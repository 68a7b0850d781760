// grainlab.scene{...} and the methods of a scene: build, run, observe, read.
#include <algorithm>
#include <array>
#include <cinttypes>
#include <cstdio>

#include "core/archive.hpp"
#include "core/error.hpp"
#include "io/checkpoint_file.hpp"
#include "io/output_claim.hpp"
#include "core/fill.hpp"
#include "core/measure.hpp"
#include "core/state_hash.hpp"
#include "lua-bindings/lua_module.hpp"
#include "lua-bindings/lua_types.hpp"
#include "lua-bindings/lua_util.hpp"
#include "lua-bindings/observers.hpp"
#include "lua-bindings/provenance.hpp"
#include "lua-bindings/run_loop.hpp"

namespace grainlab::lua {

std::vector<Session*>& live_sessions() {
    static std::vector<Session*> sessions;
    return sessions;
}

Session::~Session() {
    auto& live = live_sessions();
    live.erase(std::remove(live.begin(), live.end(), this), live.end());
    // A destructor must not throw: a writer's late failure (a frame written in
    // the background) is reported here, on stderr.
    runner.close_all([](const std::exception& e) { std::fprintf(stderr, "grainlab: closing an output: %s\n", e.what()); });
    if (L)
        for (const Callback& c : callbacks) luaL_unref(L, LUA_REGISTRYINDEX, c.ref);
}

std::uint32_t read_fixity(lua_State* L, int index, const std::string& where) {
    Options f(L, index, where);
    const std::uint32_t bits = (f.boolean("x", false) ? kFixX : 0u) | (f.boolean("y", false) ? kFixY : 0u) |
                               (f.boolean("rotation", false) ? kFixRotation : 0u);
    f.done();
    return bits;
}

// The model (default: the material's, "linear" for a new one), the density
// and the model's declared parameters; a key the model does not declare is
// left for Options::done, which lists the known ones.
void read_material(Options& o, Material& m) {
    const std::string model = o.string("model", m.model);
    if (model != m.model) {
        m.model = model;
        m.values.clear();   // another model's parameters: its defaults
    }
    const ContactModel& cm = contact_model(m.model, o.where().c_str());
    m.density = o.number("density", m.density);
    for (const ParamSpec& p : cm.params) m[p.name] = o.number(p.name, m[p.name]);
}

namespace {

Session& self(lua_State* L, const char* where) { return check_session(L, 1, where); }

// A body id: an integer in [0, 2^32 - 1]. A float such as 2^53 or an id
// past 32 bits must not wrap onto another body.
std::uint32_t body_id_arg(lua_State* L, int index, const char* where) {
    int integral = 0;
    const lua_Integer id = lua_tointegerx(L, index, &integral);
    if (!integral || id < 0 || id > lua_Integer(UINT32_MAX)) {
        std::string shown = luaL_typename(L, index);
        if (lua_isinteger(L, index)) {
            shown = std::to_string(lua_tointeger(L, index));
        } else if (lua_type(L, index) == LUA_TNUMBER) {
            char buf[32];   // every digit: 2^53 must not read as 9.007e+15
            std::snprintf(buf, sizeof buf, "%.17g", lua_tonumber(L, index));
            shown = buf;
        } else if (lua_type(L, index) == LUA_TSTRING) {
            shown = std::string("'") + lua_tostring(L, index) + "'";
        }
        raise(L, std::string(where) + ": id must be an integer in [0, 4294967295], got " + shown);
    }
    return static_cast<std::uint32_t>(id);
}

// For destructors that release registry references: the caller's thread may
// be a coroutine, collected before the scene; the main thread lives as long as
// the state.
lua_State* main_thread(lua_State* L) {
    lua_rawgeti(L, LUA_REGISTRYINDEX, LUA_RIDX_MAINTHREAD);
    lua_State* main = lua_tothread(L, -1);
    lua_pop(L, 1);
    return main;
}

// The scene's observers, for a method that adds or closes them: refused from a
// history column, i.e. while the runner walks them (Runner::observing).
Session& self_outputs(lua_State* L, const char* where) {
    Session& s = check_session(L, 1, where);
    if (s.runner.observing()) raise(L, std::string(where) + ": outputs cannot be added or closed from a history column");
    return s;
}

std::uint32_t material_arg(lua_State* L, Options& o, Session& s) {
    if (o.push("material") == LUA_TNIL) {
        lua_pop(L, 1);
        if (s.scene.materials().size() == 0) raise(L, o.where() + ": missing option 'material' (no material yet)");
        return 0;   // the first material is the default
    }
    lua_pop(L, 1);
    return handle_option(L, o, "material", kMaterialType, s);
}

// threads = 1 .. 64 (results are the same bit for bit for any count).
unsigned thread_count(lua_State* L, Options& o, unsigned fallback) {
    if (!o.has("threads")) return fallback;
    const std::int64_t n = o.integer("threads");
    if (n < 1 || n > ThreadTeam::kMaxThreads)
        raise(L, o.where() + ": threads must be in [1, " + std::to_string(ThreadTeam::kMaxThreads) + "], got " +
                     std::to_string(n));
    return static_cast<unsigned>(n);
}

SceneSettings settings_from(lua_State* L, int index, const char* where) {
    SceneSettings s;
    if (lua_isnoneornil(L, index)) return s;
    Options o(L, index, where);
    s.gravity = o.vec2("gravity", s.gravity);
    s.local_damping = o.number("local_damping", s.local_damping);
    s.dt = o.number("dt", s.dt);
    s.dt_safety = o.number("dt_safety", s.dt_safety);
    s.skin = o.number("skin", s.skin);
    s.track_energy = o.boolean("track_energy", s.track_energy);
    s.threads = thread_count(L, o, s.threads);
    if (o.push("domain") != LUA_TNIL) {
        if (!lua_istable(L, -1) || luaL_len(L, -1) != 4) raise(L, std::string(where) + ": domain must be {xmin, ymin, xmax, ymax}");
        std::array<double, 4> d{};
        for (int k = 0; k < 4; ++k) {
            lua_rawgeti(L, -1, k + 1);
            if (!lua_isnumber(L, -1)) raise(L, std::string(where) + ": domain must hold four numbers");
            d[std::size_t(k)] = lua_tonumber(L, -1);
            lua_pop(L, 1);
        }
        s.domain = d;
    }
    lua_pop(L, 1);
    o.done();
    validate(s, where);
    return s;
}

int scene_gc(lua_State* L) {
    auto* box = static_cast<SceneBox*>(luaL_checkudata(L, 1, kSceneType));
    delete box->session;
    box->session = nullptr;
    return 0;
}

int scene_material(lua_State* L) {
    Session& s = self(L, "scene:material");
    Options o(L, 2, "scene:material");
    Material m;
    read_material(o, m);
    m.name = o.string("name", "");
    o.done();
    validate(m, "scene:material");
    push_handle(L, 1, kMaterialType, s.scene.add_material(m, "scene:material"));
    return 1;
}

int scene_disk(lua_State* L) {
    Session& s = self(L, "scene:disk");
    Options o(L, 2, "scene:disk");
    DiskDef d;
    d.x = o.number("x");
    d.y = o.number("y");
    d.radius = o.number("radius");
    d.vx = o.number("vx", 0.0);
    d.vy = o.number("vy", 0.0);
    d.omega = o.number("omega", 0.0);
    d.material = material_arg(L, o, s);
    if (o.push("fix") != LUA_TNIL) d.fixity = read_fixity(L, -1, "scene:disk: fix");
    lua_pop(L, 1);
    o.done();
    push_handle(L, 1, kDiskType, s.scene.add_disk(d));
    return 1;
}

int scene_wall(lua_State* L) {
    Session& s = self(L, "scene:wall");
    Options o(L, 2, "scene:wall");
    WallDef w;
    w.a = o.vec2("from");
    w.b = o.vec2("to");
    w.velocity = o.vec2("velocity", {});
    w.omega = o.number("omega", 0.0);
    if (o.has("pivot")) w.pivot = o.vec2("pivot");
    w.material = material_arg(L, o, s);
    o.done();
    push_handle(L, 1, kWallType, s.scene.add_wall(w));
    return 1;
}

// scene:clump_template{members = {{x =, y =, radius =}, ...}, name =} or
// scene:clump_template{delta = 1.10}: a binary clump of equal-area radius 1.
int scene_clump_template(lua_State* L) {
    Session& s = self(L, "scene:clump_template");
    Options o(L, 2, "scene:clump_template");
    ClumpTemplate t;
    if (o.has("delta")) {
        t = binary_clump_template(o.number("delta"));
    } else {
        if (o.push("members") != LUA_TTABLE) raise(L, "scene:clump_template: give members = {{x =, y =, radius =}, ...} or delta =");
        std::vector<MemberDisk> members;
        const lua_Integer n = luaL_len(L, -1);
        for (lua_Integer k = 1; k <= n; ++k) {
            lua_rawgeti(L, -1, k);
            Options m(L, -1, "scene:clump_template: member " + std::to_string(k));
            members.push_back({{m.number("x"), m.number("y")}, m.number("radius")});
            m.done();
            lua_pop(L, 1);
        }
        lua_pop(L, 1);
        t = make_clump_template(std::move(members));
    }
    t.name = o.string("name", t.name);
    o.done();
    push_handle(L, 1, kTemplateType, s.scene.add_clump_template(std::move(t)));
    return 1;
}

std::uint32_t template_arg(lua_State* L, Options& o, Session& s) {
    return handle_option(L, o, "template", kTemplateType, s);
}

// scene:clump{template =, x =, y =, radius = (equal-area R2), angle = 0, vx, vy, omega, material, fix}
int scene_clump(lua_State* L) {
    Session& s = self(L, "scene:clump");
    Options o(L, 2, "scene:clump");
    ClumpDef d;
    d.tmpl = template_arg(L, o, s);
    d.x = o.number("x");
    d.y = o.number("y");
    d.radius = o.number("radius");
    d.angle = o.number("angle", 0.0);
    d.vx = o.number("vx", 0.0);
    d.vy = o.number("vy", 0.0);
    d.omega = o.number("omega", 0.0);
    d.material = material_arg(L, o, s);
    if (o.push("fix") != LUA_TNIL) d.fixity = read_fixity(L, -1, "scene:clump: fix");
    lua_pop(L, 1);
    o.done();
    push_handle(L, 1, kClumpType, s.scene.add_clump(d));
    return 1;
}

// scene:servo{walls = {w, ...}, stress =, alpha = 0.5, max_speed = 1, span = {wa, wb},
//             tolerance = 5e-3, hold = 100, mean = false}
int scene_servo(lua_State* L) {
    Session& s = self(L, "scene:servo");
    Options o(L, 2, "scene:servo");
    ServoDef d;
    if (o.push("walls") != LUA_TTABLE) raise(L, "scene:servo: walls must be a table of walls");
    for (lua_Integer k = 1; k <= luaL_len(L, -1); ++k) {
        lua_rawgeti(L, -1, k);
        d.walls.push_back(handle_arg(L, -1, kWallType, s, "scene:servo: walls[" + std::to_string(k) + "]"));
        lua_pop(L, 1);
    }
    lua_pop(L, 1);
    d.target = o.number("stress");
    d.alpha = o.number("alpha", d.alpha);
    d.max_speed = o.number("max_speed", d.max_speed);
    d.tolerance = o.number("tolerance", d.tolerance);
    const std::int64_t hold = o.integer("hold", std::int64_t(d.hold));
    require(hold > 0, "scene:servo", "hold", "> 0", hold);   // before the cast to unsigned
    d.hold = std::uint64_t(hold);
    d.mean = o.boolean("mean", false);
    if (o.push("span") != LUA_TNIL) {
        if (!lua_istable(L, -1) || luaL_len(L, -1) != 2) raise(L, "scene:servo: span must be {wall, wall}");
        lua_rawgeti(L, -1, 1);
        lua_rawgeti(L, -2, 2);
        d.span = std::make_pair(handle_arg(L, -2, kWallType, s, "scene:servo: span[1]"),
                                handle_arg(L, -1, kWallType, s, "scene:servo: span[2]"));
        lua_pop(L, 2);
    }
    lua_pop(L, 1);
    o.done();
    push_handle(L, 1, kServoType, s.scene.add_servo(d));
    return 1;
}

int scene_scale_radii(lua_State* L) {
    Session& s = self(L, "scene:scale_radii");
    s.scene.scale_radii(luaL_checknumber(L, 2));
    return 0;
}

int scene_solid_area(lua_State* L) {
    lua_pushnumber(L, self(L, "scene:solid_area").scene.solid_area());
    return 1;
}

// scene:stress(area) -> sxx, syy, sxy (Love-Weber over the contacts, compression positive)
int scene_stress(lua_State* L) {
    Session& s = self(L, "scene:stress");
    const double area = luaL_checknumber(L, 2);
    require(area > 0, "scene:stress", "area", "> 0", area);
    return push_stress(L, contact_stress(s.scene, area));
}

// scene:overlaps() -> {max =, mean =, contacts =}: disk-disk overlaps over the smaller radius.
int scene_overlaps(lua_State* L) {
    const OverlapStats o = disk_overlaps(self(L, "scene:overlaps").scene);
    lua_createtable(L, 0, 3);
    lua_pushnumber(L, o.max);
    lua_setfield(L, -2, "max");
    lua_pushnumber(L, o.mean);
    lua_setfield(L, -2, "mean");
    lua_pushinteger(L, lua_Integer(o.contacts));
    lua_setfield(L, -2, "contacts");
    return 1;
}

// scene:elastic_energy(): the energy in the contacts' normal and shear springs [J].
int scene_elastic_energy(lua_State* L) {
    lua_pushnumber(L, contact_elastic_energy(self(L, "scene:elastic_energy").scene));
    return 1;
}

int scene_unbalanced(lua_State* L) {
    lua_pushnumber(L, unbalanced_force_ratio(self(L, "scene:unbalanced_force_ratio").scene));
    return 1;
}

// scene:checkpoint(file [, {name = number or string, ...}]): the complete
// state, and the protocol's own values, written atomically.
int scene_checkpoint(lua_State* L) {
    Session& s = self(L, "scene:checkpoint");
    const std::string file = luaL_checkstring(L, 2);
    Archive a = save_scene(s.scene);
    if (!lua_isnoneornil(L, 3)) {
        luaL_checktype(L, 3, LUA_TTABLE);
        lua_pushnil(L);
        while (lua_next(L, 3) != 0) {
            if (lua_type(L, -2) != LUA_TSTRING) raise(L, "scene:checkpoint: data names must be strings");
            const std::string name = lua_tostring(L, -2);
            if (lua_type(L, -1) == LUA_TNUMBER)
                a.user_numbers[name] = lua_tonumber(L, -1);
            else if (lua_type(L, -1) == LUA_TSTRING)
                a.user_texts[name] = lua_tostring(L, -1);
            else
                raise(L, "scene:checkpoint: data '" + name + "' must be a number or a string");
            lua_pop(L, 1);
        }
    }
    // A history or a VTK series of this run must not be replaced by a
    // checkpoint; the autosave's file may (it holds one). Any other file is
    // locked against other processes while it is written.
    const std::string owner = io::claimed_by(file);
    io::OutputClaim claim;
    if (owner.empty())
        claim = io::OutputClaim(file, "checkpoint");
    else if (owner != "autosave file")
        raise(L, "scene:checkpoint: '" + file + "' is the " + owner + " of this run");
    io::write_checkpoint(file, a);
    return 0;
}

// scene:autosave{file =, every = 100000}: a checkpoint every N steps, at the
// end of each run, and when the run is interrupted (SIGINT, SIGTERM).
int scene_autosave(lua_State* L) {
    Session& s = self_outputs(L, "scene:autosave");
    Options o(L, 2, "scene:autosave");
    const std::string file = o.string("file", "checkpoint.h5");
    const std::int64_t every = o.integer("every", 100000);
    o.done();
    require(every > 0, "scene:autosave", "every", "> 0", every);
    auto obs = std::make_unique<runner::CheckpointObserver>(std::uint64_t(every), file);
    obs->next = s.scene.steps() + std::uint64_t(every);
    s.runner.add(std::move(obs));
    return 0;
}

int scene_walls(lua_State* L) {
    Session& s = self(L, "scene:walls");
    lua_createtable(L, int(s.scene.walls().size()), 0);
    for (std::size_t k = 0; k < s.scene.walls().size(); ++k) {
        push_handle(L, 1, kWallType, s.scene.walls()[k].id);
        lua_rawseti(L, -2, lua_Integer(k + 1));
    }
    return 1;
}

// scene:materials() -> {material, ...} in creation order (a restored scene's handles).
int scene_materials(lua_State* L) {
    Session& s = self(L, "scene:materials");
    const std::size_t n = s.scene.materials().materials.size();
    lua_createtable(L, int(n), 0);
    for (std::size_t k = 0; k < n; ++k) {
        push_handle(L, 1, kMaterialType, std::uint32_t(k));
        lua_rawseti(L, -2, lua_Integer(k + 1));
    }
    return 1;
}

int scene_servos(lua_State* L) {
    Session& s = self(L, "scene:servos");
    lua_createtable(L, int(s.scene.servos().size()), 0);
    for (std::size_t k = 0; k < s.scene.servos().size(); ++k) {
        push_handle(L, 1, kServoType, std::uint32_t(k));
        lua_rawseti(L, -2, lua_Integer(k + 1));
    }
    return 1;
}

int scene_clumps(lua_State* L) {
    Session& s = self(L, "scene:clumps");
    const auto& ids = s.scene.clumps().id;
    lua_createtable(L, int(ids.size()), 0);
    for (std::size_t k = 0; k < ids.size(); ++k) {
        push_handle(L, 1, kClumpType, ids[k]);
        lua_rawseti(L, -2, lua_Integer(k + 1));
    }
    return 1;
}

// scene:box{xmin=, ymin=, xmax=, ymax=, material=} -> {left=, right=, bottom=, top=}
int scene_box(lua_State* L) {
    Session& s = self(L, "scene:box");
    Options o(L, 2, "scene:box");
    double x0 = o.number("xmin"), y0 = o.number("ymin"), x1 = o.number("xmax"), y1 = o.number("ymax");
    const std::uint32_t mat = material_arg(L, o, s);
    // Per-side materials, e.g. softer lateral walls.
    std::uint32_t side_mat[4] = {mat, mat, mat, mat};
    const char* side_names[4] = {"bottom_material", "right_material", "top_material", "left_material"};
    for (int k = 0; k < 4; ++k)
        if (o.has(side_names[k])) side_mat[k] = handle_option(L, o, side_names[k], kMaterialType, s);
    // Walls reach past the corners by this fraction of the side, so that a
    // sample whose walls move keeps closed corners.
    const double extend = o.number("extend", 0.0);
    o.done();
    require(extend >= 0, "scene:box", "extend", ">= 0", extend);
    require(x1 > x0, "scene:box", "xmax", "> xmin", x1);
    require(y1 > y0, "scene:box", "ymax", "> ymin", y1);
    const struct {
        const char* name;
        Vec2 a, b;
    } sides[] = {{"bottom", {x0, y0}, {x1, y0}},   // counter-clockwise: the left side is inside
                 {"right", {x1, y0}, {x1, y1}},
                 {"top", {x1, y1}, {x0, y1}},
                 {"left", {x0, y1}, {x0, y0}}};
    lua_createtable(L, 0, 4);
    int side_index = 0;
    for (const auto& side : sides) {
        WallDef w;
        const Vec2 along = side.b - side.a;
        w.a = side.a - extend * along;
        w.b = side.b + extend * along;
        w.material = side_mat[side_index++];
        push_handle(L, 1, kWallType, s.scene.add_wall(w));
        lua_setfield(L, -2, side.name);
    }
    return 1;
}

// scene:fill{region = {xmin, ymin, xmax, ymax}, count =, radius = {rmin, rmax}, seed =, material =}
int scene_fill(lua_State* L) {
    Session& s = self(L, "scene:fill");
    Options o(L, 2, "scene:fill");
    FillDef f;
    o.push("region");
    if (!lua_istable(L, -1) || luaL_len(L, -1) != 4) raise(L, "scene:fill: region must be {xmin, ymin, xmax, ymax}");
    double r[4];
    for (int k = 0; k < 4; ++k) {
        lua_rawgeti(L, -1, k + 1);
        if (!lua_isnumber(L, -1)) raise(L, "scene:fill: region must hold four numbers");
        r[k] = lua_tonumber(L, -1);
        lua_pop(L, 1);
    }
    lua_pop(L, 1);
    f.xmin = r[0], f.ymin = r[1], f.xmax = r[2], f.ymax = r[3];
    const std::int64_t count = o.integer("count");
    require(count > 0, "scene:fill", "count", "> 0", count);
    f.count = std::size_t(count);
    o.push("radius");
    if (lua_isnumber(L, -1)) {
        f.rmin = f.rmax = lua_tonumber(L, -1);
    } else {
        const Vec2 range = to_vec2(L, -1, "scene:fill: radius");
        f.rmin = range.x, f.rmax = range.y;
    }
    lua_pop(L, 1);
    f.seed = std::uint64_t(o.integer("seed", 1));
    f.material = material_arg(L, o, s);
    if (o.has("template")) f.clump_template = template_arg(L, o, s);
    o.done();
    const auto ids = fill_disks(s.scene, f);
    lua_pushinteger(L, lua_Integer(ids.size()));
    return 1;
}

int scene_step(lua_State* L) {
    Session& s = self(L, "scene:step");
    const lua_Integer n = luaL_optinteger(L, 2, 1);
    require(n >= 0, "scene:step", "n", ">= 0", n);
    RunRequest r;
    r.steps = std::uint64_t(n);
    if (n > 0) run(L, s, r);
    return 0;
}

// scene:run{steps = N, ["until"] = function, check_every = 100} -> steps taken
int scene_run(lua_State* L) {
    const int given = lua_gettop(L);
    Session& s = self(L, "scene:run");
    Options o(L, 2, "scene:run");
    RunRequest r;
    const std::int64_t steps = o.integer("steps", 0);
    require(steps >= 0, "scene:run", "steps", ">= 0", steps);
    r.steps = std::uint64_t(steps);
    const std::int64_t every = o.integer("check_every", 100);
    require(every > 0, "scene:run", "check_every", "> 0", every);
    r.check_every = std::uint64_t(every);
    // The functions stay on the stack until every check has passed: a registry
    // reference taken before an error would never be released.
    const int until_index = o.push("until") != LUA_TNIL ? lua_gettop(L) : 0;
    if (until_index && !lua_isfunction(L, until_index))
        raise(L, std::string("scene:run: until must be a function, got ") + luaL_typename(L, until_index));
    const int progress_index = o.push("progress") != LUA_TNIL ? lua_gettop(L) : 0;
    if (progress_index && !lua_isfunction(L, progress_index))
        raise(L, std::string("scene:run: progress must be a function, got ") + luaL_typename(L, progress_index));
    o.done();
    if (r.steps == 0 && !until_index) raise(L, "scene:run: give steps, until, or both");
    if (until_index) {
        lua_pushvalue(L, until_index);
        r.until_ref = luaL_ref(L, LUA_REGISTRYINDEX);
    }
    if (progress_index) {
        lua_pushvalue(L, progress_index);
        r.progress_ref = luaL_ref(L, LUA_REGISTRYINDEX);
    }
    struct Unref {
        lua_State* L;
        int ref;
        ~Unref() { luaL_unref(L, LUA_REGISTRYINDEX, ref); }
    } unref_until{L, r.until_ref}, unref_progress{L, r.progress_ref};
    const std::uint64_t taken = run(L, s, r);
    lua_settop(L, given);   // the functions kept above: referenced, no longer needed on the stack
    lua_pushinteger(L, lua_Integer(taken));
    return 1;
}

// scene:every(n, function) -> token: call the function every n steps during
// runs, until scene:cancel(token).
int scene_every(lua_State* L) {
    Session& s = self(L, "scene:every");
    const lua_Integer n = luaL_checkinteger(L, 2);
    require(n > 0, "scene:every", "n", "> 0", n);
    luaL_checktype(L, 3, LUA_TFUNCTION);
    lua_pushvalue(L, 3);
    const int ref = luaL_ref(L, LUA_REGISTRYINDEX);
    const std::uint64_t token = s.next_token++;
    s.callbacks.push_back({std::uint64_t(n), s.scene.steps() + std::uint64_t(n), ref, token});
    lua_pushinteger(L, lua_Integer(token));
    return 1;
}

int scene_cancel(lua_State* L) {
    Session& s = self(L, "scene:cancel");
    const lua_Integer token = luaL_checkinteger(L, 2);
    if (s.runner.running()) raise(L, "scene:cancel: callbacks cannot be cancelled while the scene runs");
    for (std::size_t k = 0; k < s.callbacks.size(); ++k) {
        if (lua_Integer(s.callbacks[k].token) != token) continue;
        luaL_unref(L, LUA_REGISTRYINDEX, s.callbacks[k].ref);
        s.callbacks.erase(s.callbacks.begin() + std::ptrdiff_t(k));
        return 0;
    }
    raise(L, "scene:cancel: no callback with token " + std::to_string(token));
}

// scene:vtk{dir = "out", name = "run", every = 1000, compress = "lz4" | "zlib" | "none",
//            phase = function() return "shear" end}
// every = 0: frames only now, at scene:frame() and at scene:close().
int scene_vtk(lua_State* L) {
    Session& s = self_outputs(L, "scene:vtk");
    Options o(L, 2, "scene:vtk");
    const std::string dir = o.string("dir", "out");
    const std::string name = o.string("name", "grainlab");
    const std::int64_t every = o.integer("every", 1000);
    const std::string compress = o.string("compress", "lz4");
    const int phase_type = o.push("phase");
    if (phase_type != LUA_TNIL && phase_type != LUA_TFUNCTION)
        raise(L, std::string("scene:vtk: phase must be a function returning a string, got ") + lua_typename(L, phase_type));
    // Released again if anything below raises; the observer owns it once made.
    struct Ref {
        lua_State* L;
        int ref;
        ~Ref() { if (ref != LUA_NOREF) luaL_unref(L, LUA_REGISTRYINDEX, ref); }
    } guard{L, phase_type == LUA_TFUNCTION ? luaL_ref(L, LUA_REGISTRYINDEX) : (lua_pop(L, 1), LUA_NOREF)};
    o.done();
    require(every >= 0, "scene:vtk", "every", ">= 0", every);
    io::VtkCompression compression = io::VtkCompression::lz4;
    if (compress == "zlib") compression = io::VtkCompression::zlib;
    else if (compress == "none") compression = io::VtkCompression::none;
    else if (compress != "lz4") raise(L, "scene:vtk: compress must be \"lz4\", \"zlib\" or \"none\", got \"" + compress + "\"");
    // "Never" as a period that cannot overflow the next-step sums.
    const std::uint64_t period = every > 0 ? std::uint64_t(every) : std::uint64_t(1) << 62;
    std::function<std::string()> phase;
    if (guard.ref != LUA_NOREF) {
        phase = lua_phase(s, guard.ref);   // owns the reference from here
        guard.ref = LUA_NOREF;
    }
    auto obs = std::make_unique<runner::VtkObserver>(period, dir, name, compression, std::move(phase));
    obs->next = s.scene.steps();
    s.runner.add(std::move(obs));
    return 0;
}

// A script column: a function, or {value = function, units = "Pa", description = "..."}.
// Pushes nothing; fills units and description (its function left on the stack for luaL_ref).
void script_column(lua_State* L, const std::string& name, std::string& units, std::string& description) {
    if (lua_type(L, -1) == LUA_TFUNCTION) return;
    const std::string where = "scene:history: column '" + name + "'";
    if (lua_type(L, -1) != LUA_TTABLE)
        raise(L, where + " must be a function or a table {value = function, units =, description =}, got " +
                     luaL_typename(L, -1));
    Options o(L, lua_gettop(L), where.c_str());
    units = o.string("units", "");
    description = o.string("description", "");
    if (o.push("value") != LUA_TFUNCTION) raise(L, where + ": value must be a function");
    o.done();
    lua_replace(L, -2);   // the function in place of the table
}

// scene:history{file = "out/run.h5", every = 100, columns = {name = function or {value =, units =, description =}, ...}}
int scene_history(lua_State* L) {
    Session& s = self_outputs(L, "scene:history");
    Options o(L, 2, "scene:history");
    const std::string file = o.string("file", "history.h5");
    const std::int64_t every = o.integer("every", 100);
    require(every > 0, "scene:history", "every", "> 0", every);
    std::vector<runner::HistoryColumn> columns = runner::builtin_columns(s.scene);
    // A Lua column owns its registry reference (lua_column): released again
    // if anything below raises (a bad option, an unwritable file).
    if (o.push("columns") != LUA_TNIL) {
        luaL_checktype(L, -1, LUA_TTABLE);
        // Sorted by name so the column order does not depend on table iteration.
        std::vector<std::string> names;
        lua_pushnil(L);
        while (lua_next(L, -2) != 0) {
            if (lua_type(L, -2) != LUA_TSTRING)
                raise(L, "scene:history: columns must map names to functions or column tables");
            names.push_back(lua_tostring(L, -2));
            lua_pop(L, 1);
        }
        std::sort(names.begin(), names.end());
        for (const auto& n : names) {
            for (const auto& c : columns)
                if (c.name == n) raise(L, "scene:history: column '" + n + "' is built in");
            lua_getfield(L, -1, n.c_str());
            std::string units, description;
            script_column(L, n, units, description);
            const int ref = luaL_ref(L, LUA_REGISTRYINDEX);
            columns.push_back(lua_column(s, n, ref, std::move(units), std::move(description)));
        }
    }
    lua_pop(L, 1);
    o.done();
    auto obs = std::make_unique<runner::HistoryObserver>(std::uint64_t(every), file, std::move(columns),
                                                         provenance(main_thread(L)));
    obs->next = s.scene.steps();
    s.runner.add(std::move(obs));
    return 0;
}

int scene_body(lua_State* L) {
    Session& s = self(L, "scene:body");
    const std::uint32_t id = body_id_arg(L, 2, "scene:body");
    if (s.scene.has_clump(id)) {
        push_handle(L, 1, kClumpType, id);
        return 1;
    }
    if (!s.scene.has_disk(id)) (void)s.scene.disk_row(id);   // raises with the reason
    push_handle(L, 1, kDiskType, id);
    return 1;
}

// Free disks only (clumps: scene:clumps()).
int scene_bodies(lua_State* L) {
    Session& s = self(L, "scene:bodies");
    const DiskStore& d = s.scene.disks();
    std::vector<std::uint32_t> sorted;
    for (std::size_t k = 0; k < d.size(); ++k)
        if (d.clump[k] == kNoClump) sorted.push_back(d.id[k]);
    std::sort(sorted.begin(), sorted.end());
    lua_createtable(L, int(sorted.size()), 0);
    for (std::size_t k = 0; k < sorted.size(); ++k) {
        push_handle(L, 1, kDiskType, sorted[k]);
        lua_rawseti(L, -2, lua_Integer(k + 1));
    }
    return 1;
}

// Bodies: free disks and clumps.
int scene_count(lua_State* L) {
    lua_pushinteger(L, lua_Integer(self(L, "scene:count").scene.body_count()));
    return 1;
}

int scene_time(lua_State* L) {
    lua_pushnumber(L, self(L, "scene:time").scene.time());
    return 1;
}

int scene_steps(lua_State* L) {
    lua_pushinteger(L, lua_Integer(self(L, "scene:steps").scene.steps()));
    return 1;
}

int scene_dt(lua_State* L) {
    Session& s = self(L, "scene:dt");
    s.scene.step_bound();   // makes sure the step has been chosen
    lua_pushnumber(L, s.scene.dt());
    return 1;
}

int scene_critical_dt(lua_State* L) {
    lua_pushnumber(L, self(L, "scene:critical_dt").scene.step_bound().critical_dt);
    return 1;
}

int scene_kinetic_energy(lua_State* L) {
    lua_pushnumber(L, kinetic_energy(self(L, "scene:kinetic_energy").scene));
    return 1;
}

int scene_energy(lua_State* L) {
    Session& s = self(L, "scene:energy");
    if (!s.scene.settings().track_energy)
        raise(L, "scene:energy: energy tracking is off; create the scene with track_energy = true");
    const EnergyLedger& e = s.scene.energy();
    lua_createtable(L, 0, 12);
    const std::pair<const char*, double> fields[] = {
        {"kinetic", e.kinetic},         {"elastic", e.elastic},         {"gravity_potential", e.gravity_potential},
        {"friction", e.friction},       {"local_damping", e.local_damping},
        {"viscous_damping", e.viscous_damping}, {"rolling", e.rolling},
        {"wall_work", e.wall_work},     {"boundary_work", e.boundary_work}, {"stored", e.stored()},
        {"dissipated", e.dissipated()}, {"supplied", e.supplied()},     {"imbalance", e.imbalance()}};
    for (const auto& [k, v] : fields) {
        lua_pushnumber(L, v);
        lua_setfield(L, -2, k);
    }
    return 1;
}

// scene:contacts() -> {{a =, b = or wall =, x =, y =, nx =, ny =, fn =, fs =, overlap =,
// rolling =, sliding =}, ...}: every contact now, in the order scene:stress sums them.
int scene_contacts(lua_State* L) {
    const Scene& scene = self(L, "scene:contacts").scene;
    lua_createtable(L, int(scene.contact_count()), 0);
    lua_Integer k = 0;
    scene.for_each_contact([&](const ContactInfo& c) {
        lua_createtable(L, 0, 11);
        lua_pushinteger(L, lua_Integer(c.body_a));
        lua_setfield(L, -2, "a");
        lua_pushinteger(L, c.body_b >= 0 ? lua_Integer(c.body_b) : lua_Integer(-1 - c.body_b));
        lua_setfield(L, -2, c.body_b >= 0 ? "b" : "wall");
        set_number(L, "x", c.point.x);
        set_number(L, "y", c.point.y);
        set_number(L, "nx", c.normal.x);
        set_number(L, "ny", c.normal.y);
        set_number(L, "fn", c.fn);
        set_number(L, "fs", c.fs);
        set_number(L, "overlap", c.overlap);
        set_number(L, "rolling", c.rolling);
        lua_pushboolean(L, c.sliding);
        lua_setfield(L, -2, "sliding");
        lua_rawseti(L, -2, ++k);
    });
    return 1;
}

int scene_contact_count(lua_State* L) {
    lua_pushinteger(L, lua_Integer(self(L, "scene:contact_count").scene.contact_count()));
    return 1;
}

int scene_coordination(lua_State* L) {
    lua_pushnumber(L, coordination_number(self(L, "scene:coordination").scene));
    return 1;
}

int scene_state_hash(lua_State* L) {
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016" PRIx64, state_hash(self(L, "scene:state_hash").scene));
    lua_pushstring(L, buf);
    return 1;
}

// scene:set{gravity = {gx, gy}, local_damping = a, track_energy = b, threads = n}
int scene_set(lua_State* L) {
    Session& s = self(L, "scene:set");
    Options o(L, 2, "scene:set");
    if (o.has("gravity")) s.scene.set_gravity(o.vec2("gravity"));
    if (o.has("local_damping")) s.scene.set_local_damping(o.number("local_damping"));
    if (o.has("track_energy")) s.scene.set_track_energy(o.boolean("track_energy", false));
    if (o.has("threads")) s.scene.set_threads(thread_count(L, o, 1));
    if (o.has("dt") || o.has("dt_safety")) {
        const SceneSettings& now = s.scene.settings();
        s.scene.set_time_step(o.number("dt", now.dt), o.number("dt_safety", now.dt_safety));
    }
    o.done();
    return 0;
}

int scene_profile(lua_State* L) {
    const StageTimes& t = self(L, "scene:profile").scene.stage_times();
    lua_createtable(L, 0, 5);
    const std::pair<const char*, double> fields[] = {{"broad_phase", t.broad_phase},
                                                     {"contacts", t.contacts},
                                                     {"integrate", t.integrate},
                                                     {"walls", t.walls},
                                                     {"rebuilds", double(t.rebuilds)}};
    for (const auto& [k, v] : fields) {
        lua_pushnumber(L, v);
        lua_setfield(L, -2, k);
    }
    return 1;
}

// scene:frame(): a VTK frame of the state now, on every VTK output (once per step).
int scene_frame(lua_State* L) {
    Session& s = self_outputs(L, "scene:frame");
    const Calling calling(s, L);
    s.runner.observe_these(s.scene, [](const runner::Observer& o) {
        return dynamic_cast<const runner::VtkObserver*>(&o) != nullptr;
    });
    return 0;
}

// scene:close(): flush and close every observer now (also done by the GC);
// a failure to close one is raised once all are closed.
int scene_close(lua_State* L) {
    Session& s = self_outputs(L, "scene:close");
    observe_now(L, s, true);
    std::string failure;
    s.runner.close_all([&failure](const std::exception& e) {
        if (failure.empty()) failure = e.what();
    });
    s.closed = true;
    if (!failure.empty()) raise(L, failure);
    return 0;
}

}  // namespace

// grainlab.restore(file) -> scene, data: a scene continuing bit for bit from a
// checkpoint (observers and callbacks are the script's to set again), and the
// protocol values stored with it.
int restore_scene(lua_State* L) {
    const std::string file = luaL_checkstring(L, 1);
    check_cli_params_declared(L, "grainlab.restore");
    const Archive a = io::read_checkpoint(file);
    std::unique_ptr<Scene> scene = load_scene(a);
    auto* box = static_cast<SceneBox*>(lua_newuserdatauv(L, sizeof(SceneBox), 0));
    box->session = nullptr;
    luaL_setmetatable(L, kSceneType);
    box->session = new Session(std::move(*scene));
    box->session->L = main_thread(L);
    box->session->scene.set_stop_flag(stop_flag());
    live_sessions().push_back(box->session);
    lua_createtable(L, 0, int(a.user_numbers.size() + a.user_texts.size()));
    for (const auto& [k, v] : a.user_numbers) {
        lua_pushnumber(L, v);
        lua_setfield(L, -2, k.c_str());
    }
    for (const auto& [k, v] : a.user_texts) {
        lua_pushstring(L, v.c_str());
        lua_setfield(L, -2, k.c_str());
    }
    return 2;
}

int new_scene(lua_State* L) {
    check_cli_params_declared(L, "grainlab.scene");
    const SceneSettings settings = settings_from(L, 1, "grainlab.scene");
    auto* box = static_cast<SceneBox*>(lua_newuserdatauv(L, sizeof(SceneBox), 0));
    box->session = nullptr;
    luaL_setmetatable(L, kSceneType);
    box->session = new Session(settings);
    box->session->L = main_thread(L);
    box->session->scene.set_stop_flag(stop_flag());
    live_sessions().push_back(box->session);
    return 1;
}

void register_scene(lua_State* L) {
    const luaL_Reg methods[] = {{"material", guarded<scene_material>},
                                {"disk", guarded<scene_disk>},
                                {"wall", guarded<scene_wall>},
                                {"box", guarded<scene_box>},
                                {"clump_template", guarded<scene_clump_template>},
                                {"clump", guarded<scene_clump>},
                                {"clumps", guarded<scene_clumps>},
                                {"servo", guarded<scene_servo>},
                                {"checkpoint", guarded<scene_checkpoint>},
                                {"autosave", guarded<scene_autosave>},
                                {"walls", guarded<scene_walls>},
                                {"servos", guarded<scene_servos>},
                                {"materials", guarded<scene_materials>},
                                {"scale_radii", guarded<scene_scale_radii>},
                                {"solid_area", guarded<scene_solid_area>},
                                {"stress", guarded<scene_stress>},
                                {"unbalanced_force_ratio", guarded<scene_unbalanced>},
                                {"overlaps", guarded<scene_overlaps>},
                                {"elastic_energy", guarded<scene_elastic_energy>},
                                {"fill", guarded<scene_fill>},
                                {"step", guarded<scene_step>},
                                {"run", guarded<scene_run>},
                                {"every", guarded<scene_every>},
                                {"cancel", guarded<scene_cancel>},
                                {"vtk", guarded<scene_vtk>},
                                {"frame", guarded<scene_frame>},
                                {"history", guarded<scene_history>},
                                {"body", guarded<scene_body>},
                                {"bodies", guarded<scene_bodies>},
                                {"count", guarded<scene_count>},
                                {"time", guarded<scene_time>},
                                {"steps", guarded<scene_steps>},
                                {"dt", guarded<scene_dt>},
                                {"critical_dt", guarded<scene_critical_dt>},
                                {"kinetic_energy", guarded<scene_kinetic_energy>},
                                {"energy", guarded<scene_energy>},
                                {"contact_count", guarded<scene_contact_count>},
                                {"contacts", guarded<scene_contacts>},
                                {"coordination", guarded<scene_coordination>},
                                {"state_hash", guarded<scene_state_hash>},
                                {"set", guarded<scene_set>},
                                {"profile", guarded<scene_profile>},
                                {"close", guarded<scene_close>},
                                {nullptr, nullptr}};
    new_metatable(L, kSceneType, methods, scene_gc);
}

}  // namespace grainlab::lua
