#include "core/wall.hpp"

#include <cmath>

namespace grainlab {

void Wall::advance(double dt) {
    const Vec2 shift = dt * velocity;
    a = a + shift;
    b = b + shift;
    pivot = pivot + shift;
    if (omega != 0.0) {
        const double c = std::cos(omega * dt), s = std::sin(omega * dt);
        a = pivot + rotate(a - pivot, c, s);
        b = pivot + rotate(b - pivot, c, s);
    }
}

bool joined_wall_carries(const std::vector<Wall>& walls, std::size_t w, Vec2 end, Vec2 p, double r) {
    const double tol2 = 1e-18 * r * r;
    for (std::size_t v = 0; v < walls.size(); ++v) {
        if (v == w) continue;
        const Wall& o = walls[v];
        if (dot(o.a - end, o.a - end) > tol2 && dot(o.b - end, o.b - end) > tol2) continue;   // not joined
        const Vec2 q = closest_on_segment(o.a, o.b, p);
        if (dot(q - p, q - p) >= r * r) continue;   // v does not touch the disk
        // The end point lies on v, so v's contact is at least as deep: it is v's
        // alone, unless it is the same point (then the lower index keeps it).
        if (v < w || dot(q - end, q - end) > tol2) return true;
    }
    return false;
}

}  // namespace grainlab
