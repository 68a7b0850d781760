// SHA-256 (FIPS 180-4) of a file or a string, as 64 lowercase hex digits:
// the fingerprint of the script that made an output file.
#pragma once

#include <string>

namespace grainlab::io {

std::string sha256_hex(const std::string& bytes);
// Throws std::runtime_error naming the file when it cannot be read.
std::string sha256_file_hex(const std::string& path);

}  // namespace grainlab::io
