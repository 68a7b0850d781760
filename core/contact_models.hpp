// The contact models (one file each, core/model_*.cpp); the registry row of
// each is listed in core/contact_models.cpp.
#pragma once

#include "core/contact_model.hpp"

namespace grainlab {

const ContactModel& linear_model();
// The linear model's disk-disk kernels: one pair at a time (on any CPU; the
// reference of tests/core/test_contact_avx512.cpp), and eight at a time (with
// AVX-512, core/model_linear_avx512.cpp: the model's own there).
DiskContactFn linear_one_pair_disk_kernel(unsigned effects, bool cross);
DiskContactFn linear_wide_disk_kernel(unsigned effects, bool cross);
// Its disk-wall kernels likewise.
WallContactFn linear_one_pair_wall_kernel(unsigned effects);
WallContactFn linear_wide_wall_kernel(unsigned effects);
const ContactModel& hertz_mindlin_model();

}  // namespace grainlab
