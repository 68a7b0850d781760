// The Hertz-Mindlin model: Hertz normal force, Mindlin's no-slip tangential
// stiffness with a Coulomb cap, the paper's rolling resistance and the viscous
// dashpot on top (the latter two are the linear model's laws, reused).
//
// Which Hertz in 2D. Two parallel cylinders (a line contact) have no closed
// force-overlap law: the overlap grows like F ln(1/F) (Johnson, Contact
// Mechanics, 1985, eq. 5.39ff), which leaves the contact's stiffness
// depending on the cylinders' length and an arbitrary datum. What 2D DEM
// codes use instead is the point-contact law of two spheres of the disks'
// radii, the disks being the equatorial sections of spheres confined to the
// plane: LAMMPS's granular pair styles (gran/hertz/history, granular hertz
// and hertz/material with "dimension 2"), LIGGGHTS and PFC2D's hertz model all
// apply the 3D formula unchanged to disks. We do the same, so that results
// compare with those codes and with the sphere theory:
//   fe  = (4/3) E* sqrt(R*) delta^(3/2),   k_n = dfe/ddelta = 2 E* a,   a = sqrt(R* delta),
//   1/E* = (1 - nu_1^2)/E_1 + (1 - nu_2^2)/E_2,   R* = r_1 r_2 / (r_1 + r_2) (a wall: R* = r),
// (Johnson 1985, eqs. 4.22-4.23), with the masses those of the unit-thickness
// disks. The collision lasts t_c = 2.9432 delta_max / v (Johnson 1985, §11.4).
// Tangential (Mindlin 1949; Mindlin and Deresiewicz 1953, as in Di Renzo and
// Di Maio 2004 and LIGGGHTS's tangential_history): the no-slip stiffness
//   k_t = 8 G* a,   1/G* = (2 - nu_1)/G_1 + (2 - nu_2)/G_2,   G = E / (2 (1 + nu)),
// on the incremental shear force, capped at mu fe. The dashpot's
// c = 2 z sqrt(m_eff k_n) takes the tangent k_n, so it grows like delta^(1/4)
// (Tsuji, Tanaka and Ishida 1992): the restitution is a function of z alone,
// not of the impact speed. The rolling stiffness's default k_t R_r^2 uses
// Mindlin's k_t.
#include "core/contact_kernel_impl.hpp"
#include "core/contact_models.hpp"

namespace grainlab {

namespace {

double effective_radius(const ContactGeometry& g) { return g.rolling_radius; }   // R*: the same as R_r

struct HertzNormal {
    static inline const std::vector<ParamSpec> params = {
        {"young", 7.0e10, "Pa", Check::kPositive, "Young's modulus E of the body"},
        {"poisson", 0.25, "1", Check::kPoisson, "Poisson's ratio nu of the body"}};
    static constexpr std::array<History, 0> history{};
    // Slots: E*, (4/3) E*.
    static void mix(const ParamValues& a, const ParamValues& b, PairCoefficients& c) {
        const double na = a("poisson"), nb = b("poisson");
        c.normal[0] = 1.0 / ((1.0 - na * na) / a("young") + (1.0 - nb * nb) / b("young"));
        c.normal[1] = 4.0 / 3.0 * c.normal[0];
    }
    // The contact radius a = sqrt(R* delta) (0 apart).
    static double contact_radius(const ContactGeometry& g) {
        return std::sqrt(effective_radius(g) * std::max(g.overlap, 0.0));
    }
    static NormalForce force(const PairCoefficients& c, const ContactGeometry& g) {
        const double a = contact_radius(g);
        return {c.normal[1] * a * std::max(g.overlap, 0.0), 2.0 * c.normal[0] * a};
    }
    static double stiffness(const PairCoefficients& c, const ContactGeometry& g) {
        return 2.0 * c.normal[0] * contact_radius(g);
    }
    // (8/15) E* sqrt(R*) delta^(5/2) = (2/5) fe delta, delta from fe (so that
    // it is the energy of the force the contact carries).
    static double energy(const PairCoefficients& c, const ContactGeometry& g, double fe) {
        if (fe <= 0) return 0.0;
        const double delta = std::cbrt(fe * fe / (c.normal[1] * c.normal[1] * effective_radius(g)));
        return 0.4 * fe * delta;
    }
};

struct MindlinShear {
    static inline const std::vector<ParamSpec> params = {
        {"friction", 0.5, "1", Check::kNonNegative, "Coulomb sliding friction coefficient (the smaller at a contact)"}};
    static constexpr std::array<History, 1> history{History::kShear};
    // Slots: 8 G*, -, mu.
    static void mix(const ParamValues& a, const ParamValues& b, PairCoefficients& c) {
        const double na = a("poisson"), nb = b("poisson");
        const double ga = a("young") / (2.0 * (1.0 + na)), gb = b("young") / (2.0 * (1.0 + nb));
        c.shear[0] = 8.0 / ((2.0 - na) / ga + (2.0 - nb) / gb);
        c.shear[2] = std::min(a("friction"), b("friction"));
    }
    static bool active(const PairCoefficients& c) { return c.shear[2] > 0; }
    static double friction(const PairCoefficients& c) { return c.shear[2]; }
    static double stiffness(const PairCoefficients& c, const ContactGeometry& g) {
        return c.shear[0] * HertzNormal::contact_radius(g);
    }
    template <unsigned E, typename Geometry>
    static double update(const PairCoefficients& c, const Geometry& g, const NormalForce& n, double s, double dt,
                         double& slip, double& elastic) {
        const double kt = stiffness(c, g);
        if (kt <= 0.0) return 0.0;
        const double inv_kt = 1.0 / kt;
        const double out = shear_update(s, kt, inv_kt, g.vt(), dt, c.shear[2] * n.fe, slip);
        if constexpr (has(E, kTrackEnergy)) elastic += 0.5 * out * out * inv_kt;
        return out;
    }
    static double energy(const PairCoefficients& c, const ContactGeometry& g, double fs) {
        const double kt = stiffness(c, g);
        return kt > 0 ? 0.5 * fs * fs / kt : 0.0;
    }
};

}  // namespace

const ContactModel& hertz_mindlin_model() {
    using Law = ModelLaw<HertzNormal, MindlinShear, RollingResistance, ViscousDamping>;
    static const ContactModel model = make_model<Law>(
        "hertz_mindlin", "Hertz normal force, Mindlin tangential stiffness with Coulomb slip, rolling resistance, "
                         "dashpot (3D formulas on the disks, as LAMMPS and PFC2D)");
    return model;
}

}  // namespace grainlab
