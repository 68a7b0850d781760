// The linear model's disk-disk kernels eight pairs at a time (core/contact_kernel_avx512.hpp),
// in a file of their own: in core/model_linear.cpp they changed the compiler's inlining of the
// one-pair wall kernels there, and with it the bits of their results.
#include "core/contact_kernel_avx512.hpp"
#include "core/contact_kernel_impl.hpp"
#include "core/contact_models.hpp"
#include "core/wall_kernel_avx512.hpp"

#if defined(__AVX512F__)
namespace grainlab {

namespace {

template <unsigned E>
struct WideDiskContact {
    static void run(const DiskContactArgs& a) {
        avx512::linear_disk_contacts<E & kernels::kContactMask, (E & kernels::kDeferSecond) != 0>(a);
    }
};
constexpr auto kWideDisk = kernel_table<WideDiskContact, kContactEffectBits + 1>();

template <unsigned E>
struct WideWallContact {
    static void run(const WallContactArgs& a) { avx512::linear_wall_contacts<LinearLaw, E>(a); }
};
constexpr auto kWideWall = kernel_table<WideWallContact, kContactEffectBits>();

}  // namespace

DiskContactFn linear_wide_disk_kernel(unsigned effects, bool cross) {
    return kWideDisk[(effects & kernels::kContactMask) | (cross ? kernels::kDeferSecond : 0u)];
}

WallContactFn linear_wide_wall_kernel(unsigned effects) { return kWideWall[effects & kernels::kContactMask]; }

}  // namespace grainlab
#endif
