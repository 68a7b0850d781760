// The linear model (PFC's linear with rrlinear rolling resistance): linear
// normal spring, linear shear spring with Coulomb slip, elastic-perfectly-
// plastic rolling resistance, viscous normal dashpot.
#include "core/contact_kernel_impl.hpp"
#include "core/contact_models.hpp"

namespace grainlab {

namespace {
using Law = LinearLaw;
}  // namespace

const ContactModel& linear_model() {
    static const ContactModel model = [] {
        ContactModel m = make_model<Law>(
            "linear",
            "linear normal and shear springs (per body, in series), Coulomb slip, rolling resistance, dashpot");
#if defined(__AVX512F__)
        // Disk-disk and disk-wall eight pairs at a time: the same bits (core/model_linear_avx512.cpp).
        m.disk_kernel = &linear_wide_disk_kernel;
        m.wall_kernel = &linear_wide_wall_kernel;
#endif
        return m;
    }();
    return model;
}

DiskContactFn linear_one_pair_disk_kernel(unsigned effects, bool cross) {
    return kernels::Kernels<Law>::disk_kernel(effects, cross);
}

WallContactFn linear_one_pair_wall_kernel(unsigned effects) { return kernels::Kernels<Law>::wall_kernel(effects); }

}  // namespace grainlab
