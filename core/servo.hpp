// Servo-controlled walls (PFC style). Each step the servo measures the normal
// stress on its walls, sigma = F.n_out / A (unit thickness: force per length),
// and moves each wall along its inward normal with
//   v = G (sigma_target - sigma),   G = alpha A / (K_c dt),
// K_c the sum of the normal stiffnesses of the wall's contacts: the stress
// error then shrinks by (1 - alpha) per step (alpha < 1: no overshoot;
// alpha >= 2 diverges). The speed is capped; a wall without contacts moves in
// at the cap. The wall's tangential velocity is left as it is. Convergence is
// per wall: every wall's stress within the tolerance for `hold` consecutive
// steps (the mean of two walls can sit on target while each is off).
// With `mean`, the servo holds the mean stress of its walls instead: every
// wall moves at one speed, v = alpha (sigma_target - mean sigma) /
// (dt mean_w(K_w / A_w)), which removes alpha of the mean's error per step,
// and convergence is the mean's. For walls whose stresses differ for a
// physical reason (the top and bottom of a simple shear cell, whose
// frictional side walls carry part of the vertical load), separate laws
// would each chase its own wall's stress and, their gains differing with
// the walls' contacts, hold the mean off its target (a simple shear cell's
// walls 4% above and 5% below, the mean 1% low).
#pragma once

#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include "core/wall.hpp"

namespace grainlab {

struct ServoDef {
    std::vector<std::uint32_t> walls;   // wall ids (indices into the wall array are resolved by Scene)
    double target = 0.0;                // stress [Pa = N/m per unit thickness], compression > 0
    double alpha = 0.5;
    double max_speed = 1.0;             // [m/s]
    // Loaded length A: the distance between these two (parallel) walls, or the wall's own length.
    std::optional<std::pair<std::uint32_t, std::uint32_t>> span;
    double tolerance = 5e-3;            // relative stress error for convergence
    std::uint64_t hold = 100;           // steps the error must stay below tolerance
    bool mean = false;                  // hold the walls' mean stress at one common speed
};

// What a script may change on a servo between runs (Scene::change_servo);
// unset fields keep their value.
struct ServoChange {
    std::optional<double> target, alpha, max_speed, tolerance;
    std::optional<std::uint64_t> hold;
    std::optional<bool> enabled, mean;
};

struct Servo {
    ServoDef def;
    std::vector<std::size_t> wall_index;          // into the scene's walls
    std::optional<std::pair<std::size_t, std::size_t>> span_index;
    double stress = 0.0;                           // measured, mean over the walls, last step
    std::vector<double> wall_stress;               // measured per wall, last step
    bool enabled = true;                           // off: measures, leaves the walls' velocities
    std::uint64_t steps_within = 0;                // consecutive steps with every wall within tolerance
    double max_error = 0.0;                        // largest |error()| since the last change
    bool converged() const { return steps_within >= def.hold; }
    double relative(double sigma) const { return def.target != 0 ? (sigma - def.target) / def.target : sigma; }
    double error() const { return relative(stress); }
    // The largest relative error over the walls (what convergence tests).
    double max_wall_error() const;
};

// Check a servo's settings; throws InputError naming the field.
void validate(const ServoDef& def, const char* where);

// Loaded length of wall w for a servo: the span between two walls measured
// along w, or w's length.
double loaded_length(const Servo& s, const std::vector<Wall>& walls, std::size_t w);

// Measure every servo's stress and set its walls' normal velocities.
void apply_servos(std::vector<Servo>& servos, std::vector<Wall>& walls, double dt);

}  // namespace grainlab
