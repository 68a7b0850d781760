// The "equivalent" rolling friction of a disk standing in for a binary clump:
// equal rolling work over one revolution, delta R1 F_n = 2 pi mu_r R2 F_n, with
// R1/R2 from equal area of the clump (two disks of radius R1, centres
// delta R1 apart; the overlap counted once) and the disk (radius R2).
#pragma once

namespace grainlab {

struct RollingEquivalence {
    double mu_r;       // delta R1 / (2 pi R2)
    double r1_over_r2;
};

// delta in [0, 2]; throws InputError outside.
RollingEquivalence equivalent_rolling_friction(double delta);

}  // namespace grainlab
