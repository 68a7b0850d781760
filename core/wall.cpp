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

}  // namespace grainlab
