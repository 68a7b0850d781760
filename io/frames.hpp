// Plain snapshots of a scene, handed from the runner to the writers.
// The writers know nothing of the Scene: the runner fills these
// (runner/frames.hpp), so the VTK writer depends on no simulation type.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace grainlab::io {

// One entry per disk (for clumps: per member disk).
struct DiskFrame {
    std::vector<double> x, y, radius;
    std::vector<double> vx, vy, omega;
    std::vector<double> angle;         // body orientation [rad]
    std::vector<double> ux, uy;        // displacement since the body was created
    std::vector<std::int64_t> id;      // stable body id
    std::vector<std::int64_t> clump;   // clump id, -1 for a plain disk
    std::size_t size() const { return x.size(); }
};

// One entry per clump: its centroid, for glyphs oriented by `angle`.
struct ClumpFrame {
    std::vector<double> x, y, angle, radius;   // radius: the equal-area radius
    std::vector<double> vx, vy, omega;
    std::vector<std::int64_t> id;
    std::size_t size() const { return x.size(); }
};

// One entry per wall segment.
struct WallFrame {
    std::vector<double> x0, y0, x1, y1;
    std::vector<double> fx, fy, moment;  // load on the wall from the bodies
    std::vector<std::int64_t> id;
    std::size_t size() const { return x0.size(); }
};

// One entry per active contact: a line between the two centres (for a wall
// contact, from the disk centre to the contact point on the wall).
struct ContactFrame {
    std::vector<double> x0, y0, x1, y1;
    std::vector<double> fn, fs;          // normal (compressive > 0) and shear force magnitudes
    std::vector<double> nx, ny;          // unit normal
    std::vector<std::int64_t> a, b;      // body ids; b = -1 - wall id for a wall contact
    std::size_t size() const { return x0.size(); }
};

}  // namespace grainlab::io
