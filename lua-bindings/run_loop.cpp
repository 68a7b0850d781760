#include "lua-bindings/run_loop.hpp"

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>

#include "core/error.hpp"
#include "lua-bindings/lua_util.hpp"
#include "lua-bindings/progress.hpp"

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

// Keeps batches short enough (~0.2 s) that progress and interrupts are timely.
std::uint64_t batch_cap(double steps_per_second) {
    return std::clamp<std::uint64_t>(std::uint64_t(0.2 * steps_per_second), 1, 1000000);
}

struct RunningFlag {
    explicit RunningFlag(Session& s) : s_(s) { s_.running = true; }
    ~RunningFlag() { s_.running = false; }
    Session& s_;
};

// A fixed step above the rigorous bound (2 / omega_max, core/time_step.hpp) is
// allowed, but it usually ends many steps later in "left the domain", far
// from its cause: said once per value of the step, when it is first used.
void check_fixed_step(Session& s) {
    const double dt = s.scene.settings().dt;
    if (dt <= 0 || dt == s.dt_checked) return;
    s.dt_checked = dt;
    const StepBound bound = s.scene.step_bound();
    if (dt > bound.critical_dt)
        std::fprintf(stderr,
                     "grainlab: warning: step %llu: the fixed dt = %g s is %.3g times the rigorous stability "
                     "bound %g s (body %u limits it); the run may blow up (dt = 0 chooses the step)\n",
                     static_cast<unsigned long long>(s.scene.steps()), dt, dt / bound.critical_dt,
                     bound.critical_dt, bound.limiting_body);
}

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
        if (s->observers.empty()) continue;
        lua_pushcfunction(L, observe_last);
        lua_pushlightuserdata(L, s);
        const bool observed = lua_pcall(L, 1, 0, 0) == LUA_OK;
        if (!observed) {
            std::fprintf(stderr, "grainlab: the last observation at step %llu failed: %s\n",
                         static_cast<unsigned long long>(s->scene.steps()), lua_tostring(L, -1));
            lua_pop(L, 1);
        }
        for (auto& o : s->observers) {
            try {
                o->close();
            } catch (const std::exception& e) {
                std::fprintf(stderr, "grainlab: closing an output: %s\n", e.what());
            }
        }
        s->observers.clear();
        s->closed = true;
        std::fprintf(stderr, "grainlab: scene at step %llu: %s, outputs closed\n",
                     static_cast<unsigned long long>(s->scene.steps()),
                     observed ? "a last observation taken" : "no last observation");
    }
    g_grace = false;
}

void observe_now(lua_State* L, Session& s, bool force) {
    // Session::observing: a history column must not change s.observers under this loop.
    struct Observing {
        Session& s;
        bool was;
        ~Observing() { s.observing = was; }
    } observing{s, s.observing};
    s.observing = true;
    const std::uint64_t now = s.scene.steps();
    for (auto& o : s.observers) {
        if ((now >= o->next || force) && o->last != now) {
            o->observe(L, s);
            o->last = now;
        }
        if (now >= o->next) o->next = now + o->every() - (now - o->next) % o->every();
    }
}

std::uint64_t run(lua_State* L, Session& s, const RunRequest& request) {
    if (s.running || s.observing) raise(L, "scene:run: the scene is already running (called from a callback?)");
    if (s.closed) raise(L, "scene:run: the scene was closed (scene:close() ended its outputs); it cannot step on");
    RunningFlag flag(s);
    check_fixed_step(s);
    Scene& scene = s.scene;
    const std::uint64_t first = scene.steps();
    const std::uint64_t end = request.steps ? first + request.steps : ~std::uint64_t{0};
    std::uint64_t next_check = request.until_ref != LUA_NOREF ? first + request.check_every : end;
    Progress progress(first, request.steps);
    double rate = 1000.0;
    observe_now(L, s, false);
    while (scene.steps() < end) {
        std::uint64_t next = std::min(end, next_check);
        for (const auto& o : s.observers) next = std::min(next, o->next);
        for (const auto& c : s.callbacks) next = std::min(next, c.next);
        const std::uint64_t batch = std::min(std::max<std::uint64_t>(next, scene.steps() + 1) - scene.steps(),
                                             batch_cap(rate));
        const auto t0 = std::chrono::steady_clock::now();
        scene.step(batch);
        const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (secs > 0) rate = 0.7 * rate + 0.3 * double(batch) / secs;

        const std::uint64_t now = scene.steps();
        observe_now(L, s, false);
        for (std::size_t k = 0; k < s.callbacks.size(); ++k) {
            if (now < s.callbacks[k].next) continue;
            s.callbacks[k].next = now + s.callbacks[k].every;
            lua_rawgeti(L, LUA_REGISTRYINDEX, s.callbacks[k].ref);
            lua_call(L, 0, 0);
        }
        if (request.until_ref != LUA_NOREF && now >= next_check) {
            next_check = now + request.check_every;
            lua_rawgeti(L, LUA_REGISTRYINDEX, request.until_ref);
            lua_call(L, 0, 1);
            const bool stop = lua_toboolean(L, -1);
            lua_pop(L, 1);
            if (stop) break;
        }
        if (interrupted()) {
            // The last observation and the closing are finish_interrupted's, for every scene.
            progress.finish();
            throw RunError(message("interrupted by signal ", interrupt_signal(), " at step ", now));
        }
        if (request.progress_ref != LUA_NOREF && progress.due()) {
            lua_rawgeti(L, LUA_REGISTRYINDEX, request.progress_ref);
            lua_call(L, 0, 2);
            const double fraction = lua_isnumber(L, -2) ? lua_tonumber(L, -2) : -1.0;
            const std::string text = lua_isstring(L, -1) ? lua_tostring(L, -1) : "";
            lua_pop(L, 2);
            progress.update(now, scene.time(), text, fraction);
        } else {
            progress.update(now, scene.time());
        }
    }
    progress.finish();
    observe_now(L, s, true);
    return scene.steps() - first;
}

}  // namespace grainlab::lua
