// What made an output file, for the root attributes of every history: the
// attributes known when the run began (the Lua bindings add grainlab's
// version and commit, the script and its SHA-256 and the parameters:
// lua-bindings/provenance.hpp), and the end time added when it is closed.
#pragma once

#include <chrono>
#include <string>

#include "io/hdf5_history.hpp"

namespace grainlab::runner {

struct Provenance {
    io::AttributeList attributes;
    std::chrono::steady_clock::time_point started = std::chrono::steady_clock::now();
    // `attributes` plus ended_at (UTC, ISO 8601) and wall_seconds, as of now.
    io::AttributeList ended() const;
};

// Now, UTC, ISO 8601 to the second: "2026-12-16T08:03:14Z".
std::string utc_now();

}  // namespace grainlab::runner
