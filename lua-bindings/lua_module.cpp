#include "lua-bindings/lua_module.hpp"

#include <chrono>
#include <set>
#include <sstream>

#include "core/rolling_equivalence.hpp"
#include "io/hdf5_history.hpp"
#include "lua-bindings/lua_shear.hpp"
#include "lua-bindings/lua_types.hpp"
#include "lua-bindings/lua_util.hpp"
#include "lua-bindings/provenance.hpp"

#ifndef GRAINLAB_SCRIPTS_DIR
#define GRAINLAB_SCRIPTS_DIR "scripts"
#endif

#ifndef GRAINLAB_VERSION
#define GRAINLAB_VERSION "unknown"
#endif

namespace grainlab::lua {

namespace {

// Registry keys: the addresses of these statics are unique.
char kCliKey = 0;
char kCliUsedKey = 0;

// grainlab.params{name = default, ...}: the defaults, overridden by key=value
// arguments. A value given on the command line takes the default's type; a
// key the script does not declare is an error naming the declared ones.
int params(lua_State* L) {
    luaL_checktype(L, 1, LUA_TTABLE);
    lua_rawgetp(L, LUA_REGISTRYINDEX, &kCliKey);   // cli table at index 2
    lua_newtable(L);                               // result at index 3
    std::set<std::string> declared;
    lua_pushnil(L);
    while (lua_next(L, 1) != 0) {
        if (lua_type(L, -2) != LUA_TSTRING) raise(L, "grainlab.params: parameter names must be strings");
        const std::string name = lua_tostring(L, -2);
        declared.insert(name);
        lua_getfield(L, 2, name.c_str());
        if (lua_isnil(L, -1)) {
            lua_pop(L, 1);
        } else {
            const std::string text = lua_tostring(L, -1);
            lua_pop(L, 2);   // the cli value and the default
            const int type = (lua_getfield(L, 1, name.c_str()), lua_type(L, -1));
            lua_pop(L, 1);
            if (type == LUA_TNUMBER) {
                if (!lua_stringtonumber(L, text.c_str()))
                    raise(L, "command line: parameter " + name + " must be a number, got '" + text + "'");
            } else if (type == LUA_TBOOLEAN) {
                if (text != "true" && text != "false")
                    raise(L, "command line: parameter " + name + " must be true or false, got '" + text + "'");
                lua_pushboolean(L, text == "true");
            } else if (type == LUA_TSTRING) {
                lua_pushstring(L, text.c_str());
            } else {
                raise(L, "grainlab.params: parameter " + name + " has a default of type " +
                             lua_typename(L, type) + "; only numbers, booleans and strings can be set");
            }
        }
        lua_setfield(L, 3, name.c_str());
    }
    lua_pushnil(L);
    while (lua_next(L, 2) != 0) {
        lua_pop(L, 1);
        const std::string key = lua_tostring(L, -1);
        if (!declared.count(key)) {
            std::ostringstream known;
            for (const auto& d : declared) known << (known.tellp() > 0 ? ", " : "") << d;
            raise(L, "command line: unknown parameter '" + key + "' (this script's parameters: " + known.str() +
                         ")");
        }
    }
    lua_pushboolean(L, 1);
    lua_rawsetp(L, LUA_REGISTRYINDEX, &kCliUsedKey);
    record_params(L, 3);   // for the provenance of the outputs
    lua_replace(L, 2);     // the result in the cli table's place: the stack as found plus the result
    return 1;
}

// grainlab.equivalent_rolling_friction(delta) -> mu_r, R1/R2 (exact equal-area formula)
// grainlab.clock(): wall-clock seconds from a steady clock, to time parts of
// a script (os.clock is CPU time of every thread; os.time whole seconds).
int wall_clock(lua_State* L) {
    lua_pushnumber(L, std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count());
    return 1;
}

int equivalent_rolling(lua_State* L) {
    const RollingEquivalence e = equivalent_rolling_friction(luaL_checknumber(L, 1));
    lua_pushnumber(L, e.mu_r);
    lua_pushnumber(L, e.r1_over_r2);
    return 2;
}

// grainlab.write_attributes(file, {name = number or string, ...}): root
// attributes of a closed HDF5 file, e.g. a results table after a run; a file
// that does not exist is created. The run's provenance goes with them into
// a file that has none (a separate results file).
int write_attributes(lua_State* L) {
    const std::string path = luaL_checkstring(L, 1);
    luaL_checktype(L, 2, LUA_TTABLE);
    io::AttributeList attributes;
    lua_pushnil(L);
    while (lua_next(L, 2) != 0) {
        if (lua_type(L, -2) != LUA_TSTRING) raise(L, "grainlab.write_attributes: names must be strings");
        const std::string name = lua_tostring(L, -2);
        if (lua_type(L, -1) == LUA_TNUMBER)
            attributes.emplace_back(name, lua_tonumber(L, -1));
        else if (lua_type(L, -1) == LUA_TSTRING)
            attributes.emplace_back(name, std::string(lua_tostring(L, -1)));
        else
            raise(L, "grainlab.write_attributes: " + name + " must be a number or a string");
        lua_pop(L, 1);
    }
    io::write_attributes(path, attributes, provenance(L).ended());
    return 0;
}

int undefined_global(lua_State* L) {
    const char* name = lua_tostring(L, 2);
    return luaL_error(L, "undefined global '%s'", name ? name : "?");
}

}  // namespace

void set_cli_params(lua_State* L, const std::map<std::string, std::string>& params) {
    lua_newtable(L);
    for (const auto& [k, v] : params) {
        lua_pushstring(L, v.c_str());
        lua_setfield(L, -2, k.c_str());
    }
    lua_rawsetp(L, LUA_REGISTRYINDEX, &kCliKey);
}

namespace {

// key=value arguments were given and grainlab.params has not taken them yet.
bool cli_params_pending(lua_State* L) {
    lua_rawgetp(L, LUA_REGISTRYINDEX, &kCliKey);
    lua_pushnil(L);
    const bool any = lua_istable(L, -2) && lua_next(L, -2) != 0;
    if (any) lua_pop(L, 2);
    lua_pop(L, 1);
    lua_rawgetp(L, LUA_REGISTRYINDEX, &kCliUsedKey);
    const bool used = lua_toboolean(L, -1);
    lua_pop(L, 1);
    return any && !used;
}

}  // namespace

void check_cli_params_used(lua_State* L) {
    if (cli_params_pending(L))
        raise(L, "command line: key=value arguments were given, but the script declares no parameters "
                 "(use grainlab.params{...})");
}

void check_cli_params_declared(lua_State* L, const char* where) {
    if (cli_params_pending(L))
        raise(L, std::string(where) + ": key=value arguments were given, but the script declares no parameters "
                 "before its first scene (use grainlab.params{...} first)");
}

void make_globals_strict(lua_State* L) {
    lua_pushglobaltable(L);
    lua_newtable(L);
    lua_pushcfunction(L, undefined_global);
    lua_setfield(L, -2, "__index");
    lua_setmetatable(L, -2);
    lua_pop(L, 1);
}

int open_module(lua_State* L) {
    register_handles(L);
    register_scene(L);
    register_shear(L);
    const luaL_Reg functions[] = {{"scene", guarded<new_scene>},
                                  {"clock", guarded<wall_clock>},
                                  {"restore", guarded<restore_scene>},
                                  {"params", guarded<params>},
                                  {"equivalent_rolling_friction", guarded<equivalent_rolling>},
                                  {"write_attributes", guarded<write_attributes>},
                                  {nullptr, nullptr}};
    luaL_newlib(L, functions);
    add_measure_functions(L);
    lua_pushstring(L, GRAINLAB_VERSION);
    lua_setfield(L, -2, "version");
    lua_pushstring(L, GRAINLAB_SCRIPTS_DIR);
    lua_setfield(L, -2, "scripts_dir");
    return 1;
}

}  // namespace grainlab::lua
