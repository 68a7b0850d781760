// Walls are line segments moved kinematically by the core: a translational
// velocity and an angular velocity about a pivot that travels with them.
#pragma once

#include <cstdint>
#include <vector>

#include "core/vec2.hpp"

namespace grainlab {

struct Wall {
    Vec2 a, b;                 // end points [m]
    Vec2 velocity;             // [m/s]
    double omega = 0.0;        // [rad/s], about `pivot`
    Vec2 pivot;                // moves with `velocity`
    std::uint32_t mat = 0;
    std::uint32_t id = 0;
    // Load from the bodies during the last step: force, and moment about the pivot.
    Vec2 force;
    double moment = 0.0;
    // Contacts on the wall during the last step and the sum of their normal
    // stiffnesses: what a servo's gain needs.
    std::uint32_t contacts = 0;
    double contact_stiffness = 0.0;
    // End points at the last pair-list build, to know when to rebuild.
    Vec2 a_ref, b_ref;
    // The last step's translation and turn, for the trapezoid rule of the wall's work.
    Vec2 last_shift;
    double last_turn = 0.0;
    // Velocity and angular velocity of the last move, the one that brought the
    // wall where it is. The contacts use these: the geometry and the disks'
    // velocities are at the last (half) step, while `velocity` may already be
    // the one set for the coming step (a wall stopped between steps).
    Vec2 moved_velocity;
    double moved_omega = 0.0;

    bool moving() const { return velocity.x != 0.0 || velocity.y != 0.0 || omega != 0.0; }
    // Velocity of the wall's material point at p for the coming move.
    Vec2 velocity_at(Vec2 p) const { return velocity + omega * perp(p - pivot); }
    // Velocity of the wall's material point at p during its last move.
    Vec2 moved_velocity_at(Vec2 p) const { return moved_velocity + moved_omega * perp(p - pivot); }
    // Advance by dt: translate, then turn about the (moved) pivot.
    void advance(double dt);
    double length() const { return norm(b - a); }
    // Unit normal on the wall's left side (inside, for a counter-clockwise box).
    Vec2 inward_normal() const { return (1.0 / length()) * perp(b - a); }
};

// Closest point of segment [a, b] to p.
inline Vec2 closest_on_segment(Vec2 a, Vec2 b, Vec2 p) {
    const Vec2 ab = b - a;
    const double len2 = dot(ab, ab);
    double s = len2 > 0.0 ? dot(p - a, ab) / len2 : 0.0;
    s = s < 0.0 ? 0.0 : (s > 1.0 ? 1.0 : s);
    return a + s * ab;
}

// Walls joined at a shared end point P (a polyline, an L corner) are one
// surface there. A disk whose closest point on walls[w] is that end point and
// which also touches a joined wall v is touched by v at least as deeply (P
// lies on v), so v carries the contact alone:
//   - v's closest point is elsewhere (its interior): w's end-point contact is
//     a ghost of v's (a disk sliding across the joint of a flat floor felt
//     up to twice its weight);
//   - v's closest point is P too: one contact counted twice, the stiffness
//     doubled (a disk rested at half the overlap, each wall carrying half the
//     weight); the wall with the lower index keeps it.
// Points within 1e-9 r count as the same (round-off of the end points and of
// the projection). (Found by tests/core/test_hard_cases.cpp, case 5.)
bool joined_wall_carries(const std::vector<Wall>& walls, std::size_t w, Vec2 end, Vec2 p, double r);

// True when the disk (centre p, radius r), whose closest point on walls[w] is
// q, must skip that contact: q is an end point that a joined wall carries.
inline bool duplicate_at_joint(const std::vector<Wall>& walls, std::size_t w, Vec2 q, Vec2 p, double r) {
    const Wall& x = walls[w];
    const double tol2 = 1e-18 * r * r;
    if (dot(q - x.a, q - x.a) <= tol2) return joined_wall_carries(walls, w, x.a, p, r);
    if (dot(q - x.b, q - x.b) <= tol2) return joined_wall_carries(walls, w, x.b, p, r);
    return false;
}

}  // namespace grainlab
