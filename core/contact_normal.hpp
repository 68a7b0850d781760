// When two shapes touch, and the normal of their contact: one rule used by
// the contact kernels, the time step, Scene::for_each_contact and
// Scene::contact_counts, so that the contacts counted, visited, stepped and
// measured are the same ones.
#pragma once

#include <cmath>

#include "core/vec2.hpp"
#include "core/wall.hpp"

namespace grainlab {

// A disk and a shape touch when the squared distance from the disk's centre
// (to the other centre, or to the closest point of a wall) is below reach^2
// (reach: the sum of the radii, or the disk's radius). Coincident points
// (distance 0) touch, with the fullest overlap.
inline bool touching(double d2, double reach) { return d2 < reach * reach; }

// Below this fraction of the reach the direction between the two points is
// round-off, or undefined at 0: the normal is then a fixed one.
constexpr double kCoincidentFraction = 1e-12;

struct ContactNormal {
    double nx, ny;   // unit normal from the disk towards the other shape
    double d;        // distance of the two points; 0 when coincident
};

// Disk-disk, from centre a to centre b (delta = b - a). Coincident centres
// push apart along x: any fixed direction gives equal and opposite forces,
// and a fixed one is reproducible.
inline ContactNormal disk_disk_normal(double dx, double dy, double d2, double reach) {
    const double d = std::sqrt(d2);
    if (d > kCoincidentFraction * reach) {
        const double inv_d = 1.0 / d;
        return {dx * inv_d, dy * inv_d, d};
    }
    return {1.0, 0.0, 0.0};
}

// Disk-wall, from the centre to its closest point on the wall (delta). A
// centre on the wall line is pushed along the wall's normal, towards the
// wall's left side (the inside of a counter-clockwise box).
inline ContactNormal disk_wall_normal(const Wall& w, Vec2 delta, double d2, double r) {
    const double d = std::sqrt(d2);
    if (d > kCoincidentFraction * r) {
        const double inv_d = 1.0 / d;
        return {delta.x * inv_d, delta.y * inv_d, d};
    }
    const Vec2 along = w.b - w.a;
    const Vec2 n = (-1.0 / norm(along)) * perp(along);
    return {n.x, n.y, 0.0};
}

}  // namespace grainlab
