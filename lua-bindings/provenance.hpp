// What made an output file, for the root attributes of every history:
// grainlab's version and git commit, the script and its SHA-256, every
// grainlab.params value, and the wall-clock start (the end is added when the
// file is closed). Kept per Lua state.
#pragma once

#include <lua.hpp>

#include <chrono>
#include <string>

#include "io/hdf5_history.hpp"

namespace grainlab::lua {

struct Provenance {
    io::AttributeList attributes;   // grainlab_version, grainlab_commit, script, script_sha256,
                                    // param.<name> ..., started_at
    std::chrono::steady_clock::time_point started;
    // `attributes` plus ended_at (UTC, ISO 8601) and wall_seconds, as of now.
    io::AttributeList ended() const;
};

// main(): the script about to run; its SHA-256 is taken now, so an edit
// during the run does not change what the outputs record.
void begin_run_record(lua_State* L, const std::string& script_path);
// grainlab.params: the values in force (defaults and overrides), the table at `index`.
void record_params(lua_State* L, int index);
// As of now (a state without begin_run_record gives version and commit only).
Provenance provenance(lua_State* L);

// Now, UTC, ISO 8601 to the second: "2026-12-16T08:03:14Z".
std::string utc_now();

}  // namespace grainlab::lua
