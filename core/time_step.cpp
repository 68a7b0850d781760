#include "core/time_step.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/contact_normal.hpp"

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

// One end of a contact as the rigid body that carries it: where its
// Gershgorin rows are, its mass scalings (zero where held), and its centroid
// (a clump member's contacts turn the clump about the clump's centroid).
struct Body {
    std::size_t rows;     // index of the body's first of three row sums
    double tx, ty, r;     // 1/sqrt(m), 1/sqrt(m), 1/sqrt(I), zero where held
    Vec2 centre;
};

Body body_of(const DiskStore& disks, const ClumpStore& clumps, std::size_t row) {
    const std::uint32_t c = disks.clump[row];
    const auto fix = disks.kin[row].fixity;
    double im, ii;
    Body b;
    if (c == kNoClump) {
        im = disks.inv_mass[row], ii = disks.inv_inertia[row];
        b.rows = 3 * row;
        b.centre = {disks.kin[row].x, disks.kin[row].y};
    } else {
        im = clumps.inv_mass[c], ii = clumps.inv_inertia[c];
        b.rows = 3 * (disks.size() + c);
        b.centre = clumps.pos[c];
    }
    const double st = std::sqrt(im);
    b.tx = (fix & kFixX) ? 0.0 : st;
    b.ty = (fix & kFixY) ? 0.0 : st;
    b.r = (fix & kFixRotation) ? 0.0 : std::sqrt(ii);
    return b;
}

// The rows of one direction d (unit) acting at point p: for the first body
// (d, arm x d), for the second the negative; `second` may be null (a wall).
Row6 direction_row(Vec2 d, Vec2 p, const Body& a, const Body* b) {
    Row6 row{{d.x * a.tx, d.y * a.ty, cross(p - a.centre, d) * a.r, 0.0, 0.0, 0.0}};
    if (b) {
        row.v[3] = -d.x * b->tx;
        row.v[4] = -d.y * b->ty;
        row.v[5] = -cross(p - b->centre, d) * b->r;
    }
    return row;
}

// Add k * |row_p| * |row|_1 to each of the six Gershgorin row sums.
void add_rows(double k, const Row6& row, double* sums_i, double* sums_j) {
    const double l1 = row.l1();
    for (int p = 0; p < 3; ++p) sums_i[p] += k * std::fabs(row.v[p]) * l1;
    if (sums_j)
        for (int p = 0; p < 3; ++p) sums_j[p] += k * std::fabs(row.v[3 + p]) * l1;
}

}  // namespace

StepBound critical_step(const DiskStore& disks, const ClumpStore& clumps, const std::vector<Wall>& walls,
                        const MaterialTable& materials, const DiskPairs& disk_pairs, const WallPairs& wall_pairs) {
    const std::size_t n = disks.size();
    std::vector<double> sums(3 * (n + clumps.size()), 0.0);
    // Gershgorin row sums of the mass-normalised dashpot matrix, built like the
    // normal stiffness rows with c = 2 z sqrt(m_eff kn) (see below).
    std::vector<double> damping_sums;
    // Adds one contact's rows; `b` is null for a wall contact.
    auto add_contact = [&](const PairCoefficients& c, Vec2 nrm, Vec2 point, const Body& a, const Body* b,
                           double rolling_radius, double m_eff) {
        double* sa = &sums[a.rows];
        double* sb = b ? &sums[b->rows] : nullptr;
        const Row6 normal = direction_row(nrm, point, a, b);
        add_rows(c.kn, normal, sa, sb);
        if (c.friction > 0) add_rows(c.ks, direction_row(perp(nrm), point, a, b), sa, sb);
        if (c.rolling_friction > 0)
            add_rows(rolling_stiffness(c, rolling_radius), Row6{{0.0, 0.0, a.r, 0.0, 0.0, b ? -b->r : 0.0}}, sa, sb);
        if (c.damping_ratio > 0) {
            if (damping_sums.empty()) damping_sums.assign(sums.size(), 0.0);
            const double cd = 2.0 * c.damping_ratio * std::sqrt(m_eff * c.kn);
            add_rows(cd, normal, &damping_sums[a.rows], b ? &damping_sums[b->rows] : nullptr);
        }
    };
    for (const DiskPair& p : disk_pairs.pairs) {
        const DiskKin& A = disks.kin[p.i];
        const DiskKin& B = disks.kin[p.j];
        const double dx = B.x - A.x, dy = B.y - A.y;
        const ContactNormal cn = disk_disk_normal(dx, dy, dx * dx + dy * dy, A.r + B.r);
        const Vec2 nrm{cn.nx, cn.ny};
        const Vec2 point = Vec2{A.x, A.y} + (A.r - 0.5 * (A.r + B.r - cn.d)) * nrm;
        const Body a = body_of(disks, clumps, p.i), b = body_of(disks, clumps, p.j);
        add_contact(materials.pair(A.mat, B.mat), nrm, point, a, &b, A.r * B.r / (A.r + B.r),
                    A.m * B.m / (A.m + B.m));
    }
    for (const WallPair& p : wall_pairs.pairs) {
        const DiskKin& D = disks.kin[p.disk];
        const Wall& w = walls[p.wall];
        const Vec2 q = closest_on_segment(w.a, w.b, {D.x, D.y});
        const Vec2 delta = q - Vec2{D.x, D.y};
        const ContactNormal cn = disk_wall_normal(w, delta, dot(delta, delta), D.r);
        const Vec2 nrm{cn.nx, cn.ny};
        add_contact(materials.pair(D.mat, w.mat), nrm, q, body_of(disks, clumps, p.disk), nullptr, D.r, D.m);
    }
    StepBound out;
    double omega2 = 0.0;
    // Floor: every body as if touching one twin, so an isolated body still
    // gets a step that will not carry it through the skin in one jump.
    auto consider = [&](std::size_t rows, double kn, double inv_mass, std::uint32_t id) {
        const double row = std::max({sums[rows], sums[rows + 1], sums[rows + 2], 2.0 * kn * inv_mass});
        if (row > omega2) {
            omega2 = row;
            out.limiting_body = id;
        }
    };
    for (std::size_t k = 0; k < n; ++k)
        if (disks.clump[k] == kNoClump)
            consider(3 * k, materials.pair(disks.kin[k].mat, disks.kin[k].mat).kn, disks.inv_mass[k], disks.id[k]);
    for (std::size_t c = 0; c < clumps.size(); ++c) {
        const DiskKin& member = disks.kin[clumps.member_row[clumps.first[c]]];
        consider(3 * (n + c), materials.pair(member.mat, member.mat).kn, clumps.inv_mass[c], clumps.id[c]);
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
