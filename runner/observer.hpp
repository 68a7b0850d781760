// Something that looks at a scene every `every` steps between batches of
// steps: a VTK series, a history, the autosave. Observers read the scene
// through its const view only; the run loop (runner/run_loop.hpp) calls them.
#pragma once

#include <cstdint>

#include "core/scene.hpp"

namespace grainlab::runner {

class Observer {
public:
    explicit Observer(std::uint64_t every) : every_(every) {}
    virtual ~Observer() = default;
    virtual void observe(const Scene& scene) = 0;
    // Flushes and closes the output; may throw (a late write failure).
    virtual void close() {}
    std::uint64_t every() const { return every_; }
    std::uint64_t next = 0;                   // step of the next observation
    std::uint64_t last = ~std::uint64_t{0};   // step of the last one

private:
    std::uint64_t every_;
};

}  // namespace grainlab::runner
