// Rigid clumps: one rigid body per instance, its member disks living in the
// DiskStore (after the free disks) so that the contact kernels treat them as
// disks. Each step the clump stage gathers the members' loads onto the body,
// integrates it, and puts the members back in place.
#pragma once

#include <cstdint>
#include <vector>

#include "core/clump_template.hpp"
#include "core/disks.hpp"
#include "core/vec2.hpp"

namespace grainlab {

constexpr std::uint32_t kNoClump = 0xffffffffu;

struct ClumpStore {
    std::vector<std::uint32_t> id, tmpl, fixity;
    std::vector<double> scale;                 // equal-area radius / template's
    std::vector<Vec2> pos, vel;                // centroid, its velocity (half step)
    std::vector<double> angle, w;
    std::vector<double> mass, inertia, inv_mass, inv_inertia;
    std::vector<Load> applied;                 // empty until one is set
    // Members, CSR by clump: rows in the DiskStore and offsets (scaled, in the clump frame).
    std::vector<std::uint32_t> first;          // size clumps + 1
    std::vector<std::uint32_t> member_row;
    std::vector<Vec2> member_offset;

    std::size_t size() const { return id.size(); }
};

}  // namespace grainlab
