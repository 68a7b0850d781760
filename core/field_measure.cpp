#include "core/field_measure.hpp"

#include <Eigen/LU>
#include <cmath>

#include "core/error.hpp"

namespace grainlab {

VelocityFit fit_velocity_gradient(const std::vector<Vec2>& x, const std::vector<Vec2>& v) {
    const std::size_t n = x.size();
    require(n >= 3, "velocity gradient", "bodies", "at least 3", n);
    require(v.size() == n, "velocity gradient", "velocities", "one per position, got", v.size());
    VelocityFit fit;
    fit.bodies = n;
    for (std::size_t k = 0; k < n; ++k) fit.centroid = fit.centroid + x[k];
    fit.centroid = (1.0 / double(n)) * fit.centroid;
    // Normal equations of the design matrix with columns 1, x - x_c, y - y_c,
    // accumulated in fixed-size matrices: centring keeps them well conditioned
    // (the 1 column is orthogonal to the others).
    Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
    Eigen::Matrix<double, 3, 2> atb = Eigen::Matrix<double, 3, 2>::Zero();
    auto row = [&](std::size_t k) { return Eigen::Vector3d(1.0, x[k].x - fit.centroid.x, x[k].y - fit.centroid.y); };
    for (std::size_t k = 0; k < n; ++k) {
        const Eigen::Vector3d a = row(k);
        ata += a * a.transpose();
        atb.col(0) += v[k].x * a;
        atb.col(1) += v[k].y * a;
    }
    // Fixed-size closed-form inverse (no dynamic-size kernels, whose AVX-512 code
    // GCC 12 warns about). Collinear points: the determinant vanishes next to the
    // product of the diagonal (the spreads along x and y).
    const double scale = ata(0, 0) * ata(1, 1) * ata(2, 2);
    const double det = ata.determinant();
    require(scale > 0 && det > 1e-12 * scale, "velocity gradient", "positions",
            "not all on one line, relative determinant", scale > 0 ? det / scale : 0.0);
    const Eigen::Matrix<double, 3, 2> c = ata.inverse() * atb;   // rows: v_c, d v / dx, d v / dy; columns: x, y
    fit.velocity = {c(0, 0), c(0, 1)};
    fit.gradient = Tensor2{c(1, 0), c(2, 0), c(1, 1), c(2, 1)};
    double r2 = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
        const Eigen::Vector3d a = row(k);
        const double ex = a.dot(c.col(0)) - v[k].x, ey = a.dot(c.col(1)) - v[k].y;
        r2 += ex * ex + ey * ey;
    }
    fit.rms_residual = std::sqrt(r2 / double(n));
    return fit;
}

VelocityFit body_velocity_gradient(const Scene& scene, const ConvexRegion& region) {
    std::vector<Vec2> x, v;
    const DiskStore& d = scene.disks();
    for (std::size_t k = 0; k < d.size(); ++k) {
        if (d.clump[k] != kNoClump) continue;
        const Vec2 p{d.kin[k].x, d.kin[k].y};
        if (!region.contains(p)) continue;
        x.push_back(p);
        v.push_back({d.kin[k].vx, d.kin[k].vy});
    }
    const ClumpStore& c = scene.clumps();
    for (std::size_t k = 0; k < c.size(); ++k) {
        if (!region.contains(c.pos[k])) continue;
        x.push_back(c.pos[k]);
        v.push_back(c.vel[k]);
    }
    return fit_velocity_gradient(x, v);
}

}  // namespace grainlab
