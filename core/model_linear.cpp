// The linear model (PFC's linear with rrlinear rolling resistance): linear
// normal spring, linear shear spring with Coulomb slip, elastic-perfectly-
// plastic rolling resistance, viscous normal dashpot.
#include "core/contact_kernel_avx512.hpp"
#include "core/contact_kernel_impl.hpp"
#include "core/contact_models.hpp"

namespace grainlab {

namespace {

using Law = ModelLaw<LinearNormal, CoulombShear, RollingResistance, ViscousDamping>;

#if defined(__AVX512F__)
// Disk-disk eight pairs at a time (core/contact_kernel_avx512.hpp): the same
// bits as the one-pair kernel.
template <unsigned E>
struct WideDiskContact {
    static void run(const DiskContactArgs& a) {
        avx512::linear_disk_contacts<E & kernels::kContactMask, (E & kernels::kDeferSecond) != 0>(a);
    }
};
constexpr auto kWideDisk = kernel_table<WideDiskContact, kContactEffectBits + 1>();

DiskContactFn disk_kernel(unsigned effects, bool cross) {
    return kWideDisk[(effects & kernels::kContactMask) | (cross ? kernels::kDeferSecond : 0u)];
}
#endif

}  // namespace

const ContactModel& linear_model() {
    static const ContactModel model = [] {
        ContactModel m = make_model<Law>(
            "linear",
            "linear normal and shear springs (per body, in series), Coulomb slip, rolling resistance, dashpot");
#if defined(__AVX512F__)
        m.disk_kernel = &disk_kernel;
#endif
        return m;
    }();
    return model;
}

// The one-pair kernel of the linear model, whatever the CPU (the wide
// kernel's reference in tests/core/test_contact_avx512.cpp).
DiskContactFn linear_one_pair_disk_kernel(unsigned effects, bool cross) {
    return kernels::Kernels<Law>::disk_kernel(effects, cross);
}

}  // namespace grainlab
