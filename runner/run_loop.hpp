// Running a scene: batches of core steps up to the next event (an
// observation, a caller's event, a stop check), a progress line, and a stop
// on the scene's stop flag (core/stop_flag.hpp). No Lua here: the Lua
// bindings adapt their callbacks, `until` and progress functions onto
// RunHooks (lua-bindings/lua_run.hpp), and a C++ program drives a run the
// same way (tests/runner/test_runner.cpp).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/scene.hpp"
#include "runner/observer.hpp"

namespace grainlab::runner {

inline constexpr std::uint64_t kNever = ~std::uint64_t{0};

struct RunRequest {
    std::uint64_t steps = 0;           // 0: no step limit (then a stop check is needed)
    std::uint64_t check_every = 0;     // steps between calls of RunHooks::stop; 0: never
};

// What a run asks its caller between batches; every hook is optional.
class RunHooks {
public:
    virtual ~RunHooks() = default;
    // The first step at which after_batch() has something to do.
    virtual std::uint64_t next_event() const { return kNever; }
    // After every batch (and its observations), at `step`.
    virtual void after_batch(std::uint64_t step) { (void)step; }
    // Every RunRequest::check_every steps: true ends the run.
    virtual bool stop(std::uint64_t step) {
        (void)step;
        return false;
    }
    // Extra text for the progress line and the fraction done in (0, 1]
    // (negative: unknown), asked for only when the line is printed.
    virtual bool has_progress_note() const { return false; }
    virtual std::string progress_note(double& fraction) {
        fraction = -1.0;
        return {};
    }
};

// The observers of one scene and the loop that steps it.
class Runner {
public:
    void add(std::unique_ptr<Observer> observer);
    const std::vector<std::unique_ptr<Observer>>& observers() const { return observers_; }
    bool running() const { return running_; }
    // Inside an observation: observers must not be added or closed then (the
    // list is being walked), nor the scene stepped.
    bool observing() const { return observing_; }

    // The observers due at the scene's step (all of them with `force`), each
    // at most once per step.
    void observe_now(const Scene& scene, bool force);
    // Those that `which` picks, due or not (a frame asked for now).
    void observe_these(const Scene& scene, const std::function<bool(const Observer&)>& which);

    // Steps until the request's steps are taken or hooks.stop() says so;
    // returns the steps taken. Observes before the first batch, after each
    // and (forced) at the end. Throws RunError on the stop flag, and lets
    // any exception of an observer or a hook through.
    std::uint64_t run(Scene& scene, const RunRequest& request, RunHooks& hooks);
    std::uint64_t run(Scene& scene, const RunRequest& request);

    // Closes every observer, then forgets them; a failure of one is handed
    // to `failed` and the others are closed still.
    void close_all(const std::function<void(const std::exception&)>& failed);

private:
    void check_fixed_step(Scene& scene);
    std::vector<std::unique_ptr<Observer>> observers_;
    bool running_ = false;
    bool observing_ = false;
    double dt_checked_ = 0.0;   // the fixed step last compared with the stability bound
};

}  // namespace grainlab::runner
