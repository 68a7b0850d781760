// The registry of contact models: one row per model, the first the default.
#include "core/contact_models.hpp"

namespace grainlab {

const std::vector<const ContactModel*>& contact_models() {
    static const std::vector<const ContactModel*> models = {&linear_model(), &hertz_mindlin_model()};
    return models;
}

}  // namespace grainlab
