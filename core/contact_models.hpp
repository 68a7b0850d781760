// The contact models (one file each, core/model_*.cpp); the registry row of
// each is listed in core/contact_models.cpp.
#pragma once

#include "core/contact_model.hpp"

namespace grainlab {

const ContactModel& linear_model();
const ContactModel& hertz_mindlin_model();

}  // namespace grainlab
