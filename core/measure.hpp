// Scene-wide measurements that need no bookkeeping during the step.
#pragma once

#include "core/scene.hpp"

namespace grainlab {

// 1/2 sum (m v^2 + I w^2) with the half-step velocities.
double kinetic_energy(const Scene& scene);

struct ContactCounts {
    std::size_t disk_disk = 0, disk_wall = 0;
};
ContactCounts contact_counts(const Scene& scene);

// Mean number of contacts per body, (2 N_disk-disk + N_disk-wall) / N_bodies
// (a clump touching another through two member pairs counts two).
double coordination_number(const Scene& scene);

}  // namespace grainlab
