// The `grainlab` module: constructors and functions scripts call.
#pragma once

#include <lua.hpp>

#include <map>
#include <string>

namespace grainlab::lua {

// Pushes the module table.
int open_module(lua_State* L);

// key=value arguments from the command line, for grainlab.params.
void set_cli_params(lua_State* L, const std::map<std::string, std::string>& params);
// Raises if key=value arguments were given but the script never called grainlab.params.
void check_cli_params_used(lua_State* L);

// Undefined globals are errors when read (assignments at any level still work).
void make_globals_strict(lua_State* L);

}  // namespace grainlab::lua
