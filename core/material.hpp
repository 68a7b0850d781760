// Materials are per body (PFC's linear model): a contact combines the two
// bodies' stiffnesses in series and takes the smaller friction.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace grainlab {

struct Material {
    double density = 2650.0;      // kg/m^3 (disks have unit thickness)
    double kn = 5.0e8;            // normal stiffness of the body [N/m]
    double ks = 2.5e8;            // shear stiffness of the body [N/m]
    double friction = 0.5;        // Coulomb sliding friction coefficient
    double damping_ratio = 0.0;   // viscous normal damping, fraction of critical
    double rolling_friction = 0.0;   // mu_r: the rolling torque is capped at mu_r R_r |F_n|
    double rolling_stiffness = 0.0;  // k_r of the body [N m/rad]; 0: the contact uses k_s R_r^2
    std::string name;
};

void validate(const Material& m, const char* where);

// Coefficients of the contact law for one pair of materials, precomputed so
// that the contact loop reads them from a table instead of combining them.
struct PairCoefficients {
    double kn = 0.0, ks = 0.0, friction = 0.0, damping_ratio = 0.0;
    double rolling_friction = 0.0;
    double rolling_stiffness = 0.0;   // 0: k_s R_r^2 from the pair's radii
    // 1/kn and 1/ks (0 for ks = 0): the energy bookkeeping multiplies instead of
    // dividing three times per contact.
    double inv_kn = 0.0, inv_ks = 0.0;
};

// The contact's rolling stiffness for rolling radius rr.
inline double rolling_stiffness(const PairCoefficients& c, double rr) {
    return c.rolling_stiffness > 0 ? c.rolling_stiffness : c.ks * rr * rr;
}

inline double series(double a, double b) { return a * b / (a + b); }

PairCoefficients combine(const Material& a, const Material& b);

// Square table of pair coefficients indexed [a * count + b].
struct MaterialTable {
    std::vector<Material> materials;
    std::vector<PairCoefficients> pairs;   // disk-disk
    std::size_t add(const Material& m);    // returns the index
    void replace(std::size_t index, const Material& m);
    const PairCoefficients& pair(std::uint32_t a, std::uint32_t b) const {
        return pairs[a * materials.size() + b];
    }
    std::size_t size() const { return materials.size(); }
    bool any_friction() const;
    bool any_viscous() const;
    bool any_rolling() const;
};

}  // namespace grainlab
