#include "core/field_measure.hpp"

#include <Eigen/QR>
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
    // Columns 1, x - x_c, y - y_c (centred: a well-conditioned design matrix).
    Eigen::MatrixXd a(n, 3);
    Eigen::MatrixXd b(n, 2);
    for (std::size_t k = 0; k < n; ++k) {
        const Eigen::Index r = Eigen::Index(k);
        a(r, 0) = 1.0;
        a(r, 1) = x[k].x - fit.centroid.x;
        a(r, 2) = x[k].y - fit.centroid.y;
        b(r, 0) = v[k].x;
        b(r, 1) = v[k].y;
    }
    const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(a);
    require(qr.rank() == 3, "velocity gradient", "positions", "not all on one line, rank", qr.rank());
    const Eigen::MatrixXd c = qr.solve(b);   // rows: v_c, d v / dx, d v / dy; columns: x, y components
    fit.velocity = {c(0, 0), c(0, 1)};
    fit.gradient = Tensor2{c(1, 0), c(2, 0), c(1, 1), c(2, 1)};
    fit.rms_residual = std::sqrt((a * c - b).squaredNorm() / double(n));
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
