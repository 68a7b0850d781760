// The narrow phase, one per pair kind: from a candidate pair to one
// contact-geometry record. The contact kernels, Scene::for_each_contact and
// the time step all read a contact's geometry from here, so that a contact's
// normal, overlap, point and arms are one computation (not one copy per user).
//
// Two calls per pair: a probe (the centre offset and the touching test, all
// that a separated candidate costs the kernel), then the record. Both are
// inline: a kernel keeps in registers what it reads of the record and the
// compiler drops the rest (e.g. the contact point, which the disk-disk law
// does not use).
#pragma once

#include <vector>

#include "core/contact_normal.hpp"
#include "core/disks.hpp"
#include "core/vec2.hpp"
#include "core/wall.hpp"

namespace grainlab {

// Conventions (as the contact kernels'): n points from the first body (i, the
// disk of a disk-wall pair) to the second (j, the wall); t = perp(n).
struct ContactGeometry {
    Vec2 n;                  // unit normal
    double overlap;          // > 0 while touching (reach - distance)
    double arm_i, arm_j;     // centre to contact point, along n (arm_j = 0 for a wall)
    Vec2 point;              // contact point: centre_i + arm_i n
    Vec2 other;              // centre of j, or the closest point of the wall
    double rolling_radius;   // R_r = r_i r_j / (r_i + r_j); a disk's radius against a wall
    double m_eff;            // m_i m_j / (m_i + m_j); a disk's mass against a wall
    double vx, vy;           // relative velocity v_i - v_j (at the contact point for a wall)
    double w_i, w_j;         // spins (w_j: the wall's, which moves the contact point, not the slip)
    double w_rel;            // w_i - w_j
    // Approach speed (v_i - v_j) . n.
    double vn() const { return vx * n.x + vy * n.y; }
};

// The slip speed along t, with the spins. Evaluated where the law needs it
// (not stored by the narrow phase): the same expression in the same place as
// the kernels had it, so that the compiler's fused multiply-adds, and hence
// the results, are those of before to the last bit.
struct DiskDiskGeometry : ContactGeometry {
    double vt() const { return -vx * n.y + vy * n.x + w_i * arm_i + w_j * arm_j; }
};
struct DiskWallGeometry : ContactGeometry {
    double vt() const { return -vx * n.y + vy * n.x + w_i * arm_i; }
};

// Disk-disk.
struct DiskDiskProbe {
    double dx, dy, d2, reach;   // centre offset j - i, its square length, r_i + r_j
    bool touching() const { return grainlab::touching(d2, reach); }
};

inline DiskDiskProbe probe(const DiskKin& A, const DiskKin& B) {
    const double dx = B.x - A.x, dy = B.y - A.y;
    return {dx, dy, dx * dx + dy * dy, A.r + B.r};
}

// The pair's effective mass m_i m_j / (m_i + m_j) (also the linear model's
// cached dashpots', Scene::cache_dashpot_coefficients: the same bits).
inline double effective_mass(const DiskKin& A, const DiskKin& B) { return A.m * B.m / (A.m + B.m); }

// Valid for any candidate (overlap <= 0 when apart), as the time step wants.
inline DiskDiskGeometry geometry(const DiskKin& A, const DiskKin& B, const DiskDiskProbe& p) {
    const ContactNormal nrm = disk_disk_normal(p.dx, p.dy, p.d2, p.reach);
    DiskDiskGeometry g;
    g.n = {nrm.nx, nrm.ny};
    g.overlap = p.reach - nrm.d;
    g.arm_i = A.r - 0.5 * g.overlap;
    g.arm_j = B.r - 0.5 * g.overlap;
    g.point = Vec2{A.x, A.y} + g.arm_i * g.n;
    g.other = {B.x, B.y};
    g.rolling_radius = A.r * B.r / (A.r + B.r);
    g.m_eff = effective_mass(A, B);
    g.vx = A.vx - B.vx;
    g.vy = A.vy - B.vy;
    g.w_i = A.w;
    g.w_j = B.w;
    g.w_rel = A.w - B.w;
    return g;
}

// Disk-wall: `walls` and `wall` (its index) for the joint rule.
struct DiskWallProbe {
    Vec2 centre, q, delta;   // disk centre, closest point of the wall, q - centre
    double d2;
    bool touch;
    bool touching() const { return touch; }
};

inline DiskWallProbe probe(const DiskKin& D, const std::vector<Wall>& walls, std::size_t wall) {
    const Wall& W = walls[wall];
    DiskWallProbe p;
    p.centre = {D.x, D.y};
    p.q = closest_on_segment(W.a, W.b, p.centre);
    p.delta = p.q - p.centre;
    p.d2 = dot(p.delta, p.delta);
    // At a joint of walls an end-point contact is the joined wall's alone
    // (duplicate_at_joint: it was counted twice, doubling the stiffness).
    p.touch = touching(p.d2, D.r) && !duplicate_at_joint(walls, wall, p.q, p.centre, D.r);
    return p;
}

inline DiskWallGeometry geometry(const DiskKin& D, const Wall& W, const DiskWallProbe& p) {
    const ContactNormal nrm = disk_wall_normal(W, p.delta, p.d2, D.r);
    DiskWallGeometry g;
    g.n = {nrm.nx, nrm.ny};
    g.overlap = D.r - nrm.d;
    g.arm_i = D.r - 0.5 * g.overlap;
    g.arm_j = 0.0;
    g.point = p.centre + g.arm_i * g.n;
    g.other = p.q;
    g.rolling_radius = D.r;
    g.m_eff = D.m;
    const Vec2 vw = W.moved_velocity_at(g.point);
    g.vx = D.vx - vw.x;
    g.vy = D.vy - vw.y;
    g.w_i = D.w;
    g.w_j = W.moved_omega;
    g.w_rel = D.w - W.moved_omega;
    return g;
}

}  // namespace grainlab
