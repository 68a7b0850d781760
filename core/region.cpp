#include "core/region.hpp"

#include <cmath>

#include "core/error.hpp"

namespace grainlab {

bool ConvexRegion::contains(Vec2 p) const {
    const std::size_t n = vertices.size();
    for (std::size_t k = 0; k < n; ++k) {
        const Vec2 a = vertices[k], b = vertices[(k + 1) % n];
        if (cross(b - a, p - a) < 0) return false;
    }
    return true;
}

double ConvexRegion::area() const {
    double twice = 0.0;
    const std::size_t n = vertices.size();
    for (std::size_t k = 0; k < n; ++k) twice += cross(vertices[k], vertices[(k + 1) % n]);
    return 0.5 * twice;
}

ConvexRegion convex_region(std::vector<Vec2> vertices, const char* where) {
    require(vertices.size() >= 3, where, "region", "at least 3 vertices", vertices.size());
    const std::size_t n = vertices.size();
    for (std::size_t k = 0; k < n; ++k) {
        const Vec2 a = vertices[k], b = vertices[(k + 1) % n], c = vertices[(k + 2) % n];
        require(std::isfinite(a.x) && std::isfinite(a.y), where, "region vertex", "finite, vertex", k + 1);
        require(cross(b - a, c - b) > 0, where, "region", "convex and counter-clockwise, turning right at vertex",
                (k + 1) % n + 1);
    }
    return ConvexRegion{std::move(vertices)};
}

ConvexRegion inset(const ConvexRegion& r, double band) {
    const std::size_t n = r.vertices.size();
    // Edge k, moved inwards: the point p_k and direction d_k.
    std::vector<Vec2> p(n), d(n);
    for (std::size_t k = 0; k < n; ++k) {
        const Vec2 a = r.vertices[k], b = r.vertices[(k + 1) % n];
        d[k] = (1.0 / norm(b - a)) * (b - a);
        p[k] = a + band * perp(d[k]);   // left of a counter-clockwise edge is inside
    }
    std::vector<Vec2> out(n);
    for (std::size_t k = 0; k < n; ++k) {
        const std::size_t j = (k + n - 1) % n;   // the edge before vertex k
        const double s = cross(p[k] - p[j], d[k]) / cross(d[j], d[k]);
        out[k] = p[j] + s * d[j];
    }
    // Past the inradius the moved edges cross and come out reversed (the area can
    // stay positive when two pairs reverse): each must keep its direction.
    for (std::size_t k = 0; k < n; ++k)
        require(dot(out[(k + 1) % n] - out[k], d[k]) > 0, "inset", "band", "smaller than the region's inradius", band);
    ConvexRegion shrunk{out};
    return shrunk;
}

}  // namespace grainlab
