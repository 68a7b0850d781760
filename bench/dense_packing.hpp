// The benchmark packing: N disks of radius 0.75-1.0 mm in a box of aspect 1:2
// (5792 disks: the paper's 90 x 180 mm sample), made dense by radius
// expansion without friction, then given the requested friction.
#pragma once

#include <cstddef>
#include <memory>

#include "core/scene.hpp"

namespace grainlab::bench {

struct PackingSpec {
    std::size_t count = 5792;
    double friction = 0.5;
    double rolling_friction = 0.0;    // mu_r; the paper's RL set uses k_r = 500 N m
    double rolling_stiffness = 0.0;
    double local_damping = 0.7;
    std::uint64_t seed = 1;
    double clump_delta = 0.0;         // > 0: binary clumps of this spacing instead of disks
};

struct Packing {
    std::unique_ptr<Scene> scene;
    std::uint32_t top_wall = 0;
    double width = 0, height = 0;
};

// Box size for `count` disks at the paper's density (90 x 180 mm for 5792).
double box_width(std::size_t count);

Packing make_dense_packing(const PackingSpec& spec);

// At least `count` disks made of copies of `tile` side by side in a box of
// aspect 1:2 (tiles and box without inner walls): a dense packing of a
// million disks without running radius expansion at that size.
Packing make_tiled_packing(const Packing& tile, std::size_t count);

// Move the top wall down at `speed` [m/s]. The same speed at every size (not
// the same strain rate): disks then move as far per step near the wall, and
// the pair list is rebuilt about as often, at 1k disks as at 1M.
void start_compression(Packing& p, double speed);

}  // namespace grainlab::bench
