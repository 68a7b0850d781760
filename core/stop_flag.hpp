// Long loops of the core (a fill, a batch of steps) poll a flag that the
// program sets from its SIGINT/SIGTERM handler; the core knows nothing of
// signals. They stop at a consistent point (between two steps, between two
// placements) by throwing Stopped.
#pragma once

#include <csignal>

#include "core/error.hpp"

namespace grainlab {

using StopFlag = const volatile std::sig_atomic_t*;

class Stopped : public RunError {
public:
    using RunError::RunError;
};

// The flag's value (the signal number), 0 when no stop is asked for.
inline int stop_requested(StopFlag flag) { return flag ? static_cast<int>(*flag) : 0; }

}  // namespace grainlab
