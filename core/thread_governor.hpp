// How many of the team's threads the next step uses. Results are the same
// bits for any count (core/thread_team.hpp), so the count may follow the
// machine: the governor times the parallel stages of each step, keeps to the
// count whose steps are fastest, and now and then tries another for a window
// of steps. A trial that runs twice as slow as the best count is cut short,
// and each losing trial doubles the wait before that count is tried again, so
// on a machine where a second thread does not pay (a busy core: every stage
// then waits for a descheduled worker) the steps run on one thread at the
// cost of a rare short trial, and on a quiet machine on all of them.
#pragma once

#include <array>
#include <cstdint>

#include "core/thread_team.hpp"

namespace grainlab {

class ThreadGovernor {
public:
    static constexpr unsigned kMaxThreads = ThreadTeam::kMaxThreads;
    static constexpr unsigned kWindow = 16;          // steps per measurement
    static constexpr std::uint64_t kFirstTrial = 4;  // windows before a count is first tried
    static constexpr std::uint64_t kLongestWait = 1024;   // windows between trials of a losing count

    // Up to `threads` (1 .. kMaxThreads), starting with all of them.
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
    unsigned steps_ = 0;
    double seconds_ = 0.0;
    std::uint64_t window_ = 0;
    // Per count: seconds per step (0: not measured yet), the window of its
    // next trial, the wait after that.
    std::array<double, kMaxThreads + 1> per_step_{};
    std::array<std::uint64_t, kMaxThreads + 1> next_trial_{}, wait_{};
};

}  // namespace grainlab
