#include "io/vtk_writer_thread.hpp"

#include <cstdio>
#include <utility>

namespace grainlab::io {

VtkWriterThread::VtkWriterThread(const std::filesystem::path& directory, std::string base_name,
                                 VtkCompression compression)
    : series_(directory, std::move(base_name), compression), worker_([this] { work(); }) {}

VtkWriterThread::~VtkWriterThread() {
    try {
        finish();
    } catch (const std::exception& e) {
        std::fprintf(stderr, "grainlab: %s\n", e.what());
    }
    {
        std::lock_guard<std::mutex> lock(mutex_);
        quit_ = true;
    }
    changed_.notify_all();
    worker_.join();
}

void VtkWriterThread::wait_idle(std::unique_lock<std::mutex>& lock) {
    changed_.wait(lock, [this] { return !pending_ && !busy_; });
    if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
}

void VtkWriterThread::write(std::int64_t step, double time, DiskFrame disks, WallFrame walls,
                            ContactFrame contacts, std::optional<ClumpFrame> clumps, std::string phase) {
    std::unique_lock<std::mutex> lock(mutex_);
    wait_idle(lock);
    pending_ = Frame{step,           time, std::move(disks), std::move(walls), std::move(contacts), std::move(clumps),
                     std::move(phase)};
    lock.unlock();
    changed_.notify_all();
}

void VtkWriterThread::finish() {
    std::unique_lock<std::mutex> lock(mutex_);
    wait_idle(lock);
}

void VtkWriterThread::work() {
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
        changed_.wait(lock, [this] { return pending_ || quit_; });
        if (!pending_) return;   // quit with nothing left
        Frame frame = std::move(*pending_);
        pending_.reset();
        busy_ = true;
        lock.unlock();
        std::exception_ptr failure;
        try {
            series_.write(frame.step, frame.time, frame.disks, frame.walls, frame.contacts,
                          frame.clumps ? &*frame.clumps : nullptr, frame.phase);
        } catch (...) {
            failure = std::current_exception();
        }
        lock.lock();
        busy_ = false;
        if (failure) error_ = failure;
        changed_.notify_all();
    }
}

}  // namespace grainlab::io
