// Who writes an output file. Within one process two outputs may not write the
// same file (a history and an autosave replacing each other, two VTK series
// overwriting each other's frames): the second claim is refused. Across
// processes an advisory lock (flock) on <path>.lock, which holds the owner's
// process id, refuses a second run writing into the same outputs. The lock
// file is removed on release; one left by a killed process holds no lock and
// is taken over.
#pragma once

#include <string>

namespace grainlab::io {

class OutputClaim {
public:
    OutputClaim() = default;
    // Claims `path` for `what` (e.g. "history"), creating its folder. Throws
    // std::runtime_error naming the path: "... is already the <what> of this
    // run", "... is already in use by process N", or why the lock file cannot
    // be made (e.g. the folder is not writable).
    OutputClaim(const std::string& path, const std::string& what);
    ~OutputClaim() { release(); }
    OutputClaim(OutputClaim&& other) noexcept;
    OutputClaim& operator=(OutputClaim&& other) noexcept;
    OutputClaim(const OutputClaim&) = delete;
    OutputClaim& operator=(const OutputClaim&) = delete;
    void release();
    bool held() const { return fd_ >= 0; }

private:
    std::string key_;    // the path as claimed in this process (absolute, normalised)
    std::string lock_;   // the lock file
    int fd_ = -1;
};

// What in this process claims `path` ("" for nothing).
std::string claimed_by(const std::string& path);

}  // namespace grainlab::io
