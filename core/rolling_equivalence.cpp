#include "core/rolling_equivalence.hpp"

#include <cmath>

#include "core/error.hpp"

namespace grainlab {

RollingEquivalence equivalent_rolling_friction(double delta) {
    require(std::isfinite(delta) && delta >= 0 && delta <= 2, "equivalent_rolling_friction", "delta", "in [0, 2]",
            delta);
    // Union area over R1^2: 2 pi - 2 acos(delta/2) + delta sqrt(1 - delta^2/4).
    const double area = 2.0 * M_PI - 2.0 * std::acos(0.5 * delta) + delta * std::sqrt(1.0 - 0.25 * delta * delta);
    const double ratio = std::sqrt(M_PI / area);
    return {delta * ratio / (2.0 * M_PI), ratio};
}

}  // namespace grainlab
