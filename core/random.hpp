// Seeded random numbers whose sequence is fixed by this code alone (the
// standard distributions may differ between library versions).
#pragma once

#include <cstdint>
#include <random>

namespace grainlab {

class Random {
public:
    explicit Random(std::uint64_t seed) : engine_(seed) {}
    // Uniform in [0, 1) with 53 random bits.
    double uniform() { return double(engine_() >> 11) * 0x1.0p-53; }
    double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

private:
    std::mt19937_64 engine_;
};

}  // namespace grainlab
