// Central-difference (leapfrog) integration of disks, as PFC: velocities live
// at half steps, positions at whole steps. Local damping, gravity, held
// degrees of freedom and energy bookkeeping are compiled in only when used.
#pragma once

#include "core/disks.hpp"
#include "core/energy.hpp"
#include "core/vec2.hpp"

namespace grainlab {

struct IntegratorArgs {
    DiskStore* disks;
    Vec2 gravity;
    double local_damping;   // alpha in F_d = -alpha |F| sign(v), per degree of freedom
    double dt_velocity;     // (dt(n-1/2) + dt(n+1/2)) / 2: the velocity update's step
    double dt;              // dt(n+1/2): the position update's step
    EnergyStep* energy;
};

// Advances every disk, clears its load, and returns the largest squared
// displacement since the last pair-list build.
using IntegrateFn = double (*)(const IntegratorArgs&);
IntegrateFn integrator(unsigned effects);

}  // namespace grainlab
