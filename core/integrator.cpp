#include "core/integrator.hpp"

#include <algorithm>
#include <cmath>

#include "core/effects.hpp"

namespace grainlab {

namespace {

// Integrator variants use their own 4-bit index (see index_of below).
enum : unsigned { kIEnergy = 1, kIDamping = 2, kIGravity = 4, kIFixity = 8, kIApplied = 16 };

inline double sign(double v) { return v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0); }

template <unsigned I>
struct Leapfrog {
    static double run(const IntegratorArgs& a) {
        DiskStore& s = *a.disks;
        const std::size_t n = s.size();
        DiskKin* kin = s.kin.data();
        Load* load = s.load.data();
        const double* inv_m = s.inv_mass.data();
        const double* inv_i = s.inv_inertia.data();
        double* angle = s.angle.data();
        const Vec2* ref = s.ref.data();
        const double hv = a.dt_velocity, hx = a.dt, alpha = a.local_damping;
        double max_d2 = 0.0;
        double ke = 0.0, pe = 0.0, damp = 0.0, bwork = 0.0, awork = 0.0;
        for (std::size_t k = 0; k < n; ++k) {
            DiskKin& d = kin[k];
            double fx = load[k].fx, fy = load[k].fy, t = load[k].t;
            load[k] = Load{};
            if constexpr ((I & kIApplied) != 0) {
                // Applied loads do work like any force: the leapfrog balance books it below.
                fx += s.applied[k].fx;
                fy += s.applied[k].fy;
                t += s.applied[k].t;
                if constexpr ((I & kIEnergy) != 0)
                    awork += 0.5 * hv *
                             (s.applied[k].fx * d.vx + s.applied[k].fy * d.vy + s.applied[k].t * d.w);
            }
            if constexpr ((I & kIGravity) != 0) {
                fx += d.m * a.gravity.x;
                fy += d.m * a.gravity.y;
                if constexpr ((I & kIEnergy) != 0) pe -= d.m * (a.gravity.x * d.x + a.gravity.y * d.y);
            }
            double dfx = 0.0, dfy = 0.0, dt_ = 0.0;
            if constexpr ((I & kIDamping) != 0) {
                dfx = -alpha * std::fabs(fx) * sign(d.vx);
                dfy = -alpha * std::fabs(fy) * sign(d.vy);
                dt_ = -alpha * std::fabs(t) * sign(d.w);
            }
            double vx = d.vx + (fx + dfx) * inv_m[k] * hv;
            double vy = d.vy + (fy + dfy) * inv_m[k] * hv;
            double w = d.w + (t + dt_) * inv_i[k] * hv;
            if constexpr ((I & kIFixity) != 0) {
                if (d.fixity != 0) {
                    // A held degree of freedom keeps its velocity; whatever holds it
                    // supplies the force that cancels the load on it.
                    if (d.fixity & kFixX) {
                        vx = d.vx;
                        if constexpr ((I & kIEnergy) != 0) bwork -= fx * vx * hv;
                        dfx = 0.0;
                    }
                    if (d.fixity & kFixY) {
                        vy = d.vy;
                        if constexpr ((I & kIEnergy) != 0) bwork -= fy * vy * hv;
                        dfy = 0.0;
                    }
                    if (d.fixity & kFixRotation) {
                        w = d.w;
                        if constexpr ((I & kIEnergy) != 0) bwork -= t * w * hv;
                        dt_ = 0.0;
                    }
                }
            }
            if constexpr ((I & kIEnergy) != 0) {
                const double m = d.m, inertia = 1.0 / inv_i[k];
                ke += 0.5 * (m * (d.vx * vx + d.vy * vy) + inertia * d.w * w);
                // Damping work over the step with the mean of the two half-step velocities.
                damp -= 0.5 * hv * (dfx * (d.vx + vx) + dfy * (d.vy + vy) + dt_ * (d.w + w));
            }
            if constexpr ((I & kIApplied) != 0 && (I & kIEnergy) != 0)
                awork += 0.5 * hv * (s.applied[k].fx * vx + s.applied[k].fy * vy + s.applied[k].t * w);
            d.vx = vx;
            d.vy = vy;
            d.w = w;
            d.x += vx * hx;
            d.y += vy * hx;
            angle[k] += w * hx;
            const double ex = d.x - ref[k].x, ey = d.y - ref[k].y;
            max_d2 = std::max(max_d2, ex * ex + ey * ey);
        }
        if constexpr ((I & kIEnergy) != 0) {
            a.energy->kinetic += ke;
            a.energy->gravity_potential += pe;
            a.energy->local_damping += damp;
            a.energy->boundary_work += bwork + awork;
        }
        return max_d2;
    }
};

constexpr auto kIntegrators = kernel_table<Leapfrog, 5>();

unsigned index_of(unsigned effects) {
    return (has(effects, kTrackEnergy) ? kIEnergy : 0u) | (has(effects, kLocalDamping) ? kIDamping : 0u) |
           (has(effects, kGravity) ? kIGravity : 0u) | (has(effects, kFixity) ? kIFixity : 0u) |
           (has(effects, kAppliedLoad) ? kIApplied : 0u);
}

}  // namespace

IntegrateFn integrator(unsigned effects) { return kIntegrators[index_of(effects)]; }

}  // namespace grainlab
