// Central-difference (leapfrog) integration, as PFC: velocities live at half
// steps, positions at whole steps. Local damping, gravity, held degrees of
// freedom, applied loads and energy bookkeeping are compiled in only when
// used. Free disks and rigid clumps share one per-body update.
#pragma once

#include "core/clumps.hpp"
#include "core/disks.hpp"
#include "core/energy.hpp"
#include "core/vec2.hpp"

namespace grainlab {

struct IntegratorArgs {
    DiskStore* disks;
    ClumpStore* clumps;
    // The bodies to advance: free-disk rows [begin, end) for the disk
    // integrator, clumps [begin, end) for the clump integrator.
    std::size_t begin, end;
    Vec2 gravity;
    double local_damping;     // alpha in F_d = -alpha |F| sign(v), per degree of freedom
    double dt_velocity;       // (dt(n-1/2) + dt(n+1/2)) / 2: the velocity update's step
    double dt;                // dt(n+1/2): the position update's step
    EnergyStep* energy;
};

// Each advances its bodies, clears the loads it read, and returns the largest
// squared displacement of a disk (member disks included) since the last
// pair-list build, or NaN if any position or velocity is no longer finite.
using IntegrateFn = double (*)(const IntegratorArgs&);
IntegrateFn disk_integrator(unsigned effects);
IntegrateFn clump_integrator(unsigned effects);
// The clump integrator without its AVX-512 blocks: the reference the blocks
// are tested against (tests/core/test_clump_integrator.cpp).
IntegrateFn scalar_clump_integrator(unsigned effects);

}  // namespace grainlab
