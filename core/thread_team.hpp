// The step's stages come in two fixed parts (core/contacts.hpp, PairOrder;
// the integrator's halves), whatever the number of threads: one thread runs
// part 0 then part 1, two threads run them at once. Every sum is formed in the
// same order either way, so results are bit-identical for 1 and 2 threads.
//
// Between stages the worker spins (a stage is shorter than a sleeping
// thread's wake-up), and sleeps once it has waited 200 us (between calls of
// Scene::step, during a long pair-list rebuild).
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <mutex>
#include <thread>

namespace grainlab {

constexpr unsigned kParts = 2;

// A spin-wait pause (the CPU's hint that this is a spin loop).
void pause_briefly();

// A counter one thread advances and another waits on: spin, then block.
class Signal {
public:
    void post();
    void wait_for(std::uint64_t value);   // returns once the counter reaches `value`
    std::uint64_t value() const { return value_.load(std::memory_order_acquire); }

private:
    std::atomic<std::uint64_t> value_{0};
    std::mutex mutex_;
    std::condition_variable cv_;
};

class ThreadTeam {
public:
    explicit ThreadTeam(unsigned threads = 1) { reset(threads); }
    ThreadTeam(const ThreadTeam& other) : ThreadTeam(other.threads()) {}
    ThreadTeam& operator=(const ThreadTeam& other);
    ~ThreadTeam() { stop(); }

    unsigned threads() const { return worker_.joinable() ? 2u : 1u; }
    void reset(unsigned threads);   // 1 or 2

    // Calls job(0) and job(1) and returns when both have returned.
    template <typename Job>
    void run(Job& job) {
        run_parts([](void* j, unsigned part) { (*static_cast<Job*>(j))(part); }, &job);
    }

private:
    using PartFn = void (*)(void*, unsigned);
    void run_parts(PartFn fn, void* job);
    void work(std::uint64_t first);
    void stop();

    std::thread worker_;
    Signal start_, done_;
    PartFn fn_ = nullptr;
    void* job_ = nullptr;
    bool quit_ = false;
    std::exception_ptr error_;
};

}  // namespace grainlab
