#include "core/thread_team.hpp"

#include <chrono>
#include <utility>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define GRAINLAB_PAUSE() _mm_pause()
#else
#define GRAINLAB_PAUSE() std::this_thread::yield()
#endif

namespace grainlab {

namespace {
constexpr auto kSpinFor = std::chrono::microseconds(200);
}

void pause_briefly() { GRAINLAB_PAUSE(); }

void Signal::post() {
    value_.fetch_add(1, std::memory_order_release);
    // An empty critical section orders this post after a waiter's last check
    // of the counter under the lock: no wake-up is lost.
    { std::lock_guard<std::mutex> lock(mutex_); }
    cv_.notify_all();
}

void Signal::wait_for(std::uint64_t target) {
    if (value() >= target) return;
    const auto until = std::chrono::steady_clock::now() + kSpinFor;
    for (unsigned spins = 1;; ++spins) {
        GRAINLAB_PAUSE();
        if (value() >= target) return;
        if (spins % 256 == 0 && std::chrono::steady_clock::now() > until) break;
    }
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait(lock, [&] { return value() >= target; });
}

ThreadTeam& ThreadTeam::operator=(const ThreadTeam& other) {
    if (this != &other) reset(other.threads());
    return *this;
}

void ThreadTeam::reset(unsigned threads) {
    if (threads == this->threads()) return;
    stop();
    if (threads >= 2) {
        quit_ = false;
        const std::uint64_t first = start_.value() + 1;
        worker_ = std::thread([this, first] { work(first); });
    }
}

void ThreadTeam::stop() {
    if (!worker_.joinable()) return;
    quit_ = true;
    start_.post();
    worker_.join();
}

void ThreadTeam::work(std::uint64_t first) {
    for (std::uint64_t round = first;; ++round) {
        start_.wait_for(round);
        if (quit_) return;
        try {
            fn_(job_, 1);
        } catch (...) {
            error_ = std::current_exception();
        }
        done_.post();
    }
}

void ThreadTeam::run_parts(PartFn fn, void* job) {
    if (!worker_.joinable()) {
        fn(job, 0);
        fn(job, 1);
        return;
    }
    fn_ = fn;
    job_ = job;
    const std::uint64_t round = done_.value() + 1;
    start_.post();
    std::exception_ptr mine;
    try {
        fn(job, 0);
    } catch (...) {
        mine = std::current_exception();
    }
    done_.wait_for(round);
    if (mine) std::rethrow_exception(mine);
    if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
}

}  // namespace grainlab
