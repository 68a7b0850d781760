// The userdata types the module hands to scripts. A Scene userdata owns a
// Session; Disk, Wall and Material handles hold an id and keep their scene
// alive through a user value, so no handle ever points at freed memory.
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

// Push a handle of `type` for `id`, tied to the scene userdata at `scene_index`.
void push_handle(lua_State* L, int scene_index, const char* type, std::uint32_t id);

void register_scene(lua_State* L);     // metatable of grainlab.Scene, and grainlab.scene
void register_handles(lua_State* L);   // metatables of Disk, Wall, Material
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
