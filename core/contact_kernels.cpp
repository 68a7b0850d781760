#include "core/contact_kernels.hpp"

namespace grainlab {

void apply_deferred(const DeferredLoad* begin, const DeferredLoad* end, const Load* deferred, Load* load) {
    for (const DeferredLoad* e = begin; e < end; ++e) {
        Load& l = load[e->row];
        const Load& d = deferred[e->slot];
        l.fx += d.fx;
        l.fy += d.fy;
        l.t += d.t;
    }
}

}  // namespace grainlab
