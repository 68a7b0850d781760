// Simple-shear cell kinematics (SPEC "Simple shear test"), applied by the
// stepper every step after the servos and before the walls advance, so that
// the coupling between the four walls has no lag and no error that grows with
// a callback period.
//
// The cell is a parallelogram: bottom and top walls horizontal at y_b and
// y_t (H = y_t - y_b, mid-height y_m), side walls through fixed points
// (x_L, y_m) and (x_R, y_m) tilted by phi from the vertical, counter-clockwise
// positive (the sign of a positive angular velocity w: the top moves towards
// -x, the bottom towards +x). The shear strain is that of the homogeneous
// deformation that maps the cell,
//     gamma = tan(phi) = -(offset of the top over the bottom along x) / H,
// i.e. gamma = -d u_x / d y, and the cell imposes the paper's law
// gamma = sin(phase) with d(phase)/dt = w (ramped linearly in time from 0
// over `ramp_time`, if set). Each step, from the servo's vertical velocities
// of the top and bottom walls (the heights at the end of the step follow),
// the cell sets
//   - the side walls' pivots to (x_L, y_m'), (x_R, y_m') and their angular
//     velocity to reach phi' = atan(gamma') at the end of the step (close to
//     w for small strain);
//   - the top and bottom walls' horizontal velocity so that their mid-points
//     reach x_0 -+ gamma' H' / 2: opposite directions, compatible with the
//     side walls (the corners stay on the side walls' lines).
// Targets are positions at the end of the step, so round-off does not
// accumulate over a run. The side walls' normal velocity is the cell's: a
// servo on them must be disabled during shear.
#pragma once

#include <cstdint>
#include <vector>

#include "core/tensor2.hpp"
#include "core/wall.hpp"

namespace grainlab {

struct ShearCellDef {
    std::uint32_t bottom = 0, right = 0, top = 0, left = 0;   // wall ids
    double omega = 0.0;       // w [1/s]; gamma = sin(w t) once ramped
    double ramp_time = 0.0;   // [s]: w grows linearly from 0 over this time (0: full w at once)
    // Keep the servo's change of height only, split equally between the top and
    // bottom walls (the mid-height stays put). A common vertical motion of the
    // two would carry the side walls along (their pivots follow the mid-height),
    // and their friction drags the sample further that way, which the per-wall
    // servo answers by moving both walls on: a feedback seen to run away (a
    // 300-grain sample's walls at 0.24 m/s, 50 times the dilation rate, sigma_v
    // 3% off at each wall, after 2% of shear).
    bool hold_mid_height = true;
};

// Plain data (checkpointed as bytes).
struct ShearCell {
    ShearCellDef def;
    std::uint64_t bottom = 0, right = 0, top = 0, left = 0;   // wall indices
    double x_left = 0.0, x_right = 0.0;   // side walls' pivots' x (fixed)
    double x_top = 0.0, x_bottom = 0.0;   // top and bottom walls' mid-point x at gamma = 0
    double phase = 0.0;                   // gamma = sin(phase)
    double elapsed = 0.0;                 // time since the start of shear [s]
    double height0 = 0.0;                 // H at the start [m]
    bool running = true;                  // false: walls held (no horizontal motion, no turn)

    double gamma() const;
    // Current w after the ramp.
    double rate_factor(double t) const;
};

// Checks the walls (top and bottom horizontal, side walls crossing them)
// and records the reference positions; sets the side walls' pivots to the
// sample's mid-height. Throws InputError naming the field.
ShearCell make_shear_cell(const ShearCellDef& def, std::vector<Wall>& walls, std::uint64_t bottom,
                          std::uint64_t right, std::uint64_t top, std::uint64_t left);

// Starts the cell's motion afresh from where it stands: w and its ramp from
// now (elapsed time 0), running. A cell that held a sample at a small lean
// (the protocol's levelling of the consolidated stress) shears on from that
// lean without a second cell on the same walls. Throws InputError naming the
// field.
void restart_shear_cell(ShearCell& cell, double omega, double ramp_time);

// Set the walls' velocities for the coming step of length dt.
void apply_shear_cell(ShearCell& cell, std::vector<Wall>& walls, double dt);

// Geometry of the cell now (from the walls).
struct ShearCellGeometry {
    double height = 0.0, width = 0.0;   // H (between the top and bottom lines), W (between the pivots)
    double gamma = 0.0;                 // tan(phi) measured from the side walls (mean of both): -dx/dy
    Vec2 corners[4];                    // bottom-left, bottom-right, top-right, top-left (line intersections)
    double area() const { return height * width; }
};
ShearCellGeometry shear_cell_geometry(const ShearCell& cell, const std::vector<Wall>& walls);

// Velocity gradient L_ij = d v_i / d x_j of the homogeneous deformation the
// walls impose during the last step (their velocities): L_xy from the top and
// bottom walls' relative horizontal velocity over H, L_yy from their relative
// vertical velocity, L_xx = L_yx = 0 (the side walls' mid-points do not move
// horizontally).
Tensor2 boundary_velocity_gradient(const ShearCell& cell, const std::vector<Wall>& walls);

}  // namespace grainlab
