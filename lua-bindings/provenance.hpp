// What made an output file, for the root attributes of every history:
// grainlab's version and git commit, the script and its SHA-256, every
// grainlab.params value, and the wall-clock start (the end is added when the
// file is closed: runner/provenance.hpp). Kept per Lua state.
#pragma once

#include <lua.hpp>

#include <chrono>
#include <string>

#include "runner/provenance.hpp"

namespace grainlab::lua {

// main(): the script about to run; its SHA-256 is taken now, so an edit
// during the run does not change what the outputs record.
void begin_run_record(lua_State* L, const std::string& script_path);
// grainlab.params: the values in force (defaults and overrides), the table at `index`.
void record_params(lua_State* L, int index);
// As of now (a state without begin_run_record gives version and commit only).
runner::Provenance provenance(lua_State* L);

}  // namespace grainlab::lua
