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
// The same when a scene is made: a script that takes no parameters must not
// run for hours before the command line is found wrong.
void check_cli_params_declared(lua_State* L, const char* where);

// Undefined globals are errors when read (assignments at any level still work).
void make_globals_strict(lua_State* L);

}  // namespace grainlab::lua
