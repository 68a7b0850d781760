// The effects a scene uses, as bits. Kernels are templates over this mask and
// are instantiated for every combination, so an unused effect is compiled out
// of the loop instead of tested per contact; the scene picks the instance once
// per batch of steps. The contact kernels are instantiated per contact model
// (core/contact_kernel_impl.hpp), over its four contact bits only: a new model
// adds its own kernels, it does not double everyone's.
#pragma once

#include <array>
#include <utility>

namespace grainlab {

enum Effect : unsigned {
    kFriction = 1u << 0,       // shear spring with Coulomb slip
    kViscous = 1u << 1,        // viscous normal dashpot
    kTrackEnergy = 1u << 2,    // energy bookkeeping
    kRolling = 1u << 3,        // rolling resistance torque (elastic-perfectly-plastic)
    kLocalDamping = 1u << 4,   // integrator: Cundall local damping
    kGravity = 1u << 5,        // integrator: body force
    kFixity = 1u << 6,         // integrator: some degree of freedom is held
    kAppliedLoad = 1u << 7,    // integrator: constant user forces and torques on bodies
};

constexpr bool has(unsigned mask, unsigned effect) { return (mask & effect) != 0; }

// Table of Kernel<mask>::run for mask in [0, 2^Bits), indexed by the mask.
template <template <unsigned> class Kernel, unsigned... Masks>
constexpr auto kernel_table(std::integer_sequence<unsigned, Masks...>) {
    return std::array{&Kernel<Masks>::run...};
}

template <template <unsigned> class Kernel, unsigned Bits>
constexpr auto kernel_table() {
    return kernel_table<Kernel>(std::make_integer_sequence<unsigned, (1u << Bits)>{});
}

}  // namespace grainlab
