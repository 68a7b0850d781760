#include "core/time_step.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace grainlab {

namespace {

// One contact's three constraint directions (normal, shear, and later rolling)
// as mass-normalised rows over the six degrees of freedom (x, y, theta of each
// body). A held degree of freedom has infinite mass: its entries vanish.
struct Row6 {
    std::array<double, 6> v{};
    double l1() const {
        double s = 0.0;
        for (double e : v) s += std::fabs(e);
        return s;
    }
};

struct Scales {
    double t, r;   // 1/sqrt(m), 1/sqrt(I) per body, zero where held
    double tx, ty;
};

Scales scales_of(const DiskStore& disks, std::size_t k) {
    const auto fix = disks.kin[k].fixity;
    const double st = std::sqrt(disks.inv_mass[k]);
    return {st, (fix & kFixRotation) ? 0.0 : std::sqrt(disks.inv_inertia[k]), (fix & kFixX) ? 0.0 : st,
            (fix & kFixY) ? 0.0 : st};
}

// Add k * |row_p| * |row|_1 to each of the six Gershgorin row sums.
void add_rows(double k, const Row6& row, double* sums_i, double* sums_j) {
    const double l1 = row.l1();
    for (int p = 0; p < 3; ++p) sums_i[p] += k * std::fabs(row.v[p]) * l1;
    if (sums_j)
        for (int p = 0; p < 3; ++p) sums_j[p] += k * std::fabs(row.v[3 + p]) * l1;
}

}  // namespace

StepBound critical_step(const DiskStore& disks, const std::vector<Wall>& walls, const MaterialTable& materials,
                        const DiskPairs& disk_pairs, const WallPairs& wall_pairs) {
    const std::size_t n = disks.size();
    std::vector<double> sums(3 * n, 0.0);
    // Gershgorin row sums of the mass-normalised dashpot matrix, built like the
    // normal stiffness rows with c = 2 z sqrt(m_eff kn) (see below).
    std::vector<double> damping_sums;
    for (const DiskPair& p : disk_pairs.pairs) {
        const DiskKin& A = disks.kin[p.i];
        const DiskKin& B = disks.kin[p.j];
        const PairCoefficients& c = materials.pair(A.mat, B.mat);
        double dx = B.x - A.x, dy = B.y - A.y;
        const double d = std::sqrt(dx * dx + dy * dy);
        if (d > 0) dx /= d, dy /= d; else dx = 1, dy = 0;
        const Scales a = scales_of(disks, p.i), b = scales_of(disks, p.j);
        // Disks: the lever arm is along n, so the normal row has no rotation entries.
        const Row6 normal{{dx * a.tx, dy * a.ty, 0.0, -dx * b.tx, -dy * b.ty, 0.0}};
        const Row6 shear{{-dy * a.tx, dx * a.ty, A.r * a.r, dy * b.tx, -dx * b.ty, B.r * b.r}};
        add_rows(c.kn, normal, &sums[3 * p.i], &sums[3 * p.j]);
        if (c.friction > 0) add_rows(c.ks, shear, &sums[3 * p.i], &sums[3 * p.j]);
        if (c.rolling_friction > 0) {
            const Row6 rolling{{0.0, 0.0, a.r, 0.0, 0.0, -b.r}};
            add_rows(rolling_stiffness(c, A.r * B.r / (A.r + B.r)), rolling, &sums[3 * p.i], &sums[3 * p.j]);
        }
        if (c.damping_ratio > 0) {
            if (damping_sums.empty()) damping_sums.assign(3 * n, 0.0);
            const double cd = 2.0 * c.damping_ratio * std::sqrt(A.m * B.m / (A.m + B.m) * c.kn);
            add_rows(cd, normal, &damping_sums[3 * p.i], &damping_sums[3 * p.j]);
        }
    }
    for (const WallPair& p : wall_pairs.pairs) {
        const DiskKin& D = disks.kin[p.disk];
        const Wall& w = walls[p.wall];
        const PairCoefficients& c = materials.pair(D.mat, w.mat);
        Vec2 nrm = closest_on_segment(w.a, w.b, {D.x, D.y}) - Vec2{D.x, D.y};
        const double d = norm(nrm);
        nrm = d > 0 ? (1.0 / d) * nrm : Vec2{1.0, 0.0};
        const Scales a = scales_of(disks, p.disk);
        const Row6 normal{{nrm.x * a.tx, nrm.y * a.ty, 0.0, 0, 0, 0}};
        const Row6 shear{{-nrm.y * a.tx, nrm.x * a.ty, D.r * a.r, 0, 0, 0}};
        add_rows(c.kn, normal, &sums[3 * p.disk], nullptr);
        if (c.friction > 0) add_rows(c.ks, shear, &sums[3 * p.disk], nullptr);
        if (c.rolling_friction > 0)
            add_rows(rolling_stiffness(c, D.r), Row6{{0.0, 0.0, a.r, 0.0, 0.0, 0.0}}, &sums[3 * p.disk], nullptr);
        if (c.damping_ratio > 0) {
            if (damping_sums.empty()) damping_sums.assign(3 * n, 0.0);
            add_rows(2.0 * c.damping_ratio * std::sqrt(D.m * c.kn), normal, &damping_sums[3 * p.disk], nullptr);
        }
    }
    StepBound out;
    double omega2 = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
        // Floor: every disk as if touching one twin, so an isolated disk still
        // gets a step that will not carry it through the skin in one jump.
        const double own = materials.pair(disks.kin[k].mat, disks.kin[k].mat).kn;
        const double floor = 2.0 * own * disks.inv_mass[k];
        const double row = std::max({sums[3 * k], sums[3 * k + 1], sums[3 * k + 2], floor});
        if (row > omega2) {
            omega2 = row;
            out.limiting_body = disks.id[k];
        }
    }
    out.omega_max = std::sqrt(omega2);
    // A dashpot shrinks the stable step of the central-difference scheme (dashpot
    // on the lagged half-step velocity) to (2/omega)(sqrt(1 + z^2) - z) for a mode
    // with damping ratio z, i.e. to 2 / (sqrt(omega^2 + c^2/4) + c/2) with
    // c = 2 z omega the mode's mass-normalised damping, decreasing in both omega
    // and c. The mode's z is not the contacts' z: a disk pressed between two
    // damped walls has z sqrt(2). So c is bounded like omega^2, by Gershgorin's
    // row sums of the dashpot matrix. (The contacts' largest z, used before,
    // let that disk diverge at dt_safety 0.95.)
    double cmax = 0.0;
    for (double v : damping_sums) cmax = std::max(cmax, v);
    out.critical_dt = omega2 > 0 ? 2.0 / (std::sqrt(omega2 + 0.25 * cmax * cmax) + 0.5 * cmax) : INFINITY;
    return out;
}

}  // namespace grainlab
