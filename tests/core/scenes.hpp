// Scene builders and independent reference computations shared by the core
// tests. Nothing here calls the engine's contact law: the references are
// written from the physics (SPEC.md) so that the tests compare two codes.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "core/scene.hpp"

namespace grainlab::testing {

constexpr double kPi = 3.14159265358979323846;

// Unit-thickness disk: mass rho pi r^2 and inertia m r^2 / 2 (SPEC.md).
inline double disk_mass(double density, double r) { return density * kPi * r * r; }
inline double disk_inertia(double density, double r) { return 0.5 * disk_mass(density, r) * r * r; }
// Two springs in series (per-body stiffnesses, PFC's linear model).
inline double series_k(double a, double b) { return a * b / (a + b); }

// A triangular lattice of disks, nx per row and ny rows, centre spacing
// `spacing`. Radii are spacing/2 * (1 + overlap * u), u uniform in [0, 1), so
// neighbours overlap by at most `overlap` x spacing; centres are displaced by
// up to `jitter` x spacing; velocity components are uniform in [-speed,
// speed] plus `drift`, angular velocities uniform in [-spin, spin].
struct LatticeDef {
    std::size_t nx = 16, ny = 16;
    double spacing = 2e-3;
    double overlap = 0.0;
    double jitter = 0.0;
    double speed = 0.0;
    double spin = 0.0;
    Vec2 drift{0.0, 0.0};
    Vec2 origin{0.0, 0.0};
    std::uint64_t seed = 7;
    std::uint32_t material = 0;
};
std::vector<DiskDef> lattice_disks(const LatticeDef& def);

struct Rect {
    double xmin, ymin, xmax, ymax;
};
// Bounding box of the disks' outlines.
Rect outline(const std::vector<DiskDef>& disks);
// Four walls on the sides of `box`, each extended by `ext` past the corners:
// left, right, bottom, top, in that order.
std::vector<WallDef> box_walls(const Rect& box, double ext, std::uint32_t material);
// `box` moved inwards on every side by `d`.
Rect shrunk(const Rect& box, double d);

// A scene from definitions (materials first, so their indices match).
Scene build_scene(const SceneSettings& settings, const std::vector<Material>& materials,
                  const std::vector<DiskDef>& disks, const std::vector<WallDef>& walls);

// The state of the disk with stable id `id` (rows are permuted by the engine).
inline const DiskKin& body(const Scene& s, std::uint32_t id) { return s.disks().kin[s.disk_row(id)]; }
// The disk in `row` moved by `shift` (through the scene's intent method).
inline void shift_row(Scene& s, std::size_t row, Vec2 shift) {
    const DiskKin& k = s.disks().kin[row];
    s.set_position(s.disks().id[row], {k.x + shift.x, k.y + shift.y});
}
inline WallMotion wall_velocity(Vec2 v) {
    WallMotion m;
    m.velocity = v;
    return m;
}

// A "gas": `count` disks with radii uniform in [0.8, 1] mm placed by
// fill_disks at packing fraction ~0.4 in a square box of four walls (ids 0-3:
// left, right, bottom, top), random velocity components in [-speed, speed].
// Material 0 is the disks', 1 the walls'.
Scene gas_box(const SceneSettings& settings, const Material& disk, const Material& wall, std::size_t count,
              double speed, std::uint64_t seed);

// Rigid rotation by `angle` about `centre`, velocities included.
Vec2 rotated(Vec2 p, Vec2 centre, double angle);
DiskDef rotated(const DiskDef& d, Vec2 centre, double angle);
WallDef rotated(const WallDef& w, Vec2 centre, double angle);

// A contact found by an all-pairs search over the current state: disk ids,
// b = -1 - wall id for a wall, overlap, unit normal from a to b, and the
// contact stiffness from the materials' kn in series.
struct RefContact {
    std::uint32_t a;
    std::int64_t b;
    double overlap;
    Vec2 normal;
    double kn;
};
std::vector<RefContact> brute_force_contacts(const Scene& scene);

// (smaller id, larger id) for a disk pair, (disk id, -1 - wall id) for a wall:
// the engine reports pairs in its internal row order.
using ContactKey = std::pair<std::uint32_t, std::int64_t>;
inline ContactKey key_of(const ContactInfo& c) {
    if (c.body_b >= 0 && std::uint32_t(c.body_b) < c.body_a) return {std::uint32_t(c.body_b), c.body_a};
    return {c.body_a, c.body_b};
}

// Net elastic normal force on every disk row from the reference contacts.
// `magnitude` receives, per row, the sum of the contact force magnitudes (the
// scale of the round-off of that sum).
std::vector<Vec2> reference_normal_loads(const Scene& scene, const std::vector<RefContact>& contacts,
                                         std::vector<double>* magnitude = nullptr);

// Net force on every disk row of `scene` as the engine applies it in one step:
// a copy of the scene with all velocities zeroed takes one step, and
// F = m v / dt, matched back by id (meaningful without gravity and local damping).
// `wall_forces` receives the force of the bodies on each wall in that step.
std::vector<Vec2> engine_loads(const Scene& scene, std::vector<Vec2>* wall_forces = nullptr);

// A head-on collision of two free disks (materials m1, m2 as materials 0 and
// 1; radii r1, r2) approaching along an oblique line (both coordinates take
// part) at relative speed v0 from a gap `gap`, stepped with `set` until the
// overlap returns to zero, then 10 steps more. The duration interpolates the
// entry and exit linearly (positions move linearly while no force acts);
// the restitution is -(relative normal velocity after) / v0.
struct BinaryCollision {
    double duration = 0.0, restitution = 0.0;
    double imbalance = 0.0, viscous = 0.0;   // the energy ledger after it
};
BinaryCollision binary_collision(const Material& m1, const Material& m2, double r1, double r2, double v0, double gap,
                                 const SceneSettings& set);

// Prints "[measured] what: value vs reference (tolerance)" so the log of a
// run carries the numbers the assertions compared.
// A disk of `material` and radius r between two parallel walls x = -(r - overlap)
// and x = r - overlap, pressed by `overlap` on each, its centre 1e-12 m off the
// equilibrium: the stability limit's test case (one mode, no coupling).
Scene disk_between_walls(const Material& material, double r, double overlap, const SceneSettings& set);
// Largest |x| of that disk over `steps` steps, in units of the initial 1e-12 m offset.
double largest_excursion(Scene s, int steps);

void report(const char* what, double measured, double reference, double tolerance);

// Plain sums over the current state (velocities as stored).
Vec2 linear_momentum(const Scene& scene);
double angular_momentum(const Scene& scene, Vec2 about);

}  // namespace grainlab::testing
