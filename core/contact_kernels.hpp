// The contact kernels' interface: for disk-disk and disk-wall candidates, one
// kernel per pair kind, contact model (core/contact_model.hpp) and effect
// mask (core/contact_kernel_impl.hpp). Stateless apart from the explicit
// inputs: geometry and velocities in, forces into Load, contact state and the
// per-pair normal force updated in place.
//
// Conventions: n points from body i to body j (from the disk to the wall);
// t = perp(n); the shear force s acts on i along +t and on j along -t; the
// normal force fn >= 0 (elastic part) pushes i along -n.
#pragma once

#include <vector>

#include "core/contact_model.hpp"
#include "core/contacts.hpp"
#include "core/disks.hpp"
#include "core/energy.hpp"
#include "core/material.hpp"
#include "core/wall.hpp"

namespace grainlab {

struct ContactArgs {
    const DiskKin* kin;
    Load* load;
    const PairCoefficients* coeff;   // [mat_a * materials + mat_b]
    unsigned materials;
    double dt;
    EnergyStep* energy;
};

// Pairs [begin, end) of the list. A cross kernel (pairs between two parts,
// core/contacts.hpp PairOrder) puts the second body's load into
// deferred[k - begin] instead of load[j], for apply_deferred once the part of
// j is done with it.
struct DiskContactArgs : ContactArgs {
    DiskPairs* pairs;
    std::size_t begin, end;
    Load* deferred;
};

// What the bodies put on each wall in one step, summed per part.
struct WallLoad {
    Vec2 force;
    double moment = 0.0;             // about the wall's pivot
    double contact_stiffness = 0.0;  // sum of its contacts' normal stiffnesses (tangent, at their overlaps)
    std::uint32_t contacts = 0;
};

struct WallContactArgs : ContactArgs {
    WallPairs* pairs;
    std::size_t begin, end;
    const std::vector<Wall>* walls;
    WallLoad* wall_loads;   // one per wall
};

// Number of effect bits the contact kernels are specialised on.
constexpr unsigned kContactEffectBits = 4;   // kFriction, kViscous, kTrackEnergy, kRolling
// The kernels of `model` for the effect mask (cross: the cross-pair variant).
inline DiskContactFn disk_contact_kernel(const ContactModel& model, unsigned effects, bool cross = false) {
    return model.disk_kernel(effects, cross);
}
inline WallContactFn wall_contact_kernel(const ContactModel& model, unsigned effects) {
    return model.wall_kernel(effects);
}

// A deferred load and the row it goes to.
struct DeferredLoad {
    std::uint32_t row, slot;
};

// load[d.row] += deferred[d.slot] for the entries [begin, end), in that order.
void apply_deferred(const DeferredLoad* begin, const DeferredLoad* end, const Load* deferred, Load* load);

}  // namespace grainlab
