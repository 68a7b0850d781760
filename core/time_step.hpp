// The critical time step from the scene. The leapfrog scheme is stable while
// dt < 2 / omega_max, where omega_max^2 is the largest eigenvalue of the
// mass-normalised stiffness matrix of the contact network. We bound that
// eigenvalue by the block form of Gershgorin's theorem over the bodies' 3x3
// blocks, with weights (core/time_step.cpp), assembling the matrix from every
// candidate pair of the Verlet list, not only the touching ones: no pair
// outside the list can touch before the next rebuild, so the bound holds
// until then. Translational (k_n, k_s) and rotational
// (k_s arm^2, and the rolling stiffness k_r) enter through the same rows.
#pragma once

#include <memory>
#include <vector>

#include "core/clumps.hpp"
#include "core/contacts.hpp"
#include "core/disks.hpp"
#include "core/material.hpp"
#include "core/wall.hpp"

namespace grainlab {

struct StepBound {
    double omega_max = 0.0;      // rad/s, upper bound (times sqrt(1 + alpha) under local damping)
    double critical_dt = 0.0;    // 2 / omega_max, reduced for viscous damping
    std::uint32_t limiting_body = 0;
};

// The bound's working arrays, kept from one call to the next (the scene
// holds one: it bounds the step at every rebuild). Taken fresh at each call,
// arrays this size may come from the system each time and cost a page fault
// per 4 KiB, about 10 us each in a VM: 3.05 ms against 1.11 at 5792 disks
// in one version. Beyond kKeepBoundScratchBodies bodies critical_step gives
// them back after each call, as before they were kept: there they would hold
// ~300 bytes a disk between rebuilds (~590 with dashpots), about as much as
// the scene itself (the budget at 1M disks is 350 in all). Copying
// one copies nothing: it is scratch, not state.
constexpr std::size_t kKeepBoundScratchBodies = std::size_t(1) << 17;

class StepBoundScratch {
public:
    StepBoundScratch();
    ~StepBoundScratch();
    StepBoundScratch(const StepBoundScratch&);
    StepBoundScratch& operator=(const StepBoundScratch&) { return *this; }
    std::size_t bytes() const;   // the memory its arrays hold (counted by core/memory.cpp)
    void release();              // gives it back

private:
    friend StepBound critical_step(const DiskStore&, const ClumpStore&, const std::vector<Wall>&,
                                   const MaterialTable&, const DiskPairs&, const WallPairs&, StepBoundScratch&,
                                   double, double);
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

// For a clump, the rows are its centroid's: each member contact enters with
// its arm r_c from the centroid, k_n (r_c x n)^2 + k_s (r_c x t)^2 + k_r.
//
// Cundall's local damping with coefficient alpha adds -alpha |F| sign(v) to
// each component of each body's force: while a component decelerates its
// body, the force is (1 + alpha) F. Frozen, that is M^-1 S K with S diagonal,
// entries in [1 - alpha, 1 + alpha], whose eigenvalues are those of S^1/2 A
// S^1/2 <= (1 + alpha) lambda_max(A); so omega^2 (and the dashpots' c, which
// the damping scales alike) is bounded with that factor. Without it a disk
// rolling on a floor under a torque diverged at 0.8 of the undamped step
// limit with alpha 0.7 (tests/core/test_rolling.cpp): the scalar bound used
// before was loose enough to hide this only where it was loose.
//
// A stiffness that grows with the overlap (Hertz) enters at the largest
// overlap the pair can reach before the next rebuild: its overlap now plus
// `overlap_margin` (the skin: no pair closes by more before a rebuild).
StepBound critical_step(const DiskStore& disks, const ClumpStore& clumps, const std::vector<Wall>& walls,
                        const MaterialTable& materials, const DiskPairs& disk_pairs, const WallPairs& wall_pairs,
                        StepBoundScratch& scratch, double local_damping, double overlap_margin);

}  // namespace grainlab
