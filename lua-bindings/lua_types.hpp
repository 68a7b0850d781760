// The userdata types the module hands to scripts. A Scene userdata owns a
// Session; the handles (Disk, Wall, Material, Clump, ClumpTemplate, Servo,
// and ShearCell in lua_shear.cpp) hold an id and keep their scene alive
// through a user value, so no handle ever points at freed memory.
#pragma once

#include <lua.hpp>

#include <cstdint>
#include <string>

#include "core/material.hpp"
#include "core/measure.hpp"
#include "lua-bindings/lua_util.hpp"
#include "lua-bindings/session.hpp"

namespace grainlab::lua {

inline constexpr const char* kSceneType = "grainlab.Scene";
inline constexpr const char* kDiskType = "grainlab.Disk";
inline constexpr const char* kWallType = "grainlab.Wall";
inline constexpr const char* kMaterialType = "grainlab.Material";
inline constexpr const char* kClumpType = "grainlab.Clump";
inline constexpr const char* kTemplateType = "grainlab.ClumpTemplate";
inline constexpr const char* kServoType = "grainlab.Servo";

struct SceneBox {
    Session* session;
};

struct Handle {
    Session* session;
    std::uint32_t id;
};

Session& check_session(lua_State* L, int index, const char* where);
Handle& check_handle(lua_State* L, int index, const char* type, const char* where);

// Every handle argument (a material, a wall, a template given to a scene's
// method): the id of the handle of `type` at `index`, which must belong to
// scene `s`; otherwise a Lua error "<where> belongs to another scene" (or a
// wrong type, or a closed scene). `where` names the argument
// ("scene:box: left_material").
std::uint32_t handle_arg(lua_State* L, int index, const char* type, const Session& s, const std::string& where);
// The same for the option `key` of `o` (the handle must be given).
std::uint32_t handle_option(lua_State* L, Options& o, const char* key, const char* type, const Session& s);

// Push a handle of `type` for `id`, tied to the scene userdata at `scene_index`.
void push_handle(lua_State* L, int scene_index, const char* type, std::uint32_t id);

void register_scene(lua_State* L);     // metatable of grainlab.Scene, and grainlab.scene
void register_handles(lua_State* L);   // metatables of Disk, Wall, Material, Clump, ClumpTemplate, Servo
// Reads a table {x = bool, y = bool, rotation = bool} at `index` into Fixity bits.
std::uint32_t read_fixity(lua_State* L, int index, const std::string& where);

// Reads the material options present in `o` into `m` (absent ones keep m's values).
void read_material(Options& o, Material& m);

// A stress as Lua sees it, scene:stress and scene:region_stress alike:
// pushes sxx, syy and the symmetric part of sxy; returns 3 (lua_shear.cpp).
int push_stress(lua_State* L, const StressTensor& t);

int new_scene(lua_State* L);
int restore_scene(lua_State* L);

}  // namespace grainlab::lua
