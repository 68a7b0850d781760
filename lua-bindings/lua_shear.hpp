// The simple-shear cell's handle and the region measurements (lua_shear.cpp).
#pragma once

#include <lua.hpp>

namespace grainlab::lua {

// The cell's metatable, and the scene's shear_cell / velocity_gradient /
// region_stress methods: after register_scene.
void register_shear(lua_State* L);
// grainlab.principal and grainlab.inset, into the module table on top of the stack.
void add_measure_functions(lua_State* L);

}  // namespace grainlab::lua
