// Measurement tensors (core/tensor2.hpp, core/field_measure.hpp,
// core/region.hpp): principal directions against closed form, the best-fit
// velocity gradient against prescribed affine fields, sub-region stress
// against the whole-sample stress.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "core/field_measure.hpp"
#include "core/measure.hpp"
#include "core/random.hpp"
#include "core/tensor2.hpp"
#include "scenes.hpp"

namespace grainlab::testing {
namespace {

double mean(const Tensor2& t) { return 0.5 * (t.xx + t.yy); }

constexpr double kDeg = M_PI / 180.0;

// sigma = p e e^T with e = (cos a, sin a): a uniaxial tensor whose major
// direction is at angle a (plus q for the minor one, at a + 90 degrees).
Tensor2 rotated_uniaxial(double p, double q, double a) {
    const double c = std::cos(a), s = std::sin(a);
    return Tensor2{p * c * c + q * s * s, (p - q) * c * s, (p - q) * c * s, p * s * s + q * c * c};
}

// The direction a line makes with +x, folded into (-90, 90] degrees.
double folded(double deg) {
    while (deg <= -90.0) deg += 180.0;
    while (deg > 90.0) deg -= 180.0;
    return deg;
}

TEST(Principal, PureShear) {
    // s_xy > 0 alone: the major (larger) value s along 45 degrees, -s along -45.
    const Principal p = principal(Tensor2{0, 2.0, 2.0, 0});
    EXPECT_NEAR(p.theta / kDeg, 45.0, 1e-12);
    EXPECT_NEAR(p.major, 2.0, 1e-14);
    EXPECT_NEAR(p.minor, -2.0, 1e-14);
    EXPECT_NEAR(principal(Tensor2{0, -2.0, -2.0, 0}).theta / kDeg, -45.0, 1e-12);
}

TEST(Principal, RotatedUniaxialInAllFourQuadrants) {
    // Major directions in each quadrant of the angle, and past +-90 (folded back:
    // a direction is a line, 100 degrees is -80).
    for (double a : {10.0, 30.0, 60.0, 89.0, 100.0, 135.0, 170.0, -10.0, -45.0, -60.0, -89.0, -120.0, -170.0}) {
        for (double q : {0.0, 0.3, -0.5}) {   // the minor value: uniaxial, biaxial, mixed signs
            const Principal p = principal(rotated_uniaxial(1.0, q, a * kDeg));
            // Round-off of the trigonometric products: ~1e-15 relative, 1e-13 degrees.
            EXPECT_NEAR(p.theta / kDeg, folded(a), 1e-10) << "a = " << a << ", q = " << q;
            EXPECT_NEAR(p.major, 1.0, 1e-14);
            EXPECT_NEAR(p.minor, q, 1e-14);
        }
    }
}

TEST(Principal, BranchesOfAtan2AtZeroAndNinetyDegrees) {
    // No shear: the major direction is x when s_xx > s_yy, y (90, not -90) when s_yy > s_xx,
    // whichever sign the zero shear carries.
    EXPECT_EQ(principal(Tensor2{2, 0, 0, 1}).theta, 0.0);
    EXPECT_EQ(principal(Tensor2{2, -0.0, -0.0, 1}).theta, 0.0);
    EXPECT_NEAR(principal(Tensor2{1, 0, 0, 2}).theta / kDeg, 90.0, 1e-12);
    EXPECT_NEAR(principal(Tensor2{1, -0.0, -0.0, 2}).theta / kDeg, 90.0, 1e-12);
    // Just either side of 90: +-(90 - eps), not a jump through 0.
    EXPECT_NEAR(principal(rotated_uniaxial(1, 0, 89.999 * kDeg)).theta / kDeg, 89.999, 1e-9);
    EXPECT_NEAR(principal(rotated_uniaxial(1, 0, 90.001 * kDeg)).theta / kDeg, -89.999, 1e-9);
    // The paper's consolidated state: sigma_v = 1.2, sigma_h = 0.8 MPa gives 90 degrees.
    EXPECT_NEAR(principal(Tensor2{0.8e6, 0, 0, 1.2e6}).theta / kDeg, 90.0, 1e-12);
}

TEST(Principal, CompressionRateOfSimpleShear) {
    // v_x = gdot y: L_xy = gdot. Compression positive, the major compression rate is
    // along 135 degrees (-45): the diagonal the shear shortens, rate gdot / 2.
    const Principal p = principal(compression_rate(Tensor2{0, 1.0, 0, 0}));
    EXPECT_NEAR(p.theta / kDeg, -45.0, 1e-12);
    EXPECT_NEAR(p.major, 0.5, 1e-15);
}

// Positions uniform in the unit square: velocities v = v0 + L x.
struct Field {
    std::vector<Vec2> x, v;
};
Field affine_field(std::size_t n, const Tensor2& L, Vec2 v0, double noise, std::uint64_t seed) {
    Random rng(seed);
    Field f;
    for (std::size_t k = 0; k < n; ++k) {
        const Vec2 p{rng.uniform(), rng.uniform()};
        Vec2 v{v0.x + L.xx * p.x + L.xy * p.y, v0.y + L.yx * p.x + L.yy * p.y};
        v = v + Vec2{noise * rng.uniform(-1.0, 1.0), noise * rng.uniform(-1.0, 1.0)};
        f.x.push_back(p);
        f.v.push_back(v);
    }
    return f;
}

TEST(VelocityFit, RecoversAnAffineFieldToRoundOff) {
    const Tensor2 L{0.3, -1.2, 0.7, -0.4};
    const Field f = affine_field(500, L, {2.0, -1.0}, 0.0, 3);
    const VelocityFit fit = fit_velocity_gradient(f.x, f.v);
    // A QR solve of a well-conditioned (centred) 500 x 3 system: errors ~1e-15 x |v|.
    EXPECT_NEAR(fit.gradient.xx, L.xx, 1e-13);
    EXPECT_NEAR(fit.gradient.xy, L.xy, 1e-13);
    EXPECT_NEAR(fit.gradient.yx, L.yx, 1e-13);
    EXPECT_NEAR(fit.gradient.yy, L.yy, 1e-13);
    EXPECT_LT(fit.rms_residual, 1e-13);
    // v at the centroid is the field's value there.
    EXPECT_NEAR(fit.velocity.x, 2.0 + L.xx * fit.centroid.x + L.xy * fit.centroid.y, 1e-13);
}

TEST(VelocityFit, NoisyFieldWithinItsStandardError) {
    const Tensor2 L{0.0, 1.0, 0.0, -0.05};   // simple shear with a little compaction
    const double noise = 0.05;               // uniform in [-0.05, 0.05]: std 0.05 / sqrt(3)
    const std::size_t n = 2000;
    const Field f = affine_field(n, L, {0, 0}, noise, 11);
    const VelocityFit fit = fit_velocity_gradient(f.x, f.v);
    // Standard error of a slope: sigma / (sqrt(n) std(x)), std(x) = 1/sqrt(12) for a unit
    // interval: 0.0289 / (44.7 x 0.289) = 2.2e-3. Five standard errors: a fixed seed
    // fails only if the fit is wrong.
    const double se = (noise / std::sqrt(3.0)) / (std::sqrt(double(n)) / std::sqrt(12.0));
    EXPECT_NEAR(fit.gradient.xx, L.xx, 5 * se);
    EXPECT_NEAR(fit.gradient.xy, L.xy, 5 * se);
    EXPECT_NEAR(fit.gradient.yx, L.yx, 5 * se);
    EXPECT_NEAR(fit.gradient.yy, L.yy, 5 * se);
    // The residual is the noise: rms of two uniform components, sqrt(2/3) x 0.05, to a few per cent.
    EXPECT_NEAR(fit.rms_residual / (noise * std::sqrt(2.0 / 3.0)), 1.0, 0.05);
}

TEST(VelocityFit, RejectsPointsOnALine) {
    std::vector<Vec2> x{{0, 0}, {1, 1}, {2, 2}, {3, 3}}, v(4);
    EXPECT_THROW(fit_velocity_gradient(x, v), InputError);
}

TEST(Region, InsetOfAParallelogram) {
    // A sheared square (gamma = 0.25) shrunk by b: its height loses 2b, its
    // horizontal width 2 b sqrt(1 + gamma^2) (the side walls' normal distance is the width x cos phi).
    const double g = 0.25, b = 0.01;
    const ConvexRegion r = convex_region({{0, 0}, {1, 0}, {1 + g, 1}, {g, 1}}, "test");
    const ConvexRegion in = inset(r, b);
    EXPECT_NEAR(r.area(), 1.0, 1e-15);
    EXPECT_NEAR(in.area(), (1 - 2 * b) * (1 - 2 * b * std::sqrt(1 + g * g)), 1e-14);
    EXPECT_TRUE(in.contains({0.5, 0.5}));
    EXPECT_FALSE(in.contains({0.5, 0.005}));
    EXPECT_THROW(convex_region({{0, 0}, {0, 1}, {1, 1}, {1, 0}}, "test"), InputError);   // clockwise
    EXPECT_THROW(inset(r, 0.6), InputError);
}

TEST(Region, StressOverARegionHoldingEveryBodyIsTheSampleStress) {
    // A compressed lattice: a region that holds every centroid sums every body's
    // share, as the whole-sample sum does; over the same area they agree to round-off.
    LatticeDef def;
    def.nx = 12, def.ny = 12, def.overlap = 0.05, def.jitter = 0.05;
    const std::vector<DiskDef> disks = lattice_disks(def);
    const Rect box = outline(disks);
    Material m;
    Scene s = build_scene(SceneSettings{}, {m, m}, disks, box_walls(shrunk(box, 1e-4), 0.002, 1));
    s.step(1);
    const ConvexRegion all = convex_region({{box.xmin, box.ymin}, {box.xmax, box.ymin}, {box.xmax, box.ymax},
                                            {box.xmin, box.ymax}},
                                           "test");
    const StressTensor whole = contact_stress(s, all.area());
    const StressTensor part = contact_stress(s, all);
    EXPECT_GT(mean(whole), 0.0);
    EXPECT_NEAR(part.xx, whole.xx, 1e-12 * std::fabs(mean(whole)));
    EXPECT_NEAR(part.yy, whole.yy, 1e-12 * std::fabs(mean(whole)));
    EXPECT_NEAR(part.xy, whole.xy, 1e-12 * std::fabs(mean(whole)));
    // The bottom half holds about half the bodies, over half the area: the same mean
    // stress to the sample's heterogeneity (a compressed lattice: within 20%).
    const double ym = 0.5 * (box.ymin + box.ymax);
    const ConvexRegion lower =
        convex_region({{box.xmin, box.ymin}, {box.xmax, box.ymin}, {box.xmax, ym}, {box.xmin, ym}}, "test");
    EXPECT_NEAR(mean(contact_stress(s, lower)) / mean(whole), 1.0, 0.2);
}

}  // namespace
}  // namespace grainlab::testing
