// Replacing a file so that readers see either the old file or the complete
// new one: the bytes go to <path>.tmp, which is renamed over <path>.
#pragma once

#include <cstddef>
#include <string>

namespace grainlab::io {

// Throws std::runtime_error "<what>: cannot write '<path>': <reason>" (or
// "cannot rename a temporary file onto") and removes <path>.tmp on any
// failure, so a full disk leaves the previous <path> and no temporary file.
void write_atomically(const std::string& path, const void* data, std::size_t size, const std::string& what);

}  // namespace grainlab::io
