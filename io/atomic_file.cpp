#include "io/atomic_file.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace grainlab::io {

namespace {

[[noreturn]] void fail(const std::string& what, const std::string& action, const std::string& path,
                       const std::string& why) {
    throw std::runtime_error(what + ": " + action + " '" + path + "': " + why);
}

}  // namespace

void write_atomically(const std::string& path, const void* data, std::size_t size, const std::string& what) {
    const std::string tmp = path + ".tmp";
    std::FILE* file = std::fopen(tmp.c_str(), "wb");
    if (!file) fail(what, "cannot write", path, std::strerror(errno));
    const bool written = std::fwrite(data, 1, size, file) == size;
    const int write_errno = errno;
    // fclose flushes the stdio buffer, so a full disk may only show up here.
    const bool closed = std::fclose(file) == 0;
    const int close_errno = errno;
    std::error_code ignored;
    if (!written || !closed) {
        std::filesystem::remove(tmp, ignored);
        fail(what, "cannot write", path, std::strerror(written ? close_errno : write_errno));
    }
    // rename() within one directory is atomic on POSIX.
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec) {
        std::filesystem::remove(tmp, ignored);
        fail(what, "cannot rename a temporary file onto", path, ec.message());
    }
}

}  // namespace grainlab::io
