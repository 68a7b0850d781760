#include "core/contact_model.hpp"

#include <string>

#include "core/error.hpp"

namespace grainlab {

bool passes(Check check, double v) {
    switch (check) {
        case Check::kPositive: return v > 0;
        case Check::kNonNegative: return v >= 0;
        case Check::kFraction: return v >= 0 && v < 1;
        case Check::kPoisson: return v > -1 && v < 0.5;
    }
    return false;
}

const char* describe(Check check) {
    switch (check) {
        case Check::kPositive: return "> 0";
        case Check::kNonNegative: return ">= 0";
        case Check::kFraction: return "in [0, 1)";
        case Check::kPoisson: return "in (-1, 0.5)";
    }
    return "?";
}

const char* history_name(History h) { return h == History::kShear ? "shear" : "rolling"; }

std::size_t ContactModel::index(std::string_view param, const char* where) const {
    std::string names;
    for (std::size_t k = 0; k < params.size(); ++k) {
        if (param == params[k].name) return k;
        names += (k ? ", " : "") + std::string(params[k].name);
    }
    throw InputError(message(where, ": model '", name, "' has no parameter '", param, "' (its parameters: density, ",
                             names, ")"));
}

const ContactModel& contact_model(std::string_view name, const char* where) {
    std::string names;
    for (const ContactModel* m : contact_models()) {
        if (name == m->name) return *m;
        names += (names.empty() ? "" : ", ") + std::string(m->name);
    }
    throw InputError(message(where, ": unknown contact model '", name, "' (the models: ", names, ")"));
}

}  // namespace grainlab
