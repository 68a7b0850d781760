// Disk state in the layout the hot loops want. The contact kernel gathers one
// 64-byte DiskKin per pair end (one cache line), accumulates into Load, and the
// integrator streams both; everything else a disk has lives in cold arrays.
#pragma once

#include <cstdint>
#include <vector>

#include "core/vec2.hpp"

namespace grainlab {

// Which degrees of freedom are held at their current velocity.
enum Fixity : std::uint32_t { kFreeAll = 0, kFixX = 1, kFixY = 2, kFixRotation = 4 };

struct alignas(64) DiskKin {
    double x, y;      // centre [m]
    double vx, vy;    // velocity at the last half step [m/s]
    double w;         // angular velocity [rad/s]
    double r;         // radius [m]
    double m;         // mass [kg], read by viscous damping
    std::uint32_t mat;
    std::uint32_t fixity;
};
static_assert(sizeof(DiskKin) == 64, "DiskKin must fill one cache line");

struct Load {
    double fx = 0.0, fy = 0.0, t = 0.0;
};

struct DiskStore {
    std::vector<DiskKin> kin;
    std::vector<Load> load;
    std::vector<double> inv_mass, inv_inertia, angle;
    std::vector<Vec2> origin;          // centre at creation, for displacement output
    std::vector<Vec2> ref;             // centre at the last pair-list build
    std::vector<std::uint32_t> id;     // stable id of each row
    std::vector<Load> applied;         // constant user loads; empty until one is set
    std::vector<std::uint32_t> clump;  // clump index of a member disk, 0xffffffff for a free disk

    std::size_t size() const { return kin.size(); }
    void push(const DiskKin& k, double inertia, std::uint32_t body_id, std::uint32_t clump_index = 0xffffffffu);
    // Row k of the result is row order[k] of this store.
    void permute(const std::vector<std::uint32_t>& order);
};

}  // namespace grainlab
