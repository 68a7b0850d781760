// A convex region of the plane for measurements over part of a sample (the
// inside of a shear cell away from its walls).
#pragma once

#include <vector>

#include "core/vec2.hpp"

namespace grainlab {

struct ConvexRegion {
    std::vector<Vec2> vertices;   // counter-clockwise
    bool contains(Vec2 p) const;  // boundary included
    double area() const;
};

// Checks that the vertices form a convex, counter-clockwise polygon of at
// least three vertices; throws InputError naming `where` and the vertex.
ConvexRegion convex_region(std::vector<Vec2> vertices, const char* where);

// The region shrunk by `band` (each edge moved inwards by band, consecutive
// edges intersected). Throws InputError if the band leaves nothing.
ConvexRegion inset(const ConvexRegion& r, double band);

}  // namespace grainlab
