// Running a scene from Lua: the runner's loop (runner/run_loop.hpp) with the
// Lua callbacks, `until` and progress functions adapted onto its hooks, and
// a clean stop on SIGINT/SIGTERM.
#pragma once

#include <cstdint>

#include "core/stop_flag.hpp"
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

// SIGINT and SIGTERM: the first sets the flag the run loop and the core's long
// loops poll (core/stop_flag.hpp) and a Lua hook that stops Lua code at its next
// instruction; a second ends the program at once.
void install_signal_handlers(lua_State* L);
void forget_state();   // before lua_close: the handler must not touch a closed state
bool interrupted();
int interrupt_signal();
StopFlag stop_flag();
// After an interrupt: every scene's last observation (a history row, a frame,
// the autosave; Lua code in it gets a second) and its outputs closed.
void finish_interrupted(lua_State* L);

}  // namespace grainlab::lua
