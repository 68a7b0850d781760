// Checkpoints on disk: a grainlab::Archive (core/archive.hpp, plain data) as
// an HDF5 file. Layout: /state/<name> one byte dataset per blob, attributes
// of /text for the texts, of /user for the protocol's own values, and a root
// attribute format = "grainlab-checkpoint". Written to <path>.tmp and renamed
// over <path>, so a checkpoint on disk is always complete.
#pragma once

#include <string>

#include "core/archive.hpp"

namespace grainlab::io {

// Throws std::runtime_error naming the path on any failure (the previous
// checkpoint at `path`, if any, is then left as it was).
void write_checkpoint(const std::string& path, const Archive& archive);

// Throws std::runtime_error naming the path for a missing, truncated or
// foreign file.
Archive read_checkpoint(const std::string& path);

}  // namespace grainlab::io
