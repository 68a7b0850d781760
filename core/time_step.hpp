// The critical time step from the scene. The leapfrog scheme is stable while
// dt < 2 / omega_max, where omega_max^2 is the largest eigenvalue of the
// mass-normalised stiffness matrix of the contact network. We bound that
// eigenvalue by Gershgorin's theorem (largest absolute row sum), assembling
// the rows from every candidate pair of the Verlet list, not only the touching
// ones: no pair outside the list can touch before the next rebuild, so the
// bound holds until then. Translational (k_n, k_s) and rotational
// (k_s arm^2, and the rolling stiffness k_r) enter through the same rows.
#pragma once

#include <vector>

#include "core/clumps.hpp"
#include "core/contacts.hpp"
#include "core/disks.hpp"
#include "core/material.hpp"
#include "core/wall.hpp"

namespace grainlab {

struct StepBound {
    double omega_max = 0.0;      // rad/s, upper bound
    double critical_dt = 0.0;    // 2 / omega_max, reduced for viscous damping
    std::uint32_t limiting_body = 0;
};

// For a clump, the rows are its centroid's: each member contact enters with
// its arm r_c from the centroid, k_n (r_c x n)^2 + k_s (r_c x t)^2 + k_r.
StepBound critical_step(const DiskStore& disks, const ClumpStore& clumps, const std::vector<Wall>& walls,
                        const MaterialTable& materials, const DiskPairs& disk_pairs, const WallPairs& wall_pairs);

}  // namespace grainlab
