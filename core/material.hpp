// Materials are per body: a contact model (core/contact_model.hpp) and the
// values of its declared parameters, plus the density. A contact mixes the two
// bodies' values by each law's rule (e.g. stiffnesses in series, the smaller
// friction). A scene uses one contact model: every material names the same.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/contact_model.hpp"

namespace grainlab {

struct Material {
    std::string model = "linear";   // a name of the registry (contact_models())
    double density = 2650.0;        // kg/m^3 (disks have unit thickness)
    // The model's parameters in its declared order; fewer than declared: the
    // rest take their defaults (normalised by validate, Material::operator[]).
    std::vector<double> values;
    std::string name;

    const ContactModel& contact_model() const;   // throws InputError for an unknown name
    // A parameter by name (the defaults filled in first); an InputError
    // listing the model's parameters for a name it has not.
    double& operator[](std::string_view param);
    double operator[](std::string_view param) const;
};

// Resolves the model, fills in the defaults and checks every value against
// its declared check; InputErrors say `where`, the parameter and the value.
void validate(Material& m, const char* where);

PairCoefficients combine(const Material& a, const Material& b);

// Square table of pair coefficients indexed [a * count + b].
struct MaterialTable {
    std::vector<Material> materials;
    std::vector<PairCoefficients> pairs;   // disk-disk
    std::size_t add(const Material& m, const char* where = "material");   // returns the index
    void replace(std::size_t index, const Material& m);
    const PairCoefficients& pair(std::uint32_t a, std::uint32_t b) const {
        return pairs[a * materials.size() + b];
    }
    std::size_t size() const { return materials.size(); }
    // The scene's contact model: the materials'; the default model before any.
    const ContactModel& model() const;
    // kFriction, kViscous, kRolling as any pair of materials needs them.
    unsigned effects() const;
};

}  // namespace grainlab
