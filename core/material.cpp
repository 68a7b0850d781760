#include "core/material.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace grainlab {

void validate(const Material& m, const char* where) {
    require(std::isfinite(m.density) && m.density > 0, where, "density", "> 0", m.density);
    require(std::isfinite(m.kn) && m.kn > 0, where, "kn", "> 0", m.kn);
    require(std::isfinite(m.ks) && m.ks >= 0, where, "ks", ">= 0", m.ks);
    require(std::isfinite(m.friction) && m.friction >= 0, where, "friction", ">= 0", m.friction);
    require(std::isfinite(m.damping_ratio) && m.damping_ratio >= 0 && m.damping_ratio < 1, where,
            "damping_ratio", "in [0, 1)", m.damping_ratio);
    require(std::isfinite(m.rolling_friction) && m.rolling_friction >= 0, where, "rolling_friction", ">= 0",
            m.rolling_friction);
    require(std::isfinite(m.rolling_stiffness) && m.rolling_stiffness >= 0, where, "rolling_stiffness",
            ">= 0 (0: k_s R_r^2)", m.rolling_stiffness);
}

PairCoefficients combine(const Material& a, const Material& b) {
    PairCoefficients c;
    c.kn = series(a.kn, b.kn);
    c.ks = (a.ks > 0 && b.ks > 0) ? series(a.ks, b.ks) : 0.0;
    c.friction = std::min(a.friction, b.friction);
    c.damping_ratio = std::max(a.damping_ratio, b.damping_ratio);
    c.rolling_friction = std::min(a.rolling_friction, b.rolling_friction);
    // Explicit rolling stiffnesses are per body, in series like kn and ks; a
    // body without one (e.g. a wall) counts as rigid in rolling.
    const double ka = a.rolling_stiffness, kb = b.rolling_stiffness;
    c.rolling_stiffness = (ka > 0 && kb > 0) ? series(ka, kb) : std::max(ka, kb);
    c.inv_kn = c.kn > 0 ? 1.0 / c.kn : 0.0;
    c.inv_ks = c.ks > 0 ? 1.0 / c.ks : 0.0;
    return c;
}

namespace {

void rebuild_pairs(MaterialTable& t) {
    const std::size_t n = t.materials.size();
    t.pairs.assign(n * n, {});
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = 0; j < n; ++j) t.pairs[i * n + j] = combine(t.materials[i], t.materials[j]);
}

}  // namespace

std::size_t MaterialTable::add(const Material& m) {
    validate(m, "material");
    materials.push_back(m);
    rebuild_pairs(*this);
    return materials.size() - 1;
}

void MaterialTable::replace(std::size_t index, const Material& m) {
    validate(m, "material");
    materials.at(index) = m;
    rebuild_pairs(*this);
}

bool MaterialTable::any_friction() const {
    return std::any_of(materials.begin(), materials.end(),
                       [](const Material& m) { return m.friction > 0 && m.ks > 0; });
}

bool MaterialTable::any_rolling() const {
    return std::any_of(pairs.begin(), pairs.end(), [](const PairCoefficients& c) { return c.rolling_friction > 0; });
}

bool MaterialTable::any_viscous() const {
    return std::any_of(materials.begin(), materials.end(),
                       [](const Material& m) { return m.damping_ratio > 0; });
}

}  // namespace grainlab
