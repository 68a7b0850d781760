// A time series of VTK XML PolyData files plus the ParaView collection
// (.pvd) that indexes them, so one "File > Open" shows the whole run.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "io/frames.hpp"

namespace grainlab::io {

// Frame k of a series with base name B in directory D produces
//   D/B_particles_<k>.vtp  disks: a vertex per centre, point data
//                          radius, velocity, angular_velocity, angle,
//                          orientation (cos, sin, 0 of angle), displacement,
//                          id, clump_id
//   D/B_walls_<k>.vtp      a line per wall, cell data force, moment, id
//   D/B_contacts_<k>.vtp   a line per contact, cell data normal_force,
//                          shear_force, normal, body_a, body_b, and
//                          normal_force, shear_force also as point data
//                          (the same value on both ends of the line)
// with <k> zero padded to 6 digits, and rewrites D/B.pvd to list every
// frame so far (part 0/1/2 = particles/walls/contacts, timestep = time;
// each part carries its name, so ParaView's blocks are named particles,
// walls, contacts and clumps).
// Every file is written to "<name>.tmp" and renamed over <name>, so a run
// killed mid-write never leaves a truncated file behind.
// How the arrays are stored: LZ4 by default (ParaView reads it; much cheaper
// than zlib for somewhat larger files: bench/output_overhead.sh), zlib for
// the smallest files, none for the fastest.
enum class VtkCompression { none, lz4, zlib };

class VtkSeries {
public:
    // Creates the directory if needed and writes an empty collection, so a
    // directory that cannot be written fails here rather than at frame 0.
    // Throws std::invalid_argument for an empty base name or one holding a
    // path separator, std::runtime_error (naming the path and the OS
    // reason) when the directory cannot be created or written.
    VtkSeries(const std::filesystem::path& directory, std::string base_name,
              VtkCompression compression = VtkCompression::lz4);

    // Writes the next frame. Throws std::invalid_argument if the arrays of
    // a frame differ in length, std::runtime_error naming the file if any
    // write fails; the frame then does not count and the next write reuses
    // its index.
    // `clumps` (optional) adds D/B_clumps_<k>.vtp, part 3: a vertex per clump
    // centroid with point data angle, orientation, radius, velocity, angular_velocity, id.
    // `phase` (optional) names the part of the run the frame belongs to
    // (e.g. "consolidation", "shear"): field data `phase` (a string) in every
    // part of the frame, beside `TimeValue` and `step`.
    void write(std::int64_t step, double time, const DiskFrame& disks,
               const WallFrame& walls, const ContactFrame& contacts,
               const ClumpFrame* clumps = nullptr, const std::string& phase = "");

    std::size_t frames() const { return times_.size(); }
    std::filesystem::path collection_path() const;

private:
    std::string frame_file(const char* part, std::size_t index) const;
    void write_collection() const;

    std::filesystem::path directory_;
    std::string base_;
    std::vector<double> times_;  // one per frame written
    std::vector<bool> has_clumps_;  // per frame: was part 3 written
    VtkCompression compression_;
};

}  // namespace grainlab::io
