// First: they include the intrinsics header inside a warning suppression.
#include "core/clump_integrator_avx512.hpp"
#include "core/integrator_avx512.hpp"

#include "core/integrator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "core/effects.hpp"

namespace grainlab {

namespace {

// Integrator variants use their own 5-bit index (see index_of below).
enum : unsigned { kIEnergy = 1, kIDamping = 2, kIGravity = 4, kIFixity = 8, kIApplied = 16 };

// sign(v) in {-1, 0, 1}, on the bits: the sign of a velocity is as good as
// random from body to body, and GCC turns every comparison form of this into
// branches (three mispredictions a disk were a third of the integrator's time).
inline double sign(double v) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    const std::uint64_t nonzero = std::uint64_t((bits << 1) != 0);   // +0 and -0 have no sign
    const std::uint64_t out = (bits & 0x8000000000000000ull) | (0x3ff0000000000000ull & (0 - nonzero));
    double r;
    std::memcpy(&r, &out, sizeof r);
    return r;
}

struct Sums {
    double ke = 0.0, pe = 0.0, damp = 0.0, work = 0.0;
};

// One rigid body's leapfrog step (three degrees of freedom). `f` is the load
// from the contacts; gravity, applied load and local damping are added here.
template <unsigned I>
inline void advance(double& x, double& y, double& vx, double& vy, double& w, double& angle, Load f,
                    const Load* applied, double m, double inv_m, double inertia, double inv_i,
                    std::uint32_t fixity, const IntegratorArgs& a, Sums& sums) {
    const double hv = a.dt_velocity, hx = a.dt, alpha = a.local_damping;
    if constexpr ((I & kIGravity) != 0) {
        f.fx += m * a.gravity.x;
        f.fy += m * a.gravity.y;
        if constexpr ((I & kIEnergy) != 0) sums.pe -= m * (a.gravity.x * x + a.gravity.y * y);
    }
    if constexpr ((I & kIApplied) != 0) {
        f.fx += applied->fx;
        f.fy += applied->fy;
        f.t += applied->t;
    }
    double dfx = 0.0, dfy = 0.0, dft = 0.0;
    if constexpr ((I & kIDamping) != 0) {
        dfx = -alpha * std::fabs(f.fx) * sign(vx);
        dfy = -alpha * std::fabs(f.fy) * sign(vy);
        dft = -alpha * std::fabs(f.t) * sign(w);
    }
    double nvx = vx + (f.fx + dfx) * inv_m * hv;
    double nvy = vy + (f.fy + dfy) * inv_m * hv;
    double nw = w + (f.t + dft) * inv_i * hv;
    if constexpr ((I & kIFixity) != 0) {
        if (fixity != 0) {
            // A held degree of freedom keeps its velocity; whatever holds it
            // supplies the force that cancels the load on it.
            if (fixity & kFixX) {
                nvx = vx;
                if constexpr ((I & kIEnergy) != 0) sums.work -= f.fx * vx * hv;
                dfx = 0.0;
            }
            if (fixity & kFixY) {
                nvy = vy;
                if constexpr ((I & kIEnergy) != 0) sums.work -= f.fy * vy * hv;
                dfy = 0.0;
            }
            if (fixity & kFixRotation) {
                nw = w;
                if constexpr ((I & kIEnergy) != 0) sums.work -= f.t * w * hv;
                dft = 0.0;
            }
        }
    }
    if constexpr ((I & kIEnergy) != 0) {
        sums.ke += 0.5 * (m * (vx * nvx + vy * nvy) + inertia * w * nw);
        // Work over the step with the mean of the two half-step velocities.
        sums.damp -= 0.5 * hv * (dfx * (vx + nvx) + dfy * (vy + nvy) + dft * (w + nw));
        if constexpr ((I & kIApplied) != 0)
            sums.work += 0.5 * hv * (applied->fx * (vx + nvx) + applied->fy * (vy + nvy) + applied->t * (w + nw));
    }
    vx = nvx;
    vy = nvy;
    w = nw;
    x += nvx * hx;
    y += nvy * hx;
    angle += nw * hx;
}

template <unsigned I>
void book(const IntegratorArgs& a, const Sums& s) {
    if constexpr ((I & kIEnergy) != 0) {
        a.energy->kinetic += s.ke;
        a.energy->gravity_potential += s.pe;
        a.energy->local_damping += s.damp;
        a.energy->boundary_work += s.work;
    } else {
        (void)a, (void)s;
    }
}

template <unsigned I>
struct DiskLeapfrog {
    static double run(const IntegratorArgs& a) {
        DiskStore& s = *a.disks;
        // Every array through its own restrict pointer, and the disk in locals:
        // otherwise each store into one array forces reloads from the others.
        DiskKin* __restrict kin = s.kin.data();
        Load* __restrict load = s.load.data();
        const Vec2* __restrict ref = s.ref.data();
        double* __restrict angle = s.angle.data();
        const double* __restrict inv_mass = s.inv_mass.data();
        const double* __restrict inv_inertia = s.inv_inertia.data();
        const Load* __restrict applied = (I & kIApplied) != 0 ? s.applied.data() : nullptr;
        // `poison` stays 0 while every value is finite and becomes NaN otherwise
        // (0 * inf and 0 * NaN are NaN): a free check that survives std::max.
        double max_d2 = 0.0, poison = 0.0;
        Sums sums;
        std::size_t first = a.begin;
#if defined(__AVX512F__)
        if constexpr ((I & (kIFixity | kIApplied)) == 0) {
            const std::size_t blocks = (a.end - a.begin) / 8;
            const avx512::Block b =
                avx512::advance_disks<(I & kIDamping) != 0, (I & kIGravity) != 0, (I & kIEnergy) != 0>(
                    kin, load, ref, angle, inv_mass, inv_inertia, a.begin, blocks, a.gravity, a.local_damping,
                    a.dt_velocity, a.dt);
            max_d2 = b.max_d2;
            poison = b.poison;
            sums.ke = b.ke, sums.pe = b.pe, sums.damp = b.damp;
            first += 8 * blocks;   // the rest one by one below
        }
#endif
        for (std::size_t k = first; k < a.end; ++k) {
            DiskKin d = kin[k];
            const Load f = load[k];
            load[k] = Load{};
            advance<I>(d.x, d.y, d.vx, d.vy, d.w, angle[k], f, (I & kIApplied) != 0 ? applied + k : nullptr, d.m,
                       inv_mass[k], (I & kIEnergy) != 0 ? 1.0 / inv_inertia[k] : 0.0, inv_inertia[k], d.fixity, a,
                       sums);
            kin[k] = d;
            const double ex = d.x - ref[k].x, ey = d.y - ref[k].y, e2 = ex * ex + ey * ey;
            max_d2 = std::max(max_d2, e2);
            poison += 0.0 * (e2 + d.w);   // a velocity that is not finite makes e2 so
        }
        book<I>(a, sums);
        return max_d2 + poison;
    }
};

// Vectorised: the AVX-512 path takes the blocks of eight binary clumps it can
// (core/clump_integrator_avx512.hpp), the one-clump loop the rest; both give
// the same bits. Without it, the one-clump loop alone (for the tests).
template <unsigned I, bool Vectorised>
struct ClumpLeapfrogAs {
    static double run(const IntegratorArgs& a) {
        DiskStore& s = *a.disks;
        ClumpStore& c = *a.clumps;
        // As the disk loop: restrict pointers and the body in locals, or every
        // store into one array forces reloads from all the others.
        DiskKin* __restrict kin = s.kin.data();
        Load* __restrict load = s.load.data();
        const Vec2* __restrict ref = s.ref.data();
        double* __restrict member_angle = s.angle.data();
        const std::uint32_t* __restrict first = c.first.data();
        const std::uint32_t* __restrict member_row = c.member_row.data();
        const Vec2* __restrict member_offset = c.member_offset.data();
        Vec2* __restrict pos = c.pos.data();
        Vec2* __restrict vel = c.vel.data();
        Vec2* __restrict rot = c.rot.data();
        double* __restrict omega = c.w.data();
        double* __restrict angle = c.angle.data();
        double max_d2 = 0.0, poison = 0.0;
        Sums sums;
        auto one_clump = [&](std::size_t k) {
            // Gather: the members' forces, and their moments about the centroid.
            Vec2 p = pos[k], v = vel[k];
            double w = omega[k], turn = angle[k];
            Load f;
            for (std::uint32_t m = first[k]; m < first[k + 1]; ++m) {
                const std::uint32_t row = member_row[m];
                const Load l = load[row];
                load[row] = Load{};
                f.fx += l.fx;
                f.fy += l.fy;
                f.t += l.t + cross(Vec2{kin[row].x, kin[row].y} - p, {l.fx, l.fy});
            }
            const Load* applied = (I & kIApplied) != 0 ? &c.applied[k] : nullptr;
            advance<I>(p.x, p.y, v.x, v.y, w, turn, f, applied, c.mass[k], c.inv_mass[k], c.inertia[k],
                       c.inv_inertia[k], c.fixity[k], a, sums);
            pos[k] = p, vel[k] = v, omega[k] = w, angle[k] = turn;
            // Place the members: x = X + R(angle) offset, v = V + w x (x - X).
            const Vec2 r = turned(rot[k], w * a.dt);
            rot[k] = r;
            for (std::uint32_t m = first[k]; m < first[k + 1]; ++m) {
                const std::uint32_t row = member_row[m];
                const Vec2 arm = rotate(member_offset[m], r.x, r.y);
                // The displacement from the member's locals, not read back from
                // kin: GCC stores x, y, vx, vy in one 32-byte write, and loads of
                // x and y just after it wait for the store (a fifth of the stage).
                const double x = p.x + arm.x, y = p.y + arm.y;
                DiskKin& d = kin[row];
                d.x = x;
                d.y = y;
                d.vx = v.x - w * arm.y;
                d.vy = v.y + w * arm.x;
                d.w = w;
                member_angle[row] = turn;
                const double ex = x - ref[row].x, ey = y - ref[row].y, e2 = ex * ex + ey * ey;
                max_d2 = std::max(max_d2, e2);
                poison += 0.0 * (e2 + w);
            }
        };
        std::size_t k = a.begin;
#if defined(__AVX512F__)
        if constexpr (Vectorised && (I & (kIFixity | kIApplied)) == 0) {
            avx512::ClumpLanes lanes;
            const avx512::ClumpStep step{a.gravity, a.local_damping, a.dt_velocity, a.dt};
            while (k + 8 <= a.end) {
                if (avx512::advance_binary_clumps<(I & kIDamping) != 0, (I & kIGravity) != 0, (I & kIEnergy) != 0>(
                        s, c, k, step, lanes))
                    k += 8;
                else
                    one_clump(k++);
            }
            max_d2 = std::max(max_d2, _mm512_reduce_max_pd(lanes.max_d2));
            poison += _mm512_reduce_add_pd(lanes.poison);
            sums.ke += _mm512_reduce_add_pd(lanes.ke);
            sums.pe += _mm512_reduce_add_pd(lanes.pe);
            sums.damp += _mm512_reduce_add_pd(lanes.damp);
        }
#endif
        for (; k < a.end; ++k) one_clump(k);
        book<I>(a, sums);
        return max_d2 + poison;
    }
};
template <unsigned I>
using ClumpLeapfrog = ClumpLeapfrogAs<I, true>;
template <unsigned I>
using ClumpLeapfrogScalar = ClumpLeapfrogAs<I, false>;

constexpr auto kDiskIntegrators = kernel_table<DiskLeapfrog, 5>();
constexpr auto kClumpIntegrators = kernel_table<ClumpLeapfrog, 5>();
constexpr auto kScalarClumpIntegrators = kernel_table<ClumpLeapfrogScalar, 5>();

unsigned index_of(unsigned effects) {
    return (has(effects, kTrackEnergy) ? kIEnergy : 0u) | (has(effects, kLocalDamping) ? kIDamping : 0u) |
           (has(effects, kGravity) ? kIGravity : 0u) | (has(effects, kFixity) ? kIFixity : 0u) |
           (has(effects, kAppliedLoad) ? kIApplied : 0u);
}

}  // namespace

IntegrateFn disk_integrator(unsigned effects) { return kDiskIntegrators[index_of(effects)]; }
IntegrateFn clump_integrator(unsigned effects) { return kClumpIntegrators[index_of(effects)]; }
IntegrateFn scalar_clump_integrator(unsigned effects) { return kScalarClumpIntegrators[index_of(effects)]; }

}  // namespace grainlab
