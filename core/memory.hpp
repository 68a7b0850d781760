// Bytes a scene holds in its arrays (capacities, so what is really allocated):
// the figure behind "memory per disk including contacts and the pair list".
#pragma once

#include <cstddef>
#include <vector>

namespace grainlab {

class Scene;

// What a vector really holds: its capacity, not its size.
template <typename T>
std::size_t capacity_bytes(const std::vector<T>& v) {
    return v.capacity() * sizeof(T);
}

struct MemoryUse {
    std::size_t bodies = 0;       // disk rows, clumps, id maps
    std::size_t pairs = 0;        // candidate pairs with their contact state
    std::size_t pair_build = 0;   // kept for reuse: the broad phase's grid, the rebuild's lists, the bound's arrays
    std::size_t total() const { return bodies + pairs + pair_build; }
};

MemoryUse memory_use(const Scene& scene);

// What any disk costs once the scene has stepped (its rows, its share of the
// pair lists): below every figure of the README's memory table (306-346 bytes).
constexpr std::size_t kMinBytesPerDisk = 300;

// The most memory this process can have: the physical memory, or less when
// an address-space or data limit (ulimit -v, -d) is set.
std::size_t memory_limit();

}  // namespace grainlab
