#include "core/contact_kernels.hpp"

#include <cmath>

#include "core/contact_geometry.hpp"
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

// What the law puts on a contact: the force on the first body (fx, fy), its
// shear force s (along t), and the elastic normal force fe, stored per pair
// for the measurements.
struct ContactForce {
    double fx, fy, s, fe;
};

// A pair list's state arrays as plain pointers, read once per kernel call.
struct StateArrays {
    double *shear, *dashpot, *rolling, *normal;
    template <typename Pair>
    explicit StateArrays(PairSet<Pair>& p)
        : shear(p.shear.data()), dashpot(p.dashpot.data()), rolling(p.rolling.data()), normal(p.normal.data()) {}
};

// The linear law on one contact's geometry, for either pair kind: normal
// spring (and dashpot), shear spring with Coulomb slip, rolling resistance.
// `k` is the pair's index into its state arrays.
template <unsigned E, typename Geometry>
inline ContactForce linear_law(const PairCoefficients& c, const Geometry& g, const StateArrays& state, std::size_t k,
                               double dt, double& elastic, double& slip, double& viscous) {
    ContactForce f{0.0, 0.0, 0.0, c.kn * g.overlap};
    double fn = f.fe;
    if constexpr (has(E, kViscous))
        fn += dashpot_force<E>(c.kn, c.damping_ratio, g.m_eff, g.vn(), dt, state.dashpot[k], viscous);
    f.fx = -fn * g.n.x;
    f.fy = -fn * g.n.y;
    if constexpr (has(E, kTrackEnergy)) elastic += 0.5 * f.fe * f.fe * c.inv_kn;
    if constexpr (has(E, kFriction)) {
        if (c.ks > 0.0) {
            f.s = shear_update(state.shear[k], c.ks, c.inv_ks, g.vt(), dt, c.friction * f.fe, slip);
            if constexpr (has(E, kTrackEnergy)) elastic += 0.5 * f.s * f.s * c.inv_ks;
        }
        state.shear[k] = f.s;
        f.fx -= f.s * g.n.y;
        f.fy += f.s * g.n.x;
    }
    state.normal[k] = f.fe;
    return f;
}

// The rolling torque on the first body (rolling resistance), after the
// shear's torques are booked (the order the results are bit-identical in).
template <unsigned E, typename Geometry>
inline double rolling_law(const PairCoefficients& c, const Geometry& g, double fe, const StateArrays& state,
                          std::size_t k, double dt, double& elastic, double& roll) {
    return rolling_torque<E>(state.rolling[k], rolling_stiffness(c, g.rolling_radius), g.w_rel, dt,
                             c.rolling_friction * g.rolling_radius * fe, elastic, roll);
}

// A candidate that does not touch: its state resets.
template <unsigned E>
inline void separated(const StateArrays& state, std::size_t k) {
    if constexpr (has(E, kFriction)) state.shear[k] = 0.0;
    if constexpr (has(E, kRolling)) state.rolling[k] = 0.0;
    if constexpr (has(E, kViscous) && has(E, kTrackEnergy)) state.dashpot[k] = 0.0;
    state.normal[k] = 0.0;
}

template <unsigned E>
inline void add_energy(EnergyStep* energy, double elastic, double slip, double viscous, double roll) {
    if constexpr (has(E, kTrackEnergy)) {
        energy->elastic += elastic;
        energy->friction += slip;
        energy->viscous_damping += viscous;
        energy->rolling += roll;
    } else {
        (void)energy, (void)elastic, (void)slip, (void)viscous, (void)roll;
    }
}

template <unsigned E>
struct DiskContact {
    static void run(const DiskContactArgs& a) {
        const DiskKin* kin = a.kin;
        Load* load = a.load;
        const DiskPair* pairs = a.pairs->pairs.data();
        const StateArrays state(*a.pairs);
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
            const DiskDiskProbe p = probe(A, B);
            if (!p.touching()) {
                if constexpr (has(E, kViscous) && has(E, kTrackEnergy)) {
                    // The contact ended in the last step: its last dashpot force F(n-1) still
                    // worked over [n-1, n], trapezoid with F(n) = 0. Without this term the
                    // ledger missed ~z w dt of every collision's energy (-10% imbalance at
                    // the automatic step, O(dt)).
                    if (state.dashpot[k] != 0.0)
                        viscous += 0.5 * dt * ((A.vx - B.vx) * p.dx + (A.vy - B.vy) * p.dy) / std::sqrt(p.d2) *
                                   state.dashpot[k];
                }
                separated<E>(state, k);
                continue;
            }
            const auto g = geometry(A, B, p);
            const PairCoefficients& c = a.coeff[A.mat * a.materials + B.mat];
            const ContactForce f = linear_law<E>(c, g, state, k, dt, elastic, slip, viscous);
            if constexpr (has(E, kFriction)) {
                load[i].t += g.arm_i * f.s;
                lj.t += g.arm_j * f.s;
            }
            if constexpr (has(E, kRolling)) {
                const double m = rolling_law<E>(c, g, f.fe, state, k, dt, elastic, roll);
                load[i].t += m;
                lj.t -= m;
            }
            load[i].fx += f.fx;
            load[i].fy += f.fy;
            lj.fx -= f.fx;
            lj.fy -= f.fy;
        }
        add_energy<E>(a.energy, elastic, slip, viscous, roll);
    }
};

template <unsigned E>
struct WallContact {
    static void run(const WallContactArgs& a) {
        const DiskKin* kin = a.kin;
        Load* load = a.load;
        const Wall* walls = a.walls->data();
        const WallPair* pairs = a.pairs->pairs.data();
        const StateArrays state(*a.pairs);
        const double dt = a.dt;
        double elastic = 0.0, slip = 0.0, viscous = 0.0, roll = 0.0;
        for (std::size_t k = a.begin; k < a.end; ++k) {
            const DiskKin& D = kin[pairs[k].disk];
            const Wall& W = walls[pairs[k].wall];
            WallLoad& on_wall = a.wall_loads[pairs[k].wall];
            const DiskWallProbe p = probe(D, *a.walls, pairs[k].wall);
            if (!p.touching()) {
                if constexpr (has(E, kViscous) && has(E, kTrackEnergy)) {
                    // The last dashpot force's work over the step in which the contact ended
                    // (see the disk-disk kernel).
                    if (state.dashpot[k] != 0.0 && p.d2 > 0.0) {
                        const Vec2 vw = W.moved_velocity_at(p.q);
                        viscous += 0.5 * dt * dot(Vec2{D.vx, D.vy} - vw, p.delta) / std::sqrt(p.d2) * state.dashpot[k];
                    }
                }
                separated<E>(state, k);
                continue;
            }
            const auto g = geometry(D, W, p);
            const PairCoefficients& c = a.coeff[D.mat * a.materials + W.mat];
            const ContactForce f = linear_law<E>(c, g, state, k, dt, elastic, slip, viscous);
            Load& ld = load[pairs[k].disk];
            if constexpr (has(E, kFriction)) ld.t += g.arm_i * f.s;
            // Against a wall R_r is the disk's radius, and the rotation is relative to the wall's.
            if constexpr (has(E, kRolling)) ld.t += rolling_law<E>(c, g, f.fe, state, k, dt, elastic, roll);
            ld.fx += f.fx;
            ld.fy += f.fy;
            on_wall.force.x -= f.fx;
            on_wall.force.y -= f.fy;
            ++on_wall.contacts;
            on_wall.contact_stiffness += c.kn;
            on_wall.moment -= cross(g.point - W.pivot, {f.fx, f.fy});
        }
        add_energy<E>(a.energy, elastic, slip, viscous, roll);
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
