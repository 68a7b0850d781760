// Contact models as plug-ins. A model is a normal law, a tangential law, a
// rolling law and a damping law (core/contact_laws.hpp); each declares its
// parameters (name, default, unit, check, doc), its mixing rule for a pair of
// materials, the per-pair history it keeps and its stiffness at a contact.
// A model's row (ContactModel) carries that, and its own contact kernels,
// specialised only for its laws; the registry (core/contact_models.cpp) lists
// the rows by name. Materials, scene:material{}, material:get(), checkpoints
// and the state hash iterate a model's declared parameters and history.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "core/contact_geometry.hpp"

namespace grainlab {

struct DiskContactArgs;
struct WallContactArgs;
using DiskContactFn = void (*)(const DiskContactArgs&);
using WallContactFn = void (*)(const WallContactArgs&);

// What a parameter's value must satisfy (all: finite).
enum class Check { kPositive, kNonNegative, kFraction, kPoisson };
bool passes(Check check, double value);
const char* describe(Check check);   // "> 0", ...

struct ParamSpec {
    const char* name;
    double fallback;   // the default
    const char* unit;
    Check check;
    const char* doc;   // one line
};

// A pair of materials' coefficients, mixed once per pair of materials by
// each law into its own slots (what a slot holds is the law's: e.g. the
// linear normal law keeps k_n and 1/k_n, the Hertz law E*).
struct PairCoefficients {
    double normal[2] = {0.0, 0.0};
    double shear[3] = {0.0, 0.0, 0.0};
    double rolling[2] = {0.0, 0.0};
    double damping = 0.0;
};

// One contact's stiffnesses at its geometry, for the time step's bound, the
// servo's gain and the contact output; `dashpot` is the viscous coefficient
// c = 2 z sqrt(m_eff k_n), `friction` the Coulomb coefficient.
struct PairStiffness {
    double kn = 0.0, ks = 0.0, kr = 0.0, dashpot = 0.0, friction = 0.0;
};

// The per-pair history slots a law may keep (PairSet's arrays).
enum class History { kShear, kRolling };
const char* history_name(History h);

struct Material;

struct ContactModel {
    const char* name;
    const char* doc;
    std::vector<ParamSpec> params;     // of a body's material, density apart
    std::vector<History> history;      // per-pair contact history its laws keep
    // The pair's coefficients from the two materials' parameter values
    // (`a`, `b`: in the order of `params`).
    PairCoefficients (*mix)(const double* a, const double* b);
    PairStiffness (*stiffness)(const PairCoefficients& c, const ContactGeometry& g);
    // The effects a pair needs: kFriction, kViscous, kRolling (core/effects.hpp).
    unsigned (*effects)(const PairCoefficients& c);
    // The elastic energy of a contact with normal force fn and shear force fs.
    double (*elastic_energy)(const PairCoefficients& c, const ContactGeometry& g, double fn, double fs);
    DiskContactFn (*disk_kernel)(unsigned effects, bool cross);
    WallContactFn (*wall_kernel)(unsigned effects);

    // Index of parameter `param` in `params`; throws an InputError naming
    // `where` and listing the model's parameters when it has none such.
    std::size_t index(std::string_view param, const char* where) const;
};

// The registry: every model, by name.
const std::vector<const ContactModel*>& contact_models();
// The model called `name`; an InputError naming `where` and the models otherwise.
const ContactModel& contact_model(std::string_view name, const char* where);

// The stiffnesses of the pair at a contact (the time step's and the servo's).
inline PairStiffness pair_stiffness(const ContactModel& model, const PairCoefficients& c, const ContactGeometry& g) {
    return model.stiffness(c, g);
}

}  // namespace grainlab
