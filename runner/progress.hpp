// The progress line of long runs: step, simulated time, steps/s and ETA.
// On a terminal it is redrawn in place a few times a second; into a file it
// is a sparse line now and then. Quiet for runs shorter than a few seconds.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

namespace grainlab::runner {

class Progress {
public:
    Progress(std::uint64_t first_step, std::uint64_t target_steps);   // target 0: unknown
    // `fraction` in (0, 1] (negative: unknown) gives the ETA when the step target does not.
    void update(std::uint64_t step, double time, const std::string& extra = {}, double fraction = -1.0);
    // True when update() would print now (so that a caller computes `extra` only then).
    bool due() const;
    void finish();

private:
    using Clock = std::chrono::steady_clock;
    Clock::time_point start_, last_;
    std::uint64_t first_, target_;
    bool tty_, shown_ = false;
};

}  // namespace grainlab::runner
