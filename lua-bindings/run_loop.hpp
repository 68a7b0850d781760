// Running a scene from Lua: batches of core steps between the events that
// need Lua (callbacks, observers, the stop condition), a progress line, and
// a clean stop on SIGINT/SIGTERM.
#pragma once

#include <cstdint>

#include "lua-bindings/session.hpp"

namespace grainlab::lua {

struct RunRequest {
    std::uint64_t steps = 0;             // 0: no step limit (then `until_ref` is required)
    int until_ref = LUA_NOREF;           // function returning true to stop
    std::uint64_t check_every = 100;     // steps between calls of `until`
    int progress_ref = LUA_NOREF;        // function returning fraction done [, text] for the progress line
};

// Returns the number of steps taken.
std::uint64_t run(lua_State* L, Session& s, const RunRequest& request);

// Fire observers due at the current step (used at the end of runs too).
void observe_now(lua_State* L, Session& s, bool force);

void install_signal_handlers();
bool interrupted();
int interrupt_signal();

}  // namespace grainlab::lua
