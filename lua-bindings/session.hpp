// What a Lua scene object owns: the core Scene, the observers that record it,
// and the Lua callbacks run between batches of steps. The core never calls
// into Lua; the run loop (run_loop.hpp) does, between calls of Scene::step.
#pragma once

#include <lua.hpp>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/scene.hpp"

namespace grainlab::lua {

struct Session;

// Something that looks at the scene every `every` steps (writers, recorders).
class Observer {
public:
    explicit Observer(std::uint64_t every) : every_(every) {}
    virtual ~Observer() = default;
    virtual void observe(lua_State* L, Session& s) = 0;
    virtual void close() {}
    std::uint64_t every() const { return every_; }
    std::uint64_t next = 0;                      // step of the next observation
    std::uint64_t last = ~std::uint64_t{0};      // step of the last one

private:
    std::uint64_t every_;
};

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
    std::vector<Callback> callbacks;
    // Tokens count up per scene: a registry reference, which Lua recycles,
    // let a stale token cancel a newer callback.
    std::uint64_t next_token = 1;
    std::vector<std::unique_ptr<Observer>> observers;
    bool running = false;     // inside run() or a callback: stepping again is refused
    // Inside observe_now(), whose history columns are Lua functions: adding,
    // closing or re-running observers from there would change the vector the
    // loop walks (or destroy the observer being called), so it is refused.
    bool observing = false;
    // After scene:close() the outputs are gone: stepping on would record nothing.
    bool closed = false;
    double dt_checked = 0.0;   // the fixed step last compared with the stability bound
    lua_State* L = nullptr;
};

}  // namespace grainlab::lua
