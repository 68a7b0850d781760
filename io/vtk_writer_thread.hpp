// A VtkSeries written from a background thread: the caller hands over a
// frame's snapshots (moved, no copy) and goes on stepping while the frame is
// converted, compressed and written (a frame costs hundreds of steps' worth
// of time; bench/output_overhead.sh). One frame is in flight at a time: handing over the
// next waits for the last. A failed write is reported by the next call of
// write() or finish(), with the message that names the file.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "io/frames.hpp"
#include "io/vtk_series.hpp"

namespace grainlab::io {

class VtkWriterThread {
public:
    // Creates the series (and its directory) at once, so a folder that
    // cannot be written fails here.
    VtkWriterThread(const std::filesystem::path& directory, std::string base_name, VtkCompression compression);
    ~VtkWriterThread();   // finishes the frame in flight; a failure then goes to stderr
    VtkWriterThread(const VtkWriterThread&) = delete;
    VtkWriterThread& operator=(const VtkWriterThread&) = delete;

    // `phase` labels the frame (VtkSeries::write); "" for none.
    void write(std::int64_t step, double time, DiskFrame disks, WallFrame walls, ContactFrame contacts,
               std::optional<ClumpFrame> clumps, std::string phase = "");
    // Waits until the frame in flight is on disk; rethrows its failure.
    void finish();

private:
    struct Frame {
        std::int64_t step;
        double time;
        DiskFrame disks;
        WallFrame walls;
        ContactFrame contacts;
        std::optional<ClumpFrame> clumps;
        std::string phase;
    };
    void work();
    void wait_idle(std::unique_lock<std::mutex>& lock);

    VtkSeries series_;
    std::mutex mutex_;
    std::condition_variable changed_;
    std::optional<Frame> pending_;   // handed over, not yet written
    bool busy_ = false;              // the worker is writing a frame
    bool quit_ = false;
    std::exception_ptr error_;
    std::thread worker_;             // last: started once the rest exists
};

}  // namespace grainlab::io
