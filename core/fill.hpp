// Random sequential placement of non-overlapping disks in a rectangle.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "core/scene.hpp"

namespace grainlab {

struct FillDef {
    double xmin = 0, ymin = 0, xmax = 0, ymax = 0;   // region the disks lie inside
    std::size_t count = 0;
    double rmin = 0, rmax = 0;                       // radius uniform in [rmin, rmax]
    std::uint64_t seed = 1;
    std::uint32_t material = 0;
    std::size_t max_attempts = 0;                    // per disk; 0: a default
    // Place clumps of this template instead of disks: equal-area radius uniform
    // in [rmin, rmax], orientation uniform in [0, 2 pi).
    std::optional<std::uint32_t> clump_template;
};

// Adds the disks to `scene` (ids returned in creation order). Existing disks
// are avoided too. Throws InputError if the region cannot take them, and
// Stopped on the scene's stop flag; either way nothing is added.
std::vector<std::uint32_t> fill_disks(Scene& scene, const FillDef& def);

}  // namespace grainlab
