#include "core/material.hpp"

#include <cmath>

#include "core/error.hpp"

namespace grainlab {

const ContactModel& Material::contact_model() const { return grainlab::contact_model(model, "material"); }

double& Material::operator[](std::string_view param) {
    const ContactModel& m = contact_model();
    const std::size_t k = m.index(param, "material");
    while (values.size() < m.params.size()) values.push_back(m.params[values.size()].fallback);
    return values[k];
}

double Material::operator[](std::string_view param) const {
    const ContactModel& m = contact_model();
    const std::size_t k = m.index(param, "material");
    return k < values.size() ? values[k] : m.params[k].fallback;
}

void validate(Material& m, const char* where) {
    const ContactModel& model = grainlab::contact_model(m.model, where);
    require(std::isfinite(m.density) && m.density > 0, where, "density", "> 0", m.density);
    require(m.values.size() <= model.params.size(), where, "values", "at most the model's parameters",
            m.values.size());
    while (m.values.size() < model.params.size()) m.values.push_back(model.params[m.values.size()].fallback);
    for (std::size_t k = 0; k < model.params.size(); ++k) {
        const ParamSpec& p = model.params[k];
        require(std::isfinite(m.values[k]) && passes(p.check, m.values[k]), where, p.name, describe(p.check),
                m.values[k]);
    }
}

PairCoefficients combine(const Material& a, const Material& b) {
    return a.contact_model().mix(a.values.data(), b.values.data());
}

namespace {

void rebuild_pairs(MaterialTable& t) {
    const std::size_t n = t.materials.size();
    t.pairs.assign(n * n, {});
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = 0; j < n; ++j) t.pairs[i * n + j] = combine(t.materials[i], t.materials[j]);
}

// A scene has one contact model: a material naming another is refused.
void require_one_model(const MaterialTable& t, const Material& m, std::size_t skip, const char* where) {
    for (std::size_t k = 0; k < t.materials.size(); ++k)
        if (k != skip && t.materials[k].model != m.model)
            throw InputError(message(where, ": model '", m.model, "' differs from material ", k, "'s '",
                                     t.materials[k].model, "': a scene uses one contact model"));
}

}  // namespace

std::size_t MaterialTable::add(const Material& m, const char* where) {
    Material checked = m;
    validate(checked, where);
    require_one_model(*this, checked, materials.size(), where);
    materials.push_back(checked);
    rebuild_pairs(*this);
    return materials.size() - 1;
}

void MaterialTable::replace(std::size_t index, const Material& m) {
    Material checked = m;
    validate(checked, "material");
    require_one_model(*this, checked, index, "material");
    materials.at(index) = checked;
    rebuild_pairs(*this);
}

const ContactModel& MaterialTable::model() const {
    return materials.empty() ? *contact_models().front() : materials.front().contact_model();
}

unsigned MaterialTable::effects() const {
    unsigned e = 0;
    const ContactModel& m = model();
    for (const PairCoefficients& c : pairs) e |= m.effects(c);
    return e;
}

}  // namespace grainlab
