// The contact law for disk-disk and disk-wall candidates, one template per
// pair type over the effect mask. Stateless apart from the explicit inputs:
// geometry and velocities in, forces into Load, shear state updated in place.
//
// Conventions: n points from body i to body j (from the disk to the wall);
// t = perp(n); the shear force s acts on i along +t and on j along -t; the
// normal force fn >= 0 (elastic part) pushes i along -n.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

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
    double contact_stiffness = 0.0;  // sum of kn of its contacts
    std::uint32_t contacts = 0;
};

struct WallContactArgs : ContactArgs {
    WallPairs* pairs;
    std::size_t begin, end;
    const std::vector<Wall>* walls;
    WallLoad* wall_loads;   // one per wall
};

using DiskContactFn = void (*)(const DiskContactArgs&);
using WallContactFn = void (*)(const WallContactArgs&);

// Number of effect bits the contact kernels are specialised on.
constexpr unsigned kContactEffectBits = 4;   // kFriction, kViscous, kTrackEnergy, kRolling
DiskContactFn disk_contact_kernel(unsigned effects, bool cross = false);
WallContactFn wall_contact_kernel(unsigned effects);

// A deferred load and the row it goes to.
struct DeferredLoad {
    std::uint32_t row, slot;
};

// load[d.row] += deferred[d.slot] for the entries [begin, end), in that order.
void apply_deferred(const DeferredLoad* begin, const DeferredLoad* end, const Load* deferred, Load* load);

// The shear update shared by both pair types: incremental spring, Coulomb cap.
// The rolling torque follows the same elastic-perfectly-plastic law (spring
// k_r on the relative rotation, cap mu_r R_r F_n), so it uses this too.
// Returns the new shear force; adds the slip work to `slip_energy`.
// Slip work: the leapfrog kinetic energy takes the shear force's work by the
// trapezoid rule, (s_old + s_new) / 2 * vt dt, so the loss that closes the
// ledger exactly is (s_old + s_new) (s_trial - s_new) / (2 ks), i.e.
// (sign * s_old + cap) (|s_trial| - cap) / (2 ks). (It equals cap (|s_trial| -
// cap) / ks only in steady sliding, s_old = s_new; using that always left an
// O(dt) error, e.g. 15% of the friction loss in oblique collisions at w dt = 0.1.)
//
// Branch-free: the sign of the shear force is as good as random from contact
// to contact, and a branch on it mispredicted about every other contact (a
// quarter of the frictional kernel's time). The clamp is min/max, and the slip
// work is multiplied by max(|s_trial| - cap, 0), which adds exactly zero to
// the sum while the contact sticks.
// `inv_k` is 1/ks (the slip work's divisor, read only for the bookkeeping).
inline double shear_update(double s, double ks, double inv_k, double vt, double dt, double cap,
                           double& slip_energy) {
    const double trial = s - ks * vt * dt;
    const double excess = std::max(std::fabs(trial) - cap, 0.0);
    slip_energy += (std::copysign(1.0, trial) * s + cap) * excess * (0.5 * inv_k);
    return std::min(std::max(trial, -cap), cap);
}

}  // namespace grainlab
