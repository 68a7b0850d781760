// How many of the team's threads the next step uses. Results are the same
// bits for any count (core/thread_team.hpp), so the count may follow the
// machine: the governor times the parallel stages of each step, keeps to the
// count whose steps are fastest (a running mean over windows of steps), and now
// and then tries another for a few steps (the first step after a change of
// count, which moves the rows between the cores' caches, not measured). Each
// losing trial doubles the wait before that count is tried again, so on a
// machine where a second thread does not pay (a busy core: every stage then
// waits for a descheduled worker) the steps run on one thread at the cost of a
// rare trial of three steps, and on a quiet machine on all of them. The trials
// are short because a whole window of the losing count was what they cost:
// 100k disks, a fresh scene's first 800 steps, 4-5% of the time on a quiet
// machine (a window of one thread at 1.8x the cost, three times) and 10%
// beside a busy core (its first four windows on two threads before one was
// tried).
#pragma once

#include <array>
#include <cstdint>

#include "core/thread_team.hpp"

namespace grainlab {

class ThreadGovernor {
public:
    static constexpr unsigned kMaxThreads = ThreadTeam::kMaxThreads;
    static constexpr unsigned kWindow = 16;          // steps per measurement of the count in use
    static constexpr unsigned kTrialSteps = 2;       // steps of a trial, and of a count's first measurement
    static constexpr double kHopeless = 4.0;         // a trial's step this much slower than the best ends it
    static constexpr std::uint64_t kFirstTrial = 1;  // windows before a count is first tried, and after it wins
    static constexpr std::uint64_t kLongestWait = 1024;   // windows between trials of a losing count

    // Up to `threads` (1 .. kMaxThreads), starting with one.
    void reset(unsigned threads);
    unsigned max_threads() const { return max_; }
    // The count for the next step.
    unsigned threads() const { return current_; }
    // The seconds the last step's parallel stages took on threads() threads.
    void record(double seconds);

private:
    void end_window();
    void choose_next();

    unsigned max_ = 1, best_ = 1, current_ = 1;
    bool trial_ = false;
    bool switched_ = false;   // the next step is the first on a new count: not measured
    unsigned steps_ = 0;
    double seconds_ = 0.0;
    std::uint64_t window_ = 0;
    // Per count: seconds per step (0: not measured yet), the window of its
    // next trial, the wait after that.
    std::array<double, kMaxThreads + 1> per_step_{};
    std::array<std::uint64_t, kMaxThreads + 1> next_trial_{}, wait_{};
};

}  // namespace grainlab
