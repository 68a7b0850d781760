// The simple-shear cell's kinematics (core/shear_cell.hpp) against the
// analytic path, and the wall contact's shear force on translating and
// rotating walls against closed forms.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "core/shear_cell.hpp"
#include "scenes.hpp"

namespace grainlab::testing {
namespace {

// A W x H cell [0, W] x [0, H], walls counter-clockwise (inside on their
// left, as scene:box makes them), each extended by `ext` past the corners.
struct Cell {
    Scene scene;
    std::uint32_t bottom, right, top, left;
};

Cell make_cell(const SceneSettings& set, double w, double h, double ext) {
    Cell c{Scene(set), 0, 0, 0, 0};
    Material m;
    c.scene.add_material(m);
    auto wall = [&c](Vec2 a, Vec2 b) {
        WallDef d;
        d.a = a, d.b = b;
        return c.scene.add_wall(d);
    };
    c.bottom = wall({-ext, 0}, {w + ext, 0});
    c.right = wall({w, -ext}, {w, h + ext});
    c.top = wall({w + ext, h}, {-ext, h});
    c.left = wall({0, h + ext}, {0, -ext});
    return c;
}

// Distance from p to the segment of wall w.
double gap(const Wall& w, Vec2 p) { return norm(closest_on_segment(w.a, w.b, p) - p); }

// How far the segment of wall w reaches past p at either end (the smaller).
double reach(const Wall& w, Vec2 p) { return std::min(norm(w.a - p), norm(w.b - p)); }

// With no particles and the top and bottom walls moving vertically at
// prescribed (different) speeds, as a servo would move them, the corners
// follow the analytic parallelogram of gamma = sin(phase), phase = w t after
// a linear ramp of w, to gamma = 30%, and each corner stays on both walls.
TEST(ShearCell, CornersFollowTheAnalyticPathAndTheCellStaysClosed) {
    SceneSettings set;
    set.dt = 1e-5;
    const double W = 0.12, H = 0.12, ext = 0.25 * W;
    Cell c = make_cell(set, W, H, ext);
    const double vt = -2e-3, vb = 0.5e-3;   // top down, bottom up [m/s]: the mid-height moves
    c.scene.set_wall_motion(c.top, wall_velocity({0, vt}));
    c.scene.set_wall_motion(c.bottom, wall_velocity({0, vb}));
    const double w = 1.0, t_ramp = 0.02;   // [1/s], [s]
    ShearCellDef def;
    def.bottom = c.bottom, def.right = c.right, def.top = c.top, def.left = c.left;
    def.omega = w, def.ramp_time = t_ramp;
    def.hold_mid_height = false;   // the pivots follow a moving mid-height
    const std::uint32_t k = c.scene.add_shear_cell(def);
    // The analytic phase: w t^2 / (2 t_r) during the ramp, w (t - t_r / 2) after.
    auto phase = [&](double t) { return t < t_ramp ? 0.5 * w * t * t / t_ramp : w * (t - 0.5 * t_ramp); };
    const double r_min = 0.75e-3;   // the paper's smallest grain radius
    double worst_corner = 0.0, worst_gap = 0.0, least_reach = INFINITY, worst_vel = 0.0;
    std::uint64_t n = 0;
    while (c.scene.shear_cell(k).gamma() < 0.30) {
        c.scene.step(100);
        n += 100;
        const double t = double(n) * set.dt;
        const double g = std::sin(phase(t));
        const double yb = vb * t, yt = H + vt * t, ym = 0.5 * (yb + yt);
        // Counter-clockwise tilt: the top moves to -x, x = x_side - gamma (y - y_m).
        const Vec2 expected[4] = {{-g * (yb - ym), yb}, {W - g * (yb - ym), yb}, {W - g * (yt - ym), yt},
                                  {-g * (yt - ym), yt}};
        const ShearCellGeometry geo = shear_cell_geometry(c.scene.shear_cell(k), c.scene.walls());
        const std::size_t sides[4][2] = {{c.bottom, c.left}, {c.bottom, c.right}, {c.top, c.right},
                                         {c.top, c.left}};
        for (int q = 0; q < 4; ++q) {
            worst_corner = std::max(worst_corner, norm(geo.corners[q] - expected[q]));
            for (std::size_t s : sides[q]) {
                const Wall& wall = c.scene.walls()[c.scene.wall_index(std::uint32_t(s))];
                worst_gap = std::max(worst_gap, gap(wall, expected[q]));
                least_reach = std::min(least_reach, reach(wall, expected[q]));
            }
            // Compatibility: at a top or bottom corner the side wall's material point
            // moves with the horizontal wall along the side wall's normal (no opening).
            const Wall& hw = c.scene.walls()[c.scene.wall_index(std::uint32_t(sides[q][0]))];
            const Wall& sw = c.scene.walls()[c.scene.wall_index(std::uint32_t(sides[q][1]))];
            worst_vel = std::max(worst_vel, std::fabs(dot(sw.velocity_at(geo.corners[q]) - hw.velocity,
                                                          sw.inward_normal())));
        }
        EXPECT_NEAR(geo.gamma, g, 1e-9) << "t = " << t;
        EXPECT_NEAR(geo.width, W, 1e-12);
    }
    std::printf("to gamma = 30%% in %llu steps: corner error %.3g m, gap %.3g m, reach past corners >= %.3g m, "
                "normal velocity mismatch %.3g m/s\n",
                static_cast<unsigned long long>(n), worst_corner, worst_gap, least_reach, worst_vel);
    // Positions are targets at the end of each step (round-off does not accumulate):
    // the corners agree with the analytic path to round-off of the coordinates, ~1e-16 x 0.1 m per step.
    EXPECT_LT(worst_corner, 1e-10);
    // "No gap": every analytic corner lies on both its walls' segments to within 1e-6 of the smallest radius.
    EXPECT_LT(worst_gap, 1e-6 * r_min);
    // The walls reach past each corner by most of their extension still (a grain in a
    // corner cannot find an end point).
    EXPECT_GT(least_reach, 0.5 * ext);
    // The side wall's rotation matches the corner's motion to first order in the step:
    // |mismatch| ~ w^2 dt H at most (the turn is a chord of the step's rotation).
    EXPECT_LT(worst_vel, w * w * set.dt * H + 1e-12);
}

// A cell that leant to a small strain, held, and restarted with another w
// and a ramp (the protocol's levelling, then the shear) goes on from its lean:
// gamma = sin(phase_0 + w t^2 / (2 t_r)) through the ramp, the measured lean
// equal to it, and its elapsed time counted from the restart.
TEST(ShearCell, RestartGoesOnFromTheHeldLean) {
    SceneSettings set;
    set.dt = 1e-5;
    Cell c = make_cell(set, 0.12, 0.12, 0.03);
    ShearCellDef def;
    def.bottom = c.bottom, def.right = c.right, def.top = c.top, def.left = c.left;
    def.omega = -0.05;   // lean backwards first, as a levelling may
    const std::uint32_t k = c.scene.add_shear_cell(def);
    c.scene.step(400);
    const double phase0 = -0.05 * 400 * set.dt;
    EXPECT_NEAR(c.scene.shear_cell(k).phase, phase0, 1e-15);
    c.scene.hold_shear_cell(k, true);   // held: the lean stays
    c.scene.step(100);
    EXPECT_NEAR(c.scene.shear_cell(k).phase, phase0, 1e-15);
    const double w = 2.0, t_ramp = 0.01;
    c.scene.restart_shear_cell(k, w, t_ramp);
    EXPECT_EQ(c.scene.shear_cell(k).elapsed, 0.0);
    c.scene.step(500);   // half the ramp
    const double t = 500 * set.dt, g = std::sin(phase0 + 0.5 * w * t * t / t_ramp);
    EXPECT_NEAR(c.scene.shear_cell(k).gamma(), g, 1e-12);
    EXPECT_NEAR(shear_cell_geometry(c.scene.shear_cell(k), c.scene.walls()).gamma, g, 1e-9);
    // A second cell on the same walls would fight this one for their velocities.
    EXPECT_THROW(c.scene.add_shear_cell(def), InputError);
    EXPECT_THROW(c.scene.restart_shear_cell(k, NAN, 0.0), InputError);
    EXPECT_THROW(c.scene.restart_shear_cell(k, 1.0, -1.0), InputError);
}

// The boundary velocity gradient: L_xy = (v_top - v_bottom)_x / H, L_yy the
// same for y, against the analytic rates of the parallelogram (w > 0: the
// top moves to -x, L_xy < 0).
TEST(ShearCell, BoundaryVelocityGradientIsTheCellsRate) {
    SceneSettings set;
    set.dt = 1e-5;
    const double W = 0.1, H = 0.1;
    Cell c = make_cell(set, W, H, 0.03);
    const double vt = -1e-3;
    c.scene.set_wall_motion(c.top, wall_velocity({0, vt}));
    ShearCellDef def;
    def.bottom = c.bottom, def.right = c.right, def.top = c.top, def.left = c.left;
    def.omega = 2.0;
    c.scene.add_shear_cell(def);   // hold_mid_height: the top's -1 mm/s becomes -0.5 and +0.5 at the bottom
    c.scene.step(5000);
    const double t = 5000 * set.dt, h = H + vt * t;
    const Tensor2 L = boundary_velocity_gradient(c.scene.shear_cell(0), c.scene.walls());
    // The last step: the top's offset -g h along x changes by -(g' h + g h') with g = sin(w t).
    const double g = std::sin(2.0 * t), gdot = 2.0 * std::cos(2.0 * t);
    const double expected_xy = -(gdot * h + g * vt) / h;
    // The step's finite difference against the derivative at its end: O(dt) relative.
    EXPECT_NEAR(L.xy, expected_xy, 1e-4 * std::fabs(expected_xy));
    EXPECT_NEAR(L.yy, vt / h, 1e-12);
    EXPECT_EQ(L.xx, 0.0);
    EXPECT_EQ(L.yx, 0.0);
    const Wall& bottom = c.scene.walls()[c.scene.wall_index(c.bottom)];
    EXPECT_DOUBLE_EQ(bottom.velocity.y, -0.5 * vt);
    // The mid-height stays: the side walls' pivots do not move vertically.
    // (to round-off of 5000 steps of 1e-19 m increments of the positions)
    EXPECT_NEAR(c.scene.walls()[c.scene.wall_index(c.left)].pivot.y, 0.5 * H, 1e-13);
}

// A disk pressed onto a wall by a constant force F (rotation and x held)
// while the wall slides under it: the elastic stage follows F_s = k_s u (u
// the wall's displacement, k_s the series tangential stiffness), then the
// contact slides at F_s = mu F; the wall carries the opposite forces.
TEST(ShearCell, WallFrictionOnATranslatingWall) {
    SceneSettings set;
    set.local_damping = 0.7;
    set.dt = 2e-7;
    Scene s(set);
    Material m;
    m["kn"] = 5e8, m["ks"] = 2.5e8, m["friction"] = 0.5, m.density = 2650;
    s.add_material(m);
    const double r = 1e-3, F = 1e3;
    DiskDef d;
    d.x = 0, d.y = r - F / series_k(m["kn"], m["kn"]), d.radius = r, d.fixity = kFixX | kFixRotation;
    const std::uint32_t id = s.add_disk(d);
    s.set_applied_load(id, {0, -F}, 0);
    WallDef wd;
    wd.a = {-0.1, 0}, wd.b = {0.1, 0};
    const std::uint32_t wall = s.add_wall(wd);
    s.step(20000);   // settle the normal force (damped)
    const double ks = series_k(m["ks"], m["ks"]);
    const double v = 1e-3;   // [m/s]
    s.set_wall_motion(wall, wall_velocity({v, 0}));
    const std::uint64_t n = 5000;   // u = 1 um; slip at mu F / ks = 4 um
    s.step(n);
    const double u = double(n) * set.dt * v;
    const Wall& w = s.walls()[s.wall_index(wall)];
    // The shear force on the disk drags it along +x; the wall feels -x.
    report("elastic shear / (k_s u)", -w.force.x / (ks * u), 1.0, 1e-3);
    // The elastic stage is exact to the normal force's residual oscillation (< 0.1%).
    EXPECT_NEAR(-w.force.x / (ks * u), 1.0, 1e-3);
    EXPECT_NEAR(-w.force.y / F, 1.0, 1e-3);
    s.step(50000);   // u = 11 um: sliding
    report("sliding shear / (mu F)", -s.walls()[0].force.x / (m["friction"] * F), 1.0, 1e-3);
    EXPECT_NEAR(-s.walls()[0].force.x / (m["friction"] * F), 1.0, 1e-3);
}

// A side wall of the cell: turning about its pivot while the pivot slides
// along it at v (following the sample's mid-height). The material point at
// the contact moves along the wall at v (the turn moves points of the line
// only normal to it): F_s = k_s v t in the elastic stage, then mu F; the
// wall's moment about its (moving) pivot is that of the normal force at the
// contact's distance from it, -F_n (y_c - y_pivot) for a wall pushed in +x.
TEST(ShearCell, WallShearOnATurningSlidingWall) {
    SceneSettings set;
    set.local_damping = 0.7;
    set.dt = 2e-7;
    Scene s(set);
    Material m;
    m["kn"] = 5e8, m["ks"] = 2.5e8, m["friction"] = 0.5, m.density = 2650;
    s.add_material(m);
    const double r = 1e-3, F = 1e3;
    DiskDef d;
    d.x = -(r - F / series_k(m["kn"], m["kn"])), d.y = 0, d.radius = r, d.fixity = kFixY | kFixRotation;
    const std::uint32_t id = s.add_disk(d);
    s.set_applied_load(id, {F, 0}, 0);
    WallDef wd;
    wd.a = {0, -0.1}, wd.b = {0, 0.1}, wd.pivot = Vec2{0, -0.02};
    const std::uint32_t wall = s.add_wall(wd);
    s.step(20000);
    const double ks = series_k(m["ks"], m["ks"]), v = 1e-3;
    // Turning by 1e-5 rad over the test: the contact's normal tilts by that much.
    const std::uint64_t n = 5000;
    const double omega = 1e-5 / (double(n) * set.dt);
    WallMotion motion;
    motion.velocity = Vec2{0, v};
    motion.omega = omega;
    s.set_wall_motion(wall, motion);
    s.step(n);
    const Wall& w = s.walls()[s.wall_index(wall)];
    const double t = double(n) * set.dt, u = v * t;
    // The disk is dragged along +y by the wall; the wall feels -y.
    report("elastic shear / (k_s v t)", -w.force.y / (ks * u), 1.0, 1e-3);
    EXPECT_NEAR(-w.force.y / (ks * u), 1.0, 1e-3);
    // Moment about the pivot, now at y = -0.02 + u: the normal force F at y = 0
    // (the shear force's arm is the overlap/2, 2e-3 of the normal term here... the
    // shear F_s = ks u = 125 N acts at x ~ -overlap/2 = -4 um from the line).
    const double expected_moment = -F * (0.0 - (-0.02 + u));
    EXPECT_NEAR(w.moment / expected_moment, 1.0, 2e-3);
    s.step(60000);
    report("sliding shear / (mu F)", -s.walls()[0].force.y / (m["friction"] * F), 1.0, 2e-3);
    // Sliding: mu F_n, with F_n = F to the tilt's cosine and the damped residual.
    EXPECT_NEAR(-s.walls()[0].force.y / (m["friction"] * F), 1.0, 2e-3);
}

}  // namespace
}  // namespace grainlab::testing
