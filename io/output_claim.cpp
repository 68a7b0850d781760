#include "io/output_claim.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <map>
#include <mutex>
#include <stdexcept>

namespace grainlab::io {

namespace fs = std::filesystem;

namespace {

std::mutex g_mutex;
std::map<std::string, std::string>& claims() {
    static std::map<std::string, std::string> c;   // key -> what
    return c;
}

// One spelling per file: absolute, with "." and ".." and symbolic links of the
// existing part resolved.
std::string key_of(const std::string& path) {
    std::error_code ec;
    fs::path p = fs::weakly_canonical(fs::absolute(path), ec);
    if (ec) p = fs::absolute(path).lexically_normal();
    return p.string();
}

[[noreturn]] void fail(const std::string& what, const std::string& path, const std::string& why) {
    throw std::runtime_error(what + " '" + path + "': " + why);
}

std::string read_owner(int fd) {
    char buf[32] = {};
    const ssize_t n = pread(fd, buf, sizeof buf - 1, 0);
    std::string pid = n > 0 ? std::string(buf, std::size_t(n)) : std::string();
    while (!pid.empty() && (pid.back() == '\n' || pid.back() == ' ')) pid.pop_back();
    return pid.empty() ? "(unknown)" : pid;
}

// Opens and locks the lock file; -1 with errno on failure, -2 when another
// process holds it (its id in `owner`).
int lock(const std::string& lock_path, std::string& owner) {
    for (int attempt = 0; attempt < 10; ++attempt) {
        const int fd = ::open(lock_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
        if (fd < 0) return -1;
        if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
            const int e = errno;
            if (e == EWOULDBLOCK) owner = read_owner(fd);
            ::close(fd);
            if (e == EWOULDBLOCK) return -2;
            errno = e;
            return -1;
        }
        // The owner may have removed the file between our open and our lock:
        // then the lock is on a file nobody else will see; take the new one.
        struct stat held {}, named {};
        if (::fstat(fd, &held) == 0 && ::stat(lock_path.c_str(), &named) == 0 && held.st_ino == named.st_ino &&
            held.st_dev == named.st_dev)
            return fd;
        ::close(fd);
    }
    errno = EAGAIN;
    return -1;
}

}  // namespace

OutputClaim::OutputClaim(const std::string& path, const std::string& what) {
    const std::string key = key_of(path);
    {
        std::lock_guard<std::mutex> guard(g_mutex);
        const auto it = claims().find(key);
        if (it != claims().end()) fail(what, path, "is already the " + it->second + " of this run");
    }
    const fs::path parent = fs::path(key).parent_path();
    std::error_code ec;
    fs::create_directories(parent, ec);
    if (ec) fail(what, path, "cannot create the folder '" + parent.string() + "': " + ec.message());
    const std::string lock_path = key + ".lock";
    std::string owner;
    const int fd = lock(lock_path, owner);
    if (fd == -2) fail(what, path, "is already in use by process " + owner + " (lock file " + lock_path + ")");
    if (fd < 0) fail(what, path, "cannot create the lock file '" + lock_path + "': " + std::strerror(errno));
    const std::string pid = std::to_string(::getpid()) + "\n";
    if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, pid.data(), pid.size(), 0) != ssize_t(pid.size())) {
        const int e = errno;
        ::unlink(lock_path.c_str());
        ::close(fd);
        fail(what, path, "cannot write the lock file '" + lock_path + "': " + std::strerror(e));
    }
    std::lock_guard<std::mutex> guard(g_mutex);
    if (!claims().emplace(key, what).second) {   // claimed meanwhile by another thread
        ::unlink(lock_path.c_str());
        ::close(fd);
        fail(what, path, "is already the " + claims()[key] + " of this run");
    }
    key_ = key;
    lock_ = lock_path;
    fd_ = fd;
}

OutputClaim::OutputClaim(OutputClaim&& other) noexcept
    : key_(std::move(other.key_)), lock_(std::move(other.lock_)), fd_(other.fd_) {
    other.fd_ = -1;
}

OutputClaim& OutputClaim::operator=(OutputClaim&& other) noexcept {
    if (this != &other) {
        release();
        key_ = std::move(other.key_);
        lock_ = std::move(other.lock_);
        fd_ = other.fd_;
        other.fd_ = -1;
    }
    return *this;
}

void OutputClaim::release() {
    if (fd_ < 0) return;
    // Removed while still locked, so no other process can lock the name and
    // then lose it to our removal.
    ::unlink(lock_.c_str());
    ::close(fd_);
    fd_ = -1;
    std::lock_guard<std::mutex> guard(g_mutex);
    claims().erase(key_);
}

std::string claimed_by(const std::string& path) {
    const std::string key = key_of(path);
    std::lock_guard<std::mutex> guard(g_mutex);
    const auto it = claims().find(key);
    return it == claims().end() ? std::string() : it->second;
}

}  // namespace grainlab::io
