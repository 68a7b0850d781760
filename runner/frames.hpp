// Snapshots of a core Scene in the writers' plain frame types (io/frames.hpp).
#pragma once

#include "core/scene.hpp"
#include "io/frames.hpp"

namespace grainlab::runner {

io::DiskFrame disk_frame(const Scene& scene);
io::WallFrame wall_frame(const Scene& scene);
io::ContactFrame contact_frame(const Scene& scene);
io::ClumpFrame clump_frame(const Scene& scene);

}  // namespace grainlab::runner
