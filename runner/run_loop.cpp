#include "runner/run_loop.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "core/error.hpp"
#include "core/stop_flag.hpp"
#include "runner/progress.hpp"

namespace grainlab::runner {

namespace {

// Keeps batches short enough (~0.2 s) that progress and interrupts are timely.
std::uint64_t batch_cap(double steps_per_second) {
    return std::clamp<std::uint64_t>(std::uint64_t(0.2 * steps_per_second), 1, 1000000);
}

// Sets a flag for the extent of a scope, restoring what it was.
struct Raised {
    explicit Raised(bool& flag) : flag_(flag), was_(flag) { flag_ = true; }
    ~Raised() { flag_ = was_; }
    bool& flag_;
    bool was_;
};

}  // namespace

void Runner::add(std::unique_ptr<Observer> observer) { observers_.push_back(std::move(observer)); }

void Runner::observe_now(const Scene& scene, bool force) {
    const Raised observing(observing_);
    const std::uint64_t now = scene.steps();
    for (auto& o : observers_) {
        if ((now >= o->next || force) && o->last != now) {
            o->observe(scene);
            o->last = now;
        }
        if (now >= o->next) o->next = now + o->every() - (now - o->next) % o->every();
    }
}

void Runner::observe_these(const Scene& scene, const std::function<bool(const Observer&)>& which) {
    const Raised observing(observing_);
    const std::uint64_t now = scene.steps();
    for (auto& o : observers_) {
        if (o->last == now || !which(*o)) continue;
        o->observe(scene);
        o->last = now;
    }
}

void Runner::close_all(const std::function<void(const std::exception&)>& failed) {
    for (auto& o : observers_) {
        try {
            o->close();
        } catch (const std::exception& e) {
            failed(e);
        }
    }
    observers_.clear();
}

// A fixed step above the rigorous bound (2 / omega_max, core/time_step.hpp) is
// allowed, but it usually ends many steps later in "left the domain", far
// from its cause: said once per value of the step, when it is first used.
void Runner::check_fixed_step(Scene& scene) {
    const double dt = scene.settings().dt;
    if (dt <= 0 || dt == dt_checked_) return;
    dt_checked_ = dt;
    const StepBound bound = scene.step_bound();
    if (dt > bound.critical_dt)
        std::fprintf(stderr,
                     "grainlab: warning: step %llu: the fixed dt = %g s is %.3g times the rigorous stability "
                     "bound %g s (body %u limits it); the run may blow up (dt = 0 chooses the step)\n",
                     static_cast<unsigned long long>(scene.steps()), dt, dt / bound.critical_dt, bound.critical_dt,
                     bound.limiting_body);
}

std::uint64_t Runner::run(Scene& scene, const RunRequest& request) {
    RunHooks none;
    return run(scene, request, none);
}

std::uint64_t Runner::run(Scene& scene, const RunRequest& request, RunHooks& hooks) {
    const Raised running(running_);
    check_fixed_step(scene);
    const std::uint64_t first = scene.steps();
    const std::uint64_t end = request.steps ? first + request.steps : kNever;
    std::uint64_t next_check = request.check_every ? first + request.check_every : end;
    Progress progress(first, request.steps);
    double rate = 1000.0;
    observe_now(scene, false);
    while (scene.steps() < end) {
        std::uint64_t next = std::min({end, next_check, hooks.next_event()});
        for (const auto& o : observers_) next = std::min(next, o->next);
        const std::uint64_t batch = std::min(std::max<std::uint64_t>(next, scene.steps() + 1) - scene.steps(),
                                             batch_cap(rate));
        const auto t0 = std::chrono::steady_clock::now();
        scene.step(batch);
        const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (secs > 0) rate = 0.7 * rate + 0.3 * double(batch) / secs;

        const std::uint64_t now = scene.steps();
        observe_now(scene, false);
        hooks.after_batch(now);
        if (request.check_every && now >= next_check) {
            next_check = now + request.check_every;
            if (hooks.stop(now)) break;
        }
        if (const int sig = stop_requested(scene.stop_flag())) {
            // The last observation and the closing are the caller's (for the
            // Lua bindings: finish_interrupted, for every scene).
            progress.finish();
            throw RunError(message("interrupted by signal ", sig, " at step ", now));
        }
        if (hooks.has_progress_note() && progress.due()) {
            double fraction = -1.0;
            const std::string note = hooks.progress_note(fraction);
            progress.update(now, scene.time(), note, fraction);
        } else {
            progress.update(now, scene.time());
        }
    }
    progress.finish();
    observe_now(scene, true);
    return scene.steps() - first;
}

}  // namespace grainlab::runner
