// The contact models (one file each, core/model_*.cpp); the registry row of
// each is listed in core/contact_models.cpp.
#pragma once

#include "core/contact_model.hpp"

namespace grainlab {

const ContactModel& linear_model();
// The linear model's one-pair disk-disk kernel, whatever the CPU (where the model
// itself runs eight pairs at a time: the reference of tests/core/test_contact_avx512.cpp).
DiskContactFn linear_one_pair_disk_kernel(unsigned effects, bool cross);
const ContactModel& hertz_mindlin_model();

}  // namespace grainlab
