#include "core/memory.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>

#include "core/scene.hpp"

namespace grainlab {

namespace {

template <typename... V>
std::size_t bytes(const V&... v) {
    return (capacity_bytes(v) + ...);
}

template <typename Pair>
std::size_t pair_bytes(const PairSet<Pair>& p) {
    return bytes(p.pairs, p.shear, p.dashpot, p.rolling, p.normal, p.dashpot_coefficient);
}

}  // namespace

MemoryUse memory_use(const Scene& s) {
    MemoryUse m;
    const DiskStore& d = s.disks_;
    const ClumpStore& c = s.clumps_;
    m.bodies = bytes(d.kin, d.load, d.inv_mass, d.inv_inertia, d.angle, d.origin, d.ref, d.id, d.applied, d.clump) +
               bytes(c.id, c.tmpl, c.fixity, c.scale, c.pos, c.vel, c.angle, c.w, c.rot, c.mass, c.inertia,
                     c.inv_mass, c.inv_inertia, c.applied, c.first, c.member_row, c.member_offset) +
               bytes(s.row_of_id_) + s.id_is_clump_.capacity() / 8;
    m.pairs = pair_bytes(s.disk_pairs_) + pair_bytes(s.wall_pairs_) + bytes(s.deferred_, s.deferred_to_);
    m.pair_build = s.broad_.memory_bytes() +
                   bytes(s.fresh_disk_pairs_, s.scratch_disk_pairs_, s.fresh_wall_pairs_, s.scratch_wall_pairs_) +
                   s.bound_scratch_.bytes();
    return m;
}

std::size_t memory_limit() {
    const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
    std::size_t limit = pages > 0 && page > 0 ? std::size_t(pages) * std::size_t(page) : SIZE_MAX;
    for (int resource : {RLIMIT_AS, RLIMIT_DATA}) {
        rlimit r{};
        if (getrlimit(resource, &r) == 0 && r.rlim_cur != RLIM_INFINITY) limit = std::min<std::size_t>(limit, r.rlim_cur);
    }
    return limit;
}

}  // namespace grainlab
