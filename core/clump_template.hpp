// Rigid clumps of overlapping disks: the shape is a template (member offsets
// and radii, mass properties of the union) shared by every instance, which
// only adds a scale, a position and an orientation.
#pragma once

#include <string>
#include <vector>

#include "core/vec2.hpp"

namespace grainlab {

struct MemberDisk {
    Vec2 offset;     // from the clump's centroid, in the clump's frame
    double radius;
};

// Area, centroid and polar moment of area (about the centroid) of the union
// of disks, the overlaps counted once. Exact up to round-off: Green's theorem
// over the arcs of each circle that no other disk covers.
struct UnionProperties {
    double area = 0.0;
    Vec2 centroid;
    double polar_moment = 0.0;   // integral of |x - centroid|^2 over the union
};
UnionProperties union_properties(const std::vector<MemberDisk>& disks);

struct ClumpTemplate {
    std::vector<MemberDisk> members;   // offsets relative to the centroid
    double area = 0.0;                 // at scale 1
    double polar_moment = 0.0;         // about the centroid, at scale 1
    double equal_area_radius = 0.0;    // sqrt(area / pi), at scale 1
    std::string name;
};

// Shifts the members so that the union's centroid is the origin.
ClumpTemplate make_clump_template(std::vector<MemberDisk> members, std::string name = {});

// Two disks of radius R1 with centres delta R1 apart along x, scaled so that
// the union has the area of a unit disk (equal-area radius R2 = 1).
ClumpTemplate binary_clump_template(double delta);

}  // namespace grainlab
