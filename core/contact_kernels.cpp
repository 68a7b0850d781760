#include "core/contact_kernels.hpp"

#include <cmath>

#include "core/contact_normal.hpp"
#include "core/effects.hpp"

namespace grainlab {

namespace {

// Kernel-only bit above the contact effects: the second body's load goes to
// the deferred buffer (cross pairs).
constexpr unsigned kDeferSecond = 1u << kContactEffectBits;

// Pairs ahead whose second body the disk-disk kernel fetches into the cache:
// far enough ahead to hide a miss to memory at a million disks, where 16 was
// measurably too short; small scenes, whose rows sit in the cache, lose
// nothing (bench/bench_step.cpp, frictional/1000000).
constexpr std::size_t kPrefetchAhead = 32;

// Normal force with the dashpot: c = 2 z sqrt(m_eff kn), on the approach speed
// at the last half step. The dashpot may pull (as PFC's default full-normal
// mode); the elastic part alone caps slip. Its work over [n-1, n] is taken by
// the trapezoid rule, v(n-1/2) (F(n-1) + F(n)) dt / 2, the same rule under
// which the leapfrog kinetic energy balances exactly; `last` keeps F(n-1).
template <unsigned E>
inline double dashpot_force(double kn, double z, double m_eff, double v_approach, double dt, double& last,
                            double& dissipated) {
    const double f = 2.0 * z * std::sqrt(m_eff * kn) * v_approach;
    if constexpr (has(E, kTrackEnergy)) {
        dissipated += 0.5 * dt * v_approach * (last + f);
        last = f;
    } else {
        (void)dt, (void)last, (void)dissipated;
    }
    return f;
}

// Rolling resistance (PFC's rrlinear): the torque on the first body, updated
// in place, M -= k_r w_rel dt, capped at mu_r R_r F_n. No dashpot.
template <unsigned E>
inline double rolling_torque(double& state, double kr, double w_rel, double dt, double cap, double& elastic,
                             double& dissipated) {
    if (kr <= 0.0) return state = 0.0;
    const double inv_kr = has(E, kTrackEnergy) ? 1.0 / kr : 0.0;
    const double m = shear_update(state, kr, inv_kr, w_rel, dt, cap, dissipated);
    if constexpr (has(E, kTrackEnergy)) elastic += 0.5 * m * m * inv_kr;
    state = m;
    return m;
}

template <unsigned E>
struct DiskContact {
    static void run(const DiskContactArgs& a) {
        const DiskKin* kin = a.kin;
        Load* load = a.load;
        const DiskPair* pairs = a.pairs->pairs.data();
        double* shear = a.pairs->shear.data();
        double* dashpot = a.pairs->dashpot.data();
        double* rolling = a.pairs->rolling.data();
        const double dt = a.dt;
        double elastic = 0.0, slip = 0.0, viscous = 0.0, roll = 0.0;
        for (std::size_t k = a.begin; k < a.end; ++k) {
            const std::uint32_t i = pairs[k].i, j = pairs[k].j;
            // The first bodies come in row order (the hardware prefetcher follows
            // them); the second bodies jump about the rows, which at a million
            // disks means a miss to memory per pair unless fetched ahead.
            if (k + kPrefetchAhead < a.end) {
                const std::uint32_t ahead = pairs[k + kPrefetchAhead].j;
                __builtin_prefetch(kin + ahead, 0);
                __builtin_prefetch(load + ahead, 1);
            }
            // The second body's load: its own, or the deferred slot of a cross pair.
            Load& lj = has(E, kDeferSecond) ? a.deferred[k - a.begin] : load[j];
            if constexpr (has(E, kDeferSecond)) lj = Load{};
            const DiskKin& A = kin[i];
            const DiskKin& B = kin[j];
            const double dx = B.x - A.x, dy = B.y - A.y, reach = A.r + B.r;
            const double d2 = dx * dx + dy * dy;
            if (!touching(d2, reach)) {
                if constexpr (has(E, kFriction)) shear[k] = 0.0;
                if constexpr (has(E, kRolling)) rolling[k] = 0.0;
                if constexpr (has(E, kViscous) && has(E, kTrackEnergy)) {
                    // The contact ended in the last step: its last dashpot force F(n-1) still
                    // worked over [n-1, n], trapezoid with F(n) = 0. Without this term the
                    // ledger missed ~z w dt of every collision's energy (-10% imbalance at
                    // the automatic step, O(dt)).
                    if (dashpot[k] != 0.0)
                        viscous += 0.5 * dt * ((A.vx - B.vx) * dx + (A.vy - B.vy) * dy) / std::sqrt(d2) * dashpot[k];
                    dashpot[k] = 0.0;
                }
                continue;
            }
            const ContactNormal nrm = disk_disk_normal(dx, dy, d2, reach);
            const double nx = nrm.nx, ny = nrm.ny, overlap = reach - nrm.d;
            const PairCoefficients& c = a.coeff[A.mat * a.materials + B.mat];
            const double fe = c.kn * overlap;
            const double rvx = A.vx - B.vx, rvy = A.vy - B.vy;
            double fn = fe;
            if constexpr (has(E, kViscous))
                fn += dashpot_force<E>(c.kn, c.damping_ratio, A.m * B.m / (A.m + B.m), rvx * nx + rvy * ny, dt,
                                       dashpot[k], viscous);
            double fx = -fn * nx, fy = -fn * ny;
            if constexpr (has(E, kTrackEnergy)) elastic += 0.5 * fe * fe * c.inv_kn;
            if constexpr (has(E, kFriction)) {
                const double bi = A.r - 0.5 * overlap, bj = B.r - 0.5 * overlap;
                double s = 0.0;
                if (c.ks > 0.0) {
                    const double vt = -rvx * ny + rvy * nx + A.w * bi + B.w * bj;
                    s = shear_update(shear[k], c.ks, c.inv_ks, vt, dt, c.friction * fe, slip);
                    if constexpr (has(E, kTrackEnergy)) elastic += 0.5 * s * s * c.inv_ks;
                }
                shear[k] = s;
                fx -= s * ny;
                fy += s * nx;
                load[i].t += bi * s;
                lj.t += bj * s;
            }
            if constexpr (has(E, kRolling)) {
                const double rr = A.r * B.r / (A.r + B.r);
                const double m = rolling_torque<E>(rolling[k], rolling_stiffness(c, rr), A.w - B.w, dt,
                                                   c.rolling_friction * rr * fe, elastic, roll);
                load[i].t += m;
                lj.t -= m;
            }
            load[i].fx += fx;
            load[i].fy += fy;
            lj.fx -= fx;
            lj.fy -= fy;
        }
        if constexpr (has(E, kTrackEnergy)) {
            a.energy->elastic += elastic;
            a.energy->friction += slip;
            a.energy->viscous_damping += viscous;
            a.energy->rolling += roll;
        }
    }
};

template <unsigned E>
struct WallContact {
    static void run(const WallContactArgs& a) {
        const DiskKin* kin = a.kin;
        Load* load = a.load;
        const Wall* walls = a.walls->data();
        const WallPair* pairs = a.pairs->pairs.data();
        double* shear = a.pairs->shear.data();
        double* dashpot = a.pairs->dashpot.data();
        double* rolling = a.pairs->rolling.data();
        const double dt = a.dt;
        double elastic = 0.0, slip = 0.0, viscous = 0.0, roll = 0.0;
        for (std::size_t k = a.begin; k < a.end; ++k) {
            const DiskKin& D = kin[pairs[k].disk];
            const Wall& W = walls[pairs[k].wall];
            WallLoad& on_wall = a.wall_loads[pairs[k].wall];
            const Vec2 centre{D.x, D.y};
            const Vec2 q = closest_on_segment(W.a, W.b, centre);
            const Vec2 delta = q - centre;
            const double d2 = dot(delta, delta);
            // At a joint of walls an end-point contact is the joined wall's alone
            // (duplicate_at_joint: it was counted twice, doubling the stiffness).
            if (!touching(d2, D.r) || duplicate_at_joint(*a.walls, pairs[k].wall, q, centre, D.r)) {
                if constexpr (has(E, kFriction)) shear[k] = 0.0;
                if constexpr (has(E, kRolling)) rolling[k] = 0.0;
                if constexpr (has(E, kViscous) && has(E, kTrackEnergy)) {
                    // The last dashpot force's work over the step in which the contact ended
                    // (see the disk-disk kernel).
                    if (dashpot[k] != 0.0 && d2 > 0.0) {
                        const Vec2 vw = W.moved_velocity_at(q);
                        viscous += 0.5 * dt * dot(Vec2{D.vx, D.vy} - vw, delta) / std::sqrt(d2) * dashpot[k];
                    }
                    dashpot[k] = 0.0;
                }
                continue;
            }
            const ContactNormal normal = disk_wall_normal(W, delta, d2, D.r);
            const Vec2 nrm{normal.nx, normal.ny};
            const double overlap = D.r - normal.d, arm = D.r - 0.5 * overlap;
            const Vec2 cp = centre + arm * nrm;
            const Vec2 vw = W.moved_velocity_at(cp);
            const double rvx = D.vx - vw.x, rvy = D.vy - vw.y;
            const PairCoefficients& c = a.coeff[D.mat * a.materials + W.mat];
            const double fe = c.kn * overlap;
            double fn = fe;
            if constexpr (has(E, kViscous))
                fn += dashpot_force<E>(c.kn, c.damping_ratio, D.m, rvx * nrm.x + rvy * nrm.y, dt, dashpot[k],
                                       viscous);
            double fx = -fn * nrm.x, fy = -fn * nrm.y;
            if constexpr (has(E, kTrackEnergy)) elastic += 0.5 * fe * fe * c.inv_kn;
            if constexpr (has(E, kFriction)) {
                double s = 0.0;
                if (c.ks > 0.0) {
                    const double vt = -rvx * nrm.y + rvy * nrm.x + D.w * arm;
                    s = shear_update(shear[k], c.ks, c.inv_ks, vt, dt, c.friction * fe, slip);
                    if constexpr (has(E, kTrackEnergy)) elastic += 0.5 * s * s * c.inv_ks;
                }
                shear[k] = s;
                fx -= s * nrm.y;
                fy += s * nrm.x;
                load[pairs[k].disk].t += arm * s;
            }
            if constexpr (has(E, kRolling)) {
                // Against a wall R_r is the disk's radius, and the rotation is relative to the wall's.
                load[pairs[k].disk].t += rolling_torque<E>(rolling[k], rolling_stiffness(c, D.r), D.w - W.moved_omega, dt,
                                                           c.rolling_friction * D.r * fe, elastic, roll);
            }
            load[pairs[k].disk].fx += fx;
            load[pairs[k].disk].fy += fy;
            on_wall.force.x -= fx;
            on_wall.force.y -= fy;
            ++on_wall.contacts;
            on_wall.contact_stiffness += c.kn;
            on_wall.moment -= cross(cp - W.pivot, {fx, fy});
        }
        if constexpr (has(E, kTrackEnergy)) {
            a.energy->elastic += elastic;
            a.energy->friction += slip;
            a.energy->viscous_damping += viscous;
            a.energy->rolling += roll;
        }
    }
};

// The disk kernels have one more bit: kDeferSecond, the cross-pair variant.
constexpr auto kDiskKernels = kernel_table<DiskContact, kContactEffectBits + 1>();
constexpr auto kWallKernels = kernel_table<WallContact, kContactEffectBits>();
constexpr unsigned kContactMask = (1u << kContactEffectBits) - 1;

}  // namespace

DiskContactFn disk_contact_kernel(unsigned effects, bool cross) {
    return kDiskKernels[(effects & kContactMask) | (cross ? kDeferSecond : 0u)];
}
WallContactFn wall_contact_kernel(unsigned effects) { return kWallKernels[effects & kContactMask]; }

void apply_deferred(const DeferredLoad* begin, const DeferredLoad* end, const Load* deferred, Load* load) {
    for (const DeferredLoad* e = begin; e < end; ++e) {
        Load& l = load[e->row];
        const Load& d = deferred[e->slot];
        l.fx += d.fx;
        l.fy += d.fy;
        l.t += d.t;
    }
}

}  // namespace grainlab
