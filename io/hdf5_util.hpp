// HDF5 plumbing shared by the io writers (internal: not a public header).
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include <hdf5.h>

namespace grainlab::io::hdf5 {

// Owns one HDF5 identifier and closes it with the matching H5?close.
class Id {
public:
    using Closer = herr_t (*)(hid_t);
    Id() = default;
    Id(hid_t id, Closer closer) : id_(id), closer_(closer) {}
    Id(Id&& other) noexcept : id_(other.id_), closer_(other.closer_) {
        other.id_ = H5I_INVALID_HID;
    }
    Id& operator=(Id&& other) noexcept {
        if (this != &other) {
            reset();
            id_ = other.id_;
            closer_ = other.closer_;
            other.id_ = H5I_INVALID_HID;
        }
        return *this;
    }
    Id(const Id&) = delete;
    Id& operator=(const Id&) = delete;
    ~Id() { reset(); }

    hid_t get() const { return id_; }
    // Closing a file flushes it, so its status matters to close().
    herr_t reset() {
        herr_t status = 0;
        if (id_ >= 0) status = closer_(id_);
        id_ = H5I_INVALID_HID;
        return status;
    }

private:
    hid_t id_ = H5I_INVALID_HID;
    Closer closer_ = nullptr;
};

// HDF5 prints its error stack to stderr by default; we turn the stack into
// the exception text instead. Restores the previous handler on exit so that
// other HDF5 users in the process keep their setting.
class QuietErrors {
public:
    QuietErrors() {
        H5Eget_auto2(H5E_DEFAULT, &handler_, &data_);
        H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    }
    ~QuietErrors() { H5Eset_auto2(H5E_DEFAULT, handler_, data_); }
    QuietErrors(const QuietErrors&) = delete;
    QuietErrors& operator=(const QuietErrors&) = delete;

private:
    H5E_auto2_t handler_ = nullptr;
    void* data_ = nullptr;
};

inline herr_t collect_description(unsigned, const H5E_error2_t* error, void* client) {
    auto& descriptions = *static_cast<std::vector<std::string>*>(client);
    if (error->desc && *error->desc) descriptions.push_back(error->desc);
    return 0;
}

// The OS's reason inside a description of HDF5's file driver ("... errno = 28,
// error message = 'No space left on device', ..."), or the description itself.
inline std::string os_reason(const std::string& description) {
    const std::string key = "error message = '";
    const std::size_t at = description.find(key);
    if (at == std::string::npos) return description;
    const std::size_t end = description.find('\'', at + key.size());
    return description.substr(at + key.size(), end == std::string::npos ? std::string::npos : end - at - key.size());
}

// The outermost description of the current error stack (what the API call
// failed to do) and the innermost (why: often the OS reason), then clears
// the stack. The levels between repeat the same story.
inline std::string error_stack() {
    std::vector<std::string> descriptions;
    H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, collect_description, &descriptions);
    H5Eclear2(H5E_DEFAULT);
    if (descriptions.empty()) return "unknown HDF5 error";
    std::string text = descriptions.front();
    if (descriptions.size() > 1) text += ": " + os_reason(descriptions.back());
    for (char& c : text)
        if (c == '\n') c = ' ';
    return text;
}

inline std::runtime_error hdf5_error(const std::string& path, const std::string& action) {
    return std::runtime_error("HDF5 file '" + path + "': cannot " + action + ": " + error_stack());
}

// HDF5 closes its open files at exit (an atexit handler registered when the
// library starts). A file whose flush failed (a full disk) cannot be closed:
// that handler then looped on it, printed "HDF5: infinite loop closing
// library" and a line of "FL,FL,...", or crashed in H5F__close_cb. Every
// file grainlab writes is closed explicitly (the scenes' finalizers), so the
// handler is not registered; this must run before the library's first call.
inline const bool kNoLibraryShutdownAtExit = (H5dont_atexit(), true);

// HDF5 calls return a negative value on failure.
template <typename Result>
Result check(Result result, const std::string& path, const std::string& action) {
    if (result < 0) throw hdf5_error(path, action);
    return result;
}

}  // namespace grainlab::io::hdf5
