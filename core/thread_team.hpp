// A team of threads that runs the tasks of a stage, each task once, taken
// dynamically from a shared counter (core/stepper.cpp: the step's fixed parts,
// core/contacts.hpp kParts). Which thread runs a task never changes a result:
// every task writes its own data and every sum over tasks is formed in task
// order afterwards, so results are bit-identical for any thread count. A
// descheduled thread holds up the stage by at most the task it has taken.
//
// Between stages a worker spins (a stage is shorter than a sleeping thread's
// wake-up), and sleeps once it has waited 200 us (between calls of
// Scene::step, during a long pair-list rebuild).
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace grainlab {

// A spin-wait pause (the CPU's hint that this is a spin loop).
void pause_briefly();

// Waits until done() holds: spins briefly, then yields the core, so that on an
// oversubscribed machine the thread it waits for gets to run.
template <typename Done>
void wait_until(Done done) {
    for (unsigned spins = 0; !done(); ++spins) {
        if (spins < 4096)
            pause_briefly();
        else
            std::this_thread::yield();
    }
}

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
    static constexpr unsigned kMaxThreads = 64;

    explicit ThreadTeam(unsigned threads = 1) { reset(threads); }
    ThreadTeam(const ThreadTeam& other) : ThreadTeam(other.threads()) {}
    ThreadTeam& operator=(const ThreadTeam& other);
    ~ThreadTeam() { stop(); }

    // The calling thread and threads - 1 workers.
    unsigned threads() const { return static_cast<unsigned>(workers_.size()) + 1; }
    void reset(unsigned threads);   // 1 .. kMaxThreads; all of them active
    // How many of them take tasks from the next run on (1 .. threads()): the
    // others stay idle (and go to sleep). Results do not depend on it.
    void set_active(unsigned active);
    unsigned active() const { return active_.load(std::memory_order_relaxed); }

    // Calls job(t) once for each t in [0, tasks), in increasing order of
    // taking (a thread takes the lowest task not yet taken), and returns when
    // all have returned. The first exception a task throws is rethrown here.
    template <typename Job>
    void run(Job& job, unsigned tasks) {
        run_tasks([](void* j, unsigned task) { (*static_cast<Job*>(j))(task); }, &job, tasks);
    }

private:
    using TaskFn = void (*)(void*, unsigned);
    void run_tasks(TaskFn fn, void* job, unsigned tasks);
    void take_tasks();
    void work(unsigned index, std::uint64_t first);
    void stop();

    std::vector<std::thread> workers_;
    Signal start_;
    // (round << 32) | next task: a thread takes a task by advancing it, which
    // fails once the round is over, so a late worker never runs a stale job.
    std::atomic<std::uint64_t> next_{0};
    std::atomic<TaskFn> fn_{nullptr};
    std::atomic<void*> job_{nullptr};
    std::atomic<unsigned> tasks_{0};
    std::atomic<unsigned> finished_{0};
    std::atomic<bool> quit_{false};
    std::atomic<unsigned> active_{1};
    std::uint64_t round_ = 0;   // the caller's
    std::mutex error_mutex_;
    std::exception_ptr error_;
};

}  // namespace grainlab
