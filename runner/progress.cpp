#include "runner/progress.hpp"

#include <unistd.h>

#include <cstdio>

namespace grainlab::runner {

namespace {
constexpr double kQuietSeconds = 3.0;     // no line for shorter runs
constexpr double kTtyPeriod = 0.25;       // redraw period on a terminal
constexpr double kFilePeriod = 30.0;      // line period into a file
}  // namespace

Progress::Progress(std::uint64_t first_step, std::uint64_t target_steps)
    : start_(Clock::now()), last_(start_), first_(first_step), target_(target_steps), tty_(isatty(2) != 0) {}

bool Progress::due() const {
    const auto now = Clock::now();
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double since = std::chrono::duration<double>(now - last_).count();
    return elapsed >= kQuietSeconds && since >= (tty_ ? kTtyPeriod : kFilePeriod);
}

void Progress::update(std::uint64_t step, double time, const std::string& extra, double fraction) {
    if (!due()) return;
    const auto now = Clock::now();
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    last_ = now;
    const double rate = double(step - first_) / elapsed;
    char eta[32] = "";
    if (fraction > 0 && fraction <= 1)
        std::snprintf(eta, sizeof eta, "  ETA %.0f s", elapsed * (1.0 - fraction) / fraction);
    else if (target_ > step - first_ && rate > 0)
        std::snprintf(eta, sizeof eta, "  ETA %.0f s", double(target_ - (step - first_)) / rate);
    std::fprintf(stderr, "%sstep %llu  t = %.6g s  %.0f steps/s%s%s%s", tty_ ? "\r\033[K" : "",
                 static_cast<unsigned long long>(step), time, rate, eta, extra.empty() ? "" : "  ",
                 extra.c_str());
    if (!tty_) std::fputc('\n', stderr);
    std::fflush(stderr);
    shown_ = true;
}

void Progress::finish() {
    if (shown_ && tty_) std::fputc('\n', stderr);
    shown_ = false;
}

}  // namespace grainlab::runner
