#include "core/thread_governor.hpp"

#include <algorithm>

namespace grainlab {

namespace {
// The counts worth trying below `max`: max, max/2, max/4, ... 1.
bool candidate(unsigned count, unsigned max) {
    for (unsigned c = max; c >= 1; c /= 2)
        if (c == count) return true;
    return false;
}
}  // namespace

void ThreadGovernor::reset(unsigned threads) {
    if (threads == max_) return;
    *this = ThreadGovernor{};
    // One thread first: its two steps cost little where more threads pay, and
    // where they do not (a busy core) no step waits for a descheduled worker
    // before the governor knows it.
    max_ = std::clamp(threads, 1u, kMaxThreads);
    best_ = current_ = 1;
    for (unsigned c = 1; c <= max_; ++c) {
        wait_[c] = kFirstTrial;
        next_trial_[c] = kFirstTrial;
    }
}

void ThreadGovernor::record(double seconds) {
    if (max_ == 1) return;
    const bool hopeless_step = trial_ && per_step_[best_] > 0.0 && seconds > kHopeless * per_step_[best_];
    if (switched_) {
        // The first step on a new count moves the rows between the cores' caches
        // (5792 disks in the host's slow mode: about two steps' worth), which a
        // short trial would count against the new count and a window after a
        // trial against the old: it is not measured, unless it shows a trial
        // hopeless on its own (a descheduled worker).
        switched_ = false;
        if (!hopeless_step) return;
    }
    seconds_ += seconds;
    ++steps_;
    // A trial, like a count's first measurement, lasts kTrialSteps steps; one
    // with a hopelessly slow step (a descheduled worker) ends there.
    const bool short_window = trial_ || per_step_[current_] == 0.0;
    if (steps_ == (short_window ? kTrialSteps : kWindow) || hopeless_step) end_window();
}

void ThreadGovernor::end_window() {
    const double per_step = seconds_ / steps_;
    double& mean = per_step_[current_];
    if (trial_) {
        // A trial wins when it beats the best count: then it is tried soon
        // again if it loses residence; a loser waits twice as long each time.
        wait_[current_] = per_step < per_step_[best_] ? kFirstTrial : std::min(2 * wait_[current_], kLongestWait);
        mean = per_step;
        trial_ = false;
    } else {
        // The count in use: a running mean, so that one odd window does not
        // decide, yet a lasting change (a competing process) shows within a few.
        mean = mean > 0.0 ? 0.5 * (mean + per_step) : per_step;
    }
    next_trial_[current_] = window_ + wait_[current_];
    for (unsigned c = 1; c <= max_; ++c)
        if (candidate(c, max_) && per_step_[c] > 0.0 && per_step_[c] < per_step_[best_]) best_ = c;
    ++window_;
    steps_ = 0;
    seconds_ = 0.0;
    choose_next();
}

void ThreadGovernor::choose_next() {
    const unsigned before = current_;
    current_ = best_;
    for (unsigned c = 1; c <= max_; ++c) {
        if (c == best_ || !candidate(c, max_) || next_trial_[c] > window_) continue;
        current_ = c;
        trial_ = true;
        break;
    }
    switched_ = current_ != before;
}

}  // namespace grainlab
