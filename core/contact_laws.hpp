// The laws a contact model is made of, one struct per law, each with
//   params      its parameters (a body's material holds their values),
//   mix         the pair's coefficients from two bodies' values, into its slots,
//   history     the per-pair history it keeps,
//   stiffness   its stiffness at a contact (the time step, the servo),
// and its force, inline for the kernels (core/contact_kernel_impl.hpp).
// A model (ModelLaw) is one law of each kind: normal, tangential, rolling, damping.
//
// Conventions (the kernels'): n from body i to body j, t = perp(n); the shear
// force s acts on i along +t; the elastic normal force fe >= 0 pushes i along -n.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>

#include "core/contact_geometry.hpp"
#include "core/contact_model.hpp"
#include "core/effects.hpp"
#include "core/error.hpp"

namespace grainlab {

inline double series(double a, double b) { return a * b / (a + b); }

// A body's parameter values by name, for the mixing rules (not hot).
struct ParamValues {
    const std::vector<ParamSpec>* specs;
    const double* values;
    double operator()(const char* name) const {
        for (std::size_t k = 0; k < specs->size(); ++k)
            if (std::strcmp((*specs)[k].name, name) == 0) return values[k];
        throw InputError(message("contact model: no parameter '", name, "'"));
    }
};

// The force of a normal law at a contact: fe, and its tangent stiffness
// dfe/d(overlap) there (the dashpot's, the time step's and the servo's k_n).
struct NormalForce {
    double fe, k;
};

// The shear update shared by the tangential and rolling laws: incremental
// spring, Coulomb cap. Returns the new shear force; adds the slip work to
// `slip_energy`.
// Slip work: the leapfrog kinetic energy takes the shear force's work by the
// trapezoid rule, (s_old + s_new) / 2 * vt dt, so the loss that closes the
// ledger exactly is (s_old + s_new) (s_trial - s_new) / (2 ks), i.e.
// (sign * s_old + cap) (|s_trial| - cap) / (2 ks). (It equals cap (|s_trial| -
// cap) / ks only in steady sliding, s_old = s_new; using that always left an
// O(dt) error, e.g. 15% of the friction loss in oblique collisions at w dt = 0.1.)
//
// Branch-free: the sign of the shear force is as good as random from contact
// to contact, and a branch on it mispredicted about every other contact (a
// quarter of the frictional kernel's time). The clamp is min/max, and the slip
// work is multiplied by max(|s_trial| - cap, 0), which adds exactly zero to
// the sum while the contact sticks.
// `inv_k` is 1/ks (the slip work's divisor, read only for the bookkeeping).
inline double shear_update(double s, double ks, double inv_k, double vt, double dt, double cap,
                           double& slip_energy) {
    const double trial = s - ks * vt * dt;
    const double excess = std::max(std::fabs(trial) - cap, 0.0);
    slip_energy += (std::copysign(1.0, trial) * s + cap) * excess * (0.5 * inv_k);
    return std::min(std::max(trial, -cap), cap);
}

// ---------------------------------------------------------------- normal laws

// Linear spring: fe = k_n overlap, k_n the bodies' stiffnesses in series.
struct LinearNormal {
    static inline const std::vector<ParamSpec> params = {
        {"kn", 5.0e8, "N/m", Check::kPositive, "normal stiffness of the body (two in series at a contact)"}};
    static constexpr std::array<History, 0> history{};
    // Slots: k_n, 1/k_n (the bookkeeping multiplies instead of dividing).
    static void mix(const ParamValues& a, const ParamValues& b, PairCoefficients& c) {
        c.normal[0] = series(a("kn"), b("kn"));
        c.normal[1] = c.normal[0] > 0 ? 1.0 / c.normal[0] : 0.0;
    }
    static NormalForce force(const PairCoefficients& c, const ContactGeometry& g) {
        return {c.normal[0] * g.overlap, c.normal[0]};
    }
    static double stiffness(const PairCoefficients& c, const ContactGeometry&) { return c.normal[0]; }
    // The spring's energy at the force fe.
    static double energy(const PairCoefficients& c, const ContactGeometry&, double fe) {
        return 0.5 * fe * fe * c.normal[1];
    }
};

// ------------------------------------------------------------ tangential laws

// Linear shear spring, incremental, capped at mu fe (Coulomb).
struct CoulombShear {
    static inline const std::vector<ParamSpec> params = {
        {"ks", 2.5e8, "N/m", Check::kNonNegative, "shear stiffness of the body (two in series; 0: no shear spring)"},
        {"friction", 0.5, "1", Check::kNonNegative, "Coulomb sliding friction coefficient (the smaller at a contact)"}};
    static constexpr std::array<History, 1> history{History::kShear};
    // Slots: k_s (0 unless both bodies have one), 1/k_s (0 for k_s = 0), mu.
    static void mix(const ParamValues& a, const ParamValues& b, PairCoefficients& c) {
        const double ka = a("ks"), kb = b("ks");
        c.shear[0] = (ka > 0 && kb > 0) ? series(ka, kb) : 0.0;
        c.shear[1] = c.shear[0] > 0 ? 1.0 / c.shear[0] : 0.0;
        c.shear[2] = std::min(a("friction"), b("friction"));
    }
    static bool active(const PairCoefficients& c) { return c.shear[2] > 0 && c.shear[0] > 0; }
    static double friction(const PairCoefficients& c) { return c.shear[2]; }
    static double stiffness(const PairCoefficients& c, const ContactGeometry&) { return c.shear[0]; }
    // The new shear force from the old one `s`; adds the slip work and (with
    // the bookkeeping) the spring's energy.
    template <unsigned E, typename Geometry>
    static double update(const PairCoefficients& c, const Geometry& g, const NormalForce& n, double s, double dt,
                         double& slip, double& elastic) {
        // A pair without a shear spring (k_s = 0) is the rare case: kept off the
        // kernel's straight path.
        if (__builtin_expect(!(c.shear[0] > 0.0), 0)) return 0.0;
        const double out = shear_update(s, c.shear[0], c.shear[1], g.vt(), dt, c.shear[2] * n.fe, slip);
        if constexpr (has(E, kTrackEnergy)) elastic += 0.5 * out * out * c.shear[1];
        return out;
    }
    static double energy(const PairCoefficients& c, const ContactGeometry&, double fs) {
        return c.shear[0] > 0 ? 0.5 * fs * fs / c.shear[0] : 0.0;
    }
};

// --------------------------------------------------------------- rolling laws

// Rolling resistance, elastic-perfectly-plastic (PFC's rrlinear; the paper's
// law): the torque on the first body, M -= k_r w_rel dt, capped at mu_r R_r F_n.
// No dashpot.
struct RollingResistance {
    static inline const std::vector<ParamSpec> params = {
        {"rolling_friction", 0.0, "1", Check::kNonNegative,
         "mu_r: the rolling torque is capped at mu_r R_r F_n (the smaller at a contact; 0: none)"},
        {"rolling_stiffness", 0.0, "N m/rad", Check::kNonNegative,
         "k_r of the body (two in series; a body without one is rigid in rolling); 0: the contact uses k_s R_r^2"}};
    static constexpr std::array<History, 1> history{History::kRolling};
    // Slots: mu_r, explicit k_r (0: k_s R_r^2 from the pair's radii).
    static void mix(const ParamValues& a, const ParamValues& b, PairCoefficients& c) {
        c.rolling[0] = std::min(a("rolling_friction"), b("rolling_friction"));
        const double ka = a("rolling_stiffness"), kb = b("rolling_stiffness");
        c.rolling[1] = (ka > 0 && kb > 0) ? series(ka, kb) : std::max(ka, kb);
    }
    static bool active(const PairCoefficients& c) { return c.rolling[0] > 0; }
    // k_r at a contact whose shear stiffness is `ks`.
    static double stiffness(const PairCoefficients& c, const ContactGeometry& g, double ks) {
        return c.rolling[1] > 0 ? c.rolling[1] : ks * g.rolling_radius * g.rolling_radius;
    }
    template <unsigned E>
    static double torque(const PairCoefficients& c, const ContactGeometry& g, double fe, double ks, double& state,
                         double dt, double& elastic, double& dissipated) {
        const double kr = stiffness(c, g, ks);
        if (kr <= 0.0) return state = 0.0;
        const double inv_kr = has(E, kTrackEnergy) ? 1.0 / kr : 0.0;
        const double m =
            shear_update(state, kr, inv_kr, g.w_rel, dt, c.rolling[0] * g.rolling_radius * fe, dissipated);
        if constexpr (has(E, kTrackEnergy)) elastic += 0.5 * m * m * inv_kr;
        state = m;
        return m;
    }
};

// --------------------------------------------------------------- damping laws

// Viscous normal dashpot, c = 2 z sqrt(m_eff k_n) with k_n the normal law's
// tangent stiffness at the contact, on the approach speed at the last half
// step. It may pull (as PFC's default full-normal mode); the elastic part
// alone caps slip. Its work over [n-1, n] is taken by the trapezoid rule,
// v(n-1/2) (F(n-1) + F(n)) dt / 2, the same rule under which the leapfrog
// kinetic energy balances exactly; `last` keeps F(n-1).
struct ViscousDamping {
    static inline const std::vector<ParamSpec> params = {
        {"damping_ratio", 0.0, "1", Check::kFraction,
         "viscous normal damping, fraction of critical (the larger at a contact)"}};
    static constexpr std::array<History, 0> history{};
    static void mix(const ParamValues& a, const ParamValues& b, PairCoefficients& c) {
        c.damping = std::max(a("damping_ratio"), b("damping_ratio"));
    }
    static bool active(const PairCoefficients& c) { return c.damping > 0; }
    static double coefficient(const PairCoefficients& c, double m_eff, double kn) {
        return 2.0 * c.damping * std::sqrt(m_eff * kn);
    }
    template <unsigned E>
    static double force(const PairCoefficients& c, double kn, double m_eff, double v_approach, double dt,
                        double& last, double& dissipated) {
        return force_given<E>(2.0 * c.damping * std::sqrt(m_eff * kn), v_approach, dt, last, dissipated);
    }
    // The same with the coefficient c known (a linear spring's, cached per pair).
    template <unsigned E>
    static double force_given(double coefficient, double v_approach, double dt, double& last, double& dissipated) {
        const double f = coefficient * v_approach;
        if constexpr (has(E, kTrackEnergy)) {
            dissipated += 0.5 * dt * v_approach * (last + f);
            last = f;
        } else {
            (void)dt, (void)last, (void)dissipated;
        }
        return f;
    }
};

// ---------------------------------------------------------------- a model

template <typename N, typename T, typename R, typename D>
struct ModelLaw {
    using Normal = N;
    using Tangential = T;
    using Rolling = R;
    using Damping = D;

    static std::vector<ParamSpec> params() {
        std::vector<ParamSpec> out;
        for (const auto* list : {&N::params, &T::params, &R::params, &D::params})
            out.insert(out.end(), list->begin(), list->end());
        return out;
    }
    static std::vector<History> history() {
        std::vector<History> out;
        out.insert(out.end(), N::history.begin(), N::history.end());
        out.insert(out.end(), T::history.begin(), T::history.end());
        out.insert(out.end(), R::history.begin(), R::history.end());
        out.insert(out.end(), D::history.begin(), D::history.end());
        return out;
    }
    static PairCoefficients mix(const double* a, const double* b) {
        static const std::vector<ParamSpec> specs = params();
        const ParamValues va{&specs, a}, vb{&specs, b};
        PairCoefficients c;
        N::mix(va, vb, c);
        T::mix(va, vb, c);
        R::mix(va, vb, c);
        D::mix(va, vb, c);
        return c;
    }
    static PairStiffness stiffness(const PairCoefficients& c, const ContactGeometry& g) {
        PairStiffness s;
        s.kn = N::stiffness(c, g);
        s.ks = T::stiffness(c, g);
        s.kr = R::stiffness(c, g, s.ks);
        s.dashpot = D::coefficient(c, g.m_eff, s.kn);
        s.friction = T::friction(c);
        return s;
    }
    static unsigned effects(const PairCoefficients& c) {
        return (T::active(c) ? kFriction : 0u) | (D::active(c) ? kViscous : 0u) | (R::active(c) ? kRolling : 0u);
    }
    static double elastic_energy(const PairCoefficients& c, const ContactGeometry& g, double fn, double fs) {
        return N::energy(c, g, fn) + T::energy(c, g, fs);
    }
};

// The linear model's laws (core/model_linear.cpp; its wide kernels, core/model_linear_avx512.cpp).
using LinearLaw = ModelLaw<LinearNormal, CoulombShear, RollingResistance, ViscousDamping>;

}  // namespace grainlab
