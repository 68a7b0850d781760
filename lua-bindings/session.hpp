// What a Lua scene object owns: the core Scene, the runner with its
// observers (runner/run_loop.hpp), and the Lua callbacks run between batches
// of steps. The core never calls into Lua, nor does the runner: the bindings
// adapt Lua onto the runner (run_loop.hpp: callbacks, `until`, progress;
// observers.hpp: Lua history columns and VTK phase functions).
#pragma once

#include <lua.hpp>

#include <cstdint>
#include <vector>

#include "core/scene.hpp"
#include "runner/run_loop.hpp"

namespace grainlab::lua {

struct Callback {
    std::uint64_t every;
    std::uint64_t next;
    int ref;                // LUA_REGISTRYINDEX reference to the function
    std::uint64_t token;    // what scene:every returned; never reused within the scene
};

struct Session;
// Every scene alive in the state (registered when made, removed by ~Session).
std::vector<Session*>& live_sessions();

struct Session {
    explicit Session(SceneSettings settings) : scene(settings) {}
    explicit Session(Scene&& restored) : scene(std::move(restored)) {}
    ~Session();
    Scene scene;
    // Its observers; running() inside a run or a callback (stepping again is
    // refused), observing() inside an observation, whose history columns are
    // Lua functions (adding, closing or re-running observers from there would
    // change the list the runner walks).
    runner::Runner runner;
    std::vector<Callback> callbacks;
    // Tokens count up per scene: a registry reference, which Lua recycles,
    // let a stale token cancel a newer callback.
    std::uint64_t next_token = 1;
    // After scene:close() the outputs are gone: stepping on would record nothing.
    bool closed = false;
    lua_State* L = nullptr;         // the main thread: owner of the registry references
    lua_State* calling = nullptr;   // the thread of the binding running the runner now
    // Where Lua code of an observer (a column, a phase function) runs.
    lua_State* lua() const { return calling ? calling : L; }
};

// Sets Session::calling for a binding's call into the runner.
class Calling {
public:
    Calling(Session& s, lua_State* L) : s_(s), was_(s.calling) { s_.calling = L; }
    ~Calling() { s_.calling = was_; }
    Calling(const Calling&) = delete;
    Calling& operator=(const Calling&) = delete;

private:
    Session& s_;
    lua_State* was_;
};

}  // namespace grainlab::lua
