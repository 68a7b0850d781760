// Measurements of the particles' motion over a region, with Eigen's least
// squares. Measurement functions: called between batches of steps, never in
// the step's hot loop.
#pragma once

#include <cstddef>
#include <vector>

#include "core/region.hpp"
#include "core/scene.hpp"
#include "core/tensor2.hpp"

namespace grainlab {

// Best fit of the affine field v(x) = v_c + L (x - x_c) to bodies' velocities
// in the least-squares sense (x_c the mean position): L_ij = d v_i / d x_j.
struct VelocityFit {
    Tensor2 gradient;
    Vec2 centroid, velocity;     // x_c, v_c
    std::size_t bodies = 0;
    double rms_residual = 0.0;   // sqrt(mean |v - fit|^2) [m/s]
};
// Throws InputError with fewer than 3 points or points on one line.
VelocityFit fit_velocity_gradient(const std::vector<Vec2>& x, const std::vector<Vec2>& v);

// The fit over the bodies (free disks and clumps, by their centroids and
// velocities) whose centroid lies in `region`.
VelocityFit body_velocity_gradient(const Scene& scene, const ConvexRegion& region);

}  // namespace grainlab
