// A 64-bit hash of the complete dynamic state (bit patterns, not values), for
// determinism tests: equal hashes mean bit-identical runs.
#pragma once

#include <cstdint>

#include "core/scene.hpp"

namespace grainlab {

std::uint64_t state_hash(const Scene& scene);

}  // namespace grainlab
