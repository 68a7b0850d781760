#include "core/tensor2.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

namespace grainlab {

Principal principal(const Tensor2& t) {
    const double off = 0.5 * (t.xy + t.yx);
    Eigen::Matrix2d m;
    m << t.xx, off, off, t.yy;
    // Closed form for a 2x2 symmetric matrix: no iteration, eigenvalues ascending.
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver;
    solver.computeDirect(m, Eigen::EigenvaluesOnly);
    Principal p;
    p.minor = solver.eigenvalues()(0);
    p.major = solver.eigenvalues()(1);
    p.theta = 0.5 * std::atan2(2.0 * off, t.xx - t.yy);
    // atan2 returns (-pi, pi]: theta in (-pi/2, pi/2]; -pi/2 (from atan2(-0, x < 0)) is the same direction as pi/2.
    if (p.theta <= -0.5 * M_PI) p.theta += M_PI;
    return p;
}

Tensor2 compression_rate(const Tensor2& L) {
    const double off = -0.5 * (L.xy + L.yx);
    return Tensor2{-L.xx, off, off, -L.yy};
}

}  // namespace grainlab
