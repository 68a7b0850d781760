#include "lua-bindings/run_loop.hpp"

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>

#include "core/error.hpp"
#include "lua-bindings/lua_util.hpp"

namespace grainlab::lua {

namespace {

volatile std::sig_atomic_t g_signal = 0;
lua_State* volatile g_lua = nullptr;
// After an interrupt, the shutdown's Lua code (history columns) may run until then.
bool g_grace = false;
std::chrono::steady_clock::time_point g_grace_until;

// Raised from the signal flag on every Lua instruction: Lua code that never
// returns to the run loop (an endless loop at the top level, in a callback,
// in `until`, in a history column) stops at once, and a pcall cannot catch
// it for long (the next instruction raises again).
void interrupt_hook(lua_State* L, lua_Debug*) {
    if (g_grace && std::chrono::steady_clock::now() < g_grace_until) return;
    luaL_error(L, "interrupted by signal %d", static_cast<int>(g_signal));
}

extern "C" void on_signal(int sig) {
    g_signal = sig;
    // A second Ctrl-C ends the program at once.
    std::signal(sig, SIG_DFL);
    // lua_sethook may be called from a signal handler (Lua's own lua.c does).
    if (lua_State* L = g_lua) lua_sethook(L, interrupt_hook, LUA_MASKCOUNT, 1);
}

// The Lua side of a run, as the runner's hooks: the scene's callbacks
// (scene:every), the `until` condition and the progress function.
class LuaHooks : public runner::RunHooks {
public:
    LuaHooks(lua_State* L, Session& s, const RunRequest& r) : L_(L), s_(s), r_(r) {}
    std::uint64_t next_event() const override {
        std::uint64_t next = runner::kNever;
        for (const auto& c : s_.callbacks) next = std::min(next, c.next);
        return next;
    }
    void after_batch(std::uint64_t now) override {
        for (std::size_t k = 0; k < s_.callbacks.size(); ++k) {
            if (now < s_.callbacks[k].next) continue;
            s_.callbacks[k].next = now + s_.callbacks[k].every;
            lua_rawgeti(L_, LUA_REGISTRYINDEX, s_.callbacks[k].ref);
            lua_call(L_, 0, 0);
        }
    }
    bool stop(std::uint64_t) override {
        lua_rawgeti(L_, LUA_REGISTRYINDEX, r_.until_ref);
        lua_call(L_, 0, 1);
        const bool stop = lua_toboolean(L_, -1);
        lua_pop(L_, 1);
        return stop;
    }
    bool has_progress_note() const override { return r_.progress_ref != LUA_NOREF; }
    std::string progress_note(double& fraction) override {
        lua_rawgeti(L_, LUA_REGISTRYINDEX, r_.progress_ref);
        lua_call(L_, 0, 2);
        fraction = lua_isnumber(L_, -2) ? lua_tonumber(L_, -2) : -1.0;
        std::string text = lua_isstring(L_, -1) ? lua_tostring(L_, -1) : "";
        lua_pop(L_, 2);
        return text;
    }

private:
    lua_State* L_;
    Session& s_;
    const RunRequest& r_;
};

}  // namespace

void install_signal_handlers(lua_State* L) {
    g_lua = L;
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
}

void forget_state() { g_lua = nullptr; }

bool interrupted() { return g_signal != 0; }
int interrupt_signal() { return g_signal; }
StopFlag stop_flag() { return &g_signal; }

namespace {

int observe_last(lua_State* L) {
    observe_now(L, *static_cast<Session*>(lua_touserdata(L, 1)), true);
    return 0;
}

}  // namespace

void finish_interrupted(lua_State* L) {
    g_grace = true;
    g_grace_until = std::chrono::steady_clock::now() + std::chrono::seconds(1);
    for (Session* s : live_sessions()) {
        if (s->runner.observers().empty()) continue;
        lua_pushcfunction(L, observe_last);
        lua_pushlightuserdata(L, s);
        const bool observed = lua_pcall(L, 1, 0, 0) == LUA_OK;
        if (!observed) {
            std::fprintf(stderr, "grainlab: the last observation at step %llu failed: %s\n",
                         static_cast<unsigned long long>(s->scene.steps()), lua_tostring(L, -1));
            lua_pop(L, 1);
        }
        s->runner.close_all(
            [](const std::exception& e) { std::fprintf(stderr, "grainlab: closing an output: %s\n", e.what()); });
        s->closed = true;
        std::fprintf(stderr, "grainlab: scene at step %llu: %s, outputs closed\n",
                     static_cast<unsigned long long>(s->scene.steps()),
                     observed ? "a last observation taken" : "no last observation");
    }
    g_grace = false;
}

void observe_now(lua_State* L, Session& s, bool force) {
    const Calling calling(s, L);
    s.runner.observe_now(s.scene, force);
}

std::uint64_t run(lua_State* L, Session& s, const RunRequest& request) {
    if (s.runner.running() || s.runner.observing())
        raise(L, "scene:run: the scene is already running (called from a callback?)");
    if (s.closed) raise(L, "scene:run: the scene was closed (scene:close() ended its outputs); it cannot step on");
    const Calling calling(s, L);
    LuaHooks hooks(L, s, request);
    runner::RunRequest steps;
    steps.steps = request.steps;
    steps.check_every = request.until_ref != LUA_NOREF ? request.check_every : 0;
    return s.runner.run(s.scene, steps, hooks);
}

}  // namespace grainlab::lua
