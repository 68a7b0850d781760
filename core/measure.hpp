// Scene-wide measurements that need no bookkeeping during the step.
#pragma once

#include "core/region.hpp"
#include "core/scene.hpp"
#include "core/tensor2.hpp"

namespace grainlab {

// 1/2 sum (m v^2 + I w^2) with the half-step velocities.
double kinetic_energy(const Scene& scene);

inline ContactCounts contact_counts(const Scene& scene) { return scene.contact_counts(); }

// Mean number of contacts per body, (2 N_disk-disk + N_disk-wall) / N_bodies
// (a clump touching another through two member pairs counts two).
double coordination_number(const Scene& scene);

// Average stress over area A from the contacts (Love-Weber), compression
// positive: sigma = -(1/A) sum over bodies and their contacts f (x) (x_c - x_body),
// with x_body the body's centroid (a clump's, for its members). For a
// disk-disk contact this is f (x) l with l the branch vector between centroids.
using StressTensor = Tensor2;
StressTensor contact_stress(const Scene& scene, double area);
// The same sum over the bodies whose centroid lies in `region` (each body's
// share of its contacts, walls' contacts included), over the region's area:
// the stress of a sub-sample away from the walls.
StressTensor contact_stress(const Scene& scene, const ConvexRegion& region);

// Mean magnitude of the net force on a body (contacts + gravity + applied
// loads, elastic contact forces) over the mean magnitude of a contact force:
// a quasi-static packing has a small ratio.
double unbalanced_force_ratio(const Scene& scene);

// Elastic energy stored in the contacts' normal and shear springs,
// sum F_n^2 / (2 k_n) + F_s^2 / (2 k_s) (rolling springs not included): the
// scale a quiescence test compares the kinetic energy with.
double contact_elastic_energy(const Scene& scene);

// Disk-disk overlaps (clump members included) relative to the smaller
// radius of the pair: how far a packing is from rigid grains.
struct OverlapStats {
    double max = 0.0, mean = 0.0;
    std::size_t contacts = 0;
};
OverlapStats disk_overlaps(const Scene& scene);

}  // namespace grainlab
