// A 2x2 tensor (stress, velocity gradient, strain rate) for measurements, and
// its principal values and direction. Sign conventions are the caller's: the
// measurements hand over stress and strain rate compression positive.
#pragma once

namespace grainlab {

struct Tensor2 {
    double xx = 0, xy = 0, yx = 0, yy = 0;
};

// Principal values of the symmetric part, and the inclination of the MAJOR
// principal direction (the larger eigenvalue: with compression positive, the
// most compressive one) to the +x axis,
//     theta = atan2(2 s_xy, s_xx - s_yy) / 2   in (-pi/2, pi/2] [rad],
// so tan 2 theta = 2 s_xy / (s_xx - s_yy) on the branch of the larger
// eigenvalue. An isotropic tensor has no direction: theta = 0 then.
struct Principal {
    double major = 0, minor = 0;   // eigenvalues, major >= minor
    double theta = 0;              // [rad]
};
Principal principal(const Tensor2& t);

// Symmetric part with the sign flipped: the strain rate, compression positive,
// of a velocity gradient L (d v_i / d x_j): -(L + L^T) / 2.
Tensor2 compression_rate(const Tensor2& velocity_gradient);

}  // namespace grainlab
