// The contact kernels, generic over a model's laws (core/contact_laws.hpp):
// one template per pair kind, gathering the two bodies, taking the geometry
// from the narrow phase (core/contact_geometry.hpp), the forces from the
// model's laws, and scattering them. Each model's file instantiates these for
// its own law (make_model), over the effect bits only: adding a model adds
// its own kernels instead of doubling everyone's.
#pragma once

#include <cmath>

#include "core/contact_geometry.hpp"
#include "core/contact_kernels.hpp"
#include "core/contact_laws.hpp"
#include "core/effects.hpp"

namespace grainlab {

namespace kernels {

// Kernel-only bit above the contact effects: the second body's load goes to
// the deferred buffer (cross pairs).
constexpr unsigned kDeferSecond = 1u << kContactEffectBits;
constexpr unsigned kContactMask = (1u << kContactEffectBits) - 1;

// Pairs ahead whose second body the disk-disk kernel fetches into the cache:
// far enough ahead to hide a miss to memory at a million disks, where 16 was
// measurably too short; small scenes, whose rows sit in the cache, lose
// nothing (bench/bench_step.cpp, frictional/1000000).
constexpr std::size_t kPrefetchAhead = 32;

// What the laws put on a contact: the force on the first body (fx, fy), its
// shear force s (along t), the elastic normal force fe (stored per pair for
// the measurements) and the normal law's tangent stiffness kn (the servo's).
struct ContactForce {
    double fx, fy, s, fe, kn;
};

// A pair list's state arrays as plain pointers, read once per kernel call;
// the dashpot coefficients where Scene::cache_dashpot_coefficients holds them.
struct StateArrays {
    double *shear, *dashpot, *rolling, *normal;
    const double* dashpot_c;
    template <typename Pair>
    explicit StateArrays(PairSet<Pair>& p)
        : shear(p.shear.data()), dashpot(p.dashpot.data()), rolling(p.rolling.data()), normal(p.normal.data()),
          dashpot_c(p.dashpot_coefficient.size() == p.size() ? p.dashpot_coefficient.data() : nullptr) {}
};

// The normal, damping and tangential laws on one contact's geometry, for
// either pair kind. `k` is the pair's index into its state arrays.
template <typename Law, unsigned E, typename Geometry>
inline ContactForce contact_law(const PairCoefficients& c, const Geometry& g, const StateArrays& state, std::size_t k,
                                double dt, double& elastic, double& slip, double& viscous) {
    const NormalForce n = Law::Normal::force(c, g);
    ContactForce f{0.0, 0.0, 0.0, n.fe, n.k};
    double fn = f.fe;
    if constexpr (has(E, kViscous)) {
        if (state.dashpot_c)
            fn += Law::Damping::template force_given<E>(state.dashpot_c[k], g.vn(), dt, state.dashpot[k], viscous);
        else
            fn += Law::Damping::template force<E>(c, n.k, g.m_eff, g.vn(), dt, state.dashpot[k], viscous);
    }
    f.fx = -fn * g.n.x;
    f.fy = -fn * g.n.y;
    if constexpr (has(E, kTrackEnergy)) elastic += Law::Normal::energy(c, g, f.fe);
    if constexpr (has(E, kFriction)) {
        f.s = Law::Tangential::template update<E>(c, g, n, state.shear[k], dt, slip, elastic);
        state.shear[k] = f.s;
        f.fx -= f.s * g.n.y;
        f.fy += f.s * g.n.x;
    }
    state.normal[k] = f.fe;
    return f;
}

// The rolling torque on the first body. Between disks with friction it joins
// each body's shear torque before the sum goes into the load (s arm_i + M,
// s arm_j - M: one addition a body); elsewhere it is added after the shear's
// torque, the order of before the kernels were split into narrow phase, law
// and scatter.
template <typename Law, unsigned E, typename Geometry>
inline double rolling_law(const PairCoefficients& c, const Geometry& g, double fe, const StateArrays& state,
                          std::size_t k, double dt, double& elastic, double& roll) {
    return Law::Rolling::template torque<E>(c, g, fe, Law::Tangential::stiffness(c, g), state.rolling[k], dt,
                                            elastic, roll);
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

template <typename Law, unsigned E>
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
            const ContactForce f = contact_law<Law, E>(c, g, state, k, dt, elastic, slip, viscous);
            if constexpr (has(E, kFriction) && has(E, kRolling)) {
                // Each body's torque from the pair as one sum (one addition a body in
                // its load: the wide kernel computes the sums eight pairs at a time).
                const double m = rolling_law<Law, E>(c, g, f.fe, state, k, dt, elastic, roll);
                const double ti = g.arm_i * f.s + m, tj = g.arm_j * f.s - m;
                load[i].t += ti;
                lj.t += tj;
            } else if constexpr (has(E, kFriction)) {
                load[i].t += g.arm_i * f.s;
                lj.t += g.arm_j * f.s;
            } else if constexpr (has(E, kRolling)) {
                const double m = rolling_law<Law, E>(c, g, f.fe, state, k, dt, elastic, roll);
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

template <typename Law, unsigned E>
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
            const ContactForce f = contact_law<Law, E>(c, g, state, k, dt, elastic, slip, viscous);
            Load& ld = load[pairs[k].disk];
            if constexpr (has(E, kFriction)) ld.t += g.arm_i * f.s;
            // Against a wall R_r is the disk's radius, and the rotation is relative to the wall's.
            if constexpr (has(E, kRolling)) ld.t += rolling_law<Law, E>(c, g, f.fe, state, k, dt, elastic, roll);
            ld.fx += f.fx;
            ld.fy += f.fy;
            on_wall.force.x -= f.fx;
            on_wall.force.y -= f.fy;
            ++on_wall.contacts;
            on_wall.contact_stiffness += f.kn;
            on_wall.moment -= cross(g.point - W.pivot, {f.fx, f.fy});
        }
        add_energy<E>(a.energy, elastic, slip, viscous, roll);
    }
};

// The kernel tables of one law, indexed by the effect mask (the disk kernels
// have one more bit: kDeferSecond, the cross-pair variant).
template <typename Law>
struct Kernels {
    template <unsigned E>
    using Disk = DiskContact<Law, E>;
    template <unsigned E>
    using Wall = WallContact<Law, E>;
    static constexpr auto disk = kernel_table<Disk, kContactEffectBits + 1>();
    static constexpr auto wall = kernel_table<Wall, kContactEffectBits>();
    static DiskContactFn disk_kernel(unsigned effects, bool cross) {
        return disk[(effects & kContactMask) | (cross ? kDeferSecond : 0u)];
    }
    static WallContactFn wall_kernel(unsigned effects) { return wall[effects & kContactMask]; }
};

}  // namespace kernels

// The registry row of the model made of `Law` (core/contact_laws.hpp, ModelLaw).
template <typename Law>
ContactModel make_model(const char* name, const char* doc) {
    return ContactModel{name,
                        doc,
                        Law::params(),
                        Law::history(),
                        &Law::mix,
                        &Law::stiffness,
                        &Law::effects,
                        &Law::elastic_energy,
                        &kernels::Kernels<Law>::disk_kernel,
                        &kernels::Kernels<Law>::wall_kernel};
}

}  // namespace grainlab
