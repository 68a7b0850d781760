// Rigid clumps: one rigid body per instance, its member disks living in the
// DiskStore (after the free disks) so that the contact kernels treat them as
// disks. Each step the clump stage gathers the members' loads onto the body,
// integrates it, and puts the members back in place.
#pragma once

#include <cmath>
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
    std::vector<Vec2> rot;                     // (cos, sin) of angle, advanced with it
    std::vector<double> mass, inertia, inv_mass, inv_inertia;
    std::vector<Load> applied;                 // empty until one is set
    // Members, CSR by clump: rows in the DiskStore and offsets (scaled, in the clump frame).
    std::vector<std::uint32_t> first;          // size clumps + 1
    std::vector<std::uint32_t> member_row;
    std::vector<Vec2> member_offset;

    std::size_t size() const { return id.size(); }
    // Clump k of the result is clump order[k] of this store (members follow).
    void permute(const std::vector<std::uint32_t>& order);
};

// (cos, sin) of `r`'s angle turned by the small angle d: a rotation by d's
// Taylor series (|d| <= 1e-2: error below 1e-17), renormalised by one Newton
// step, so a step costs no sin/cos; larger turns use the library.
inline Vec2 turned(Vec2 r, double d) {
    double c, s;
    if (d > -1e-2 && d < 1e-2) {
        const double d2 = d * d;
        c = 1.0 - d2 * (0.5 - d2 * (1.0 / 24.0 - d2 / 720.0));
        s = d * (1.0 - d2 * (1.0 / 6.0 - d2 * (1.0 / 120.0 - d2 / 5040.0)));
    } else {
        c = std::cos(d);
        s = std::sin(d);
    }
    Vec2 out = rotate(r, c, s);
    return (0.5 * (3.0 - dot(out, out))) * out;
}

}  // namespace grainlab
