#include "core/disks.hpp"

namespace grainlab {

void DiskStore::push(const DiskKin& k, double inertia, std::uint32_t body_id, std::uint32_t clump_index) {
    kin.push_back(k);
    load.push_back({});
    inv_mass.push_back(1.0 / k.m);
    inv_inertia.push_back(1.0 / inertia);
    angle.push_back(0.0);
    origin.push_back({k.x, k.y});
    ref.push_back({k.x, k.y});
    id.push_back(body_id);
    clump.push_back(clump_index);
    if (!applied.empty()) applied.push_back({});
}

namespace {

template <typename T>
void gather(std::vector<T>& v, const std::vector<std::uint32_t>& order) {
    std::vector<T> out(order.size());
    for (std::size_t k = 0; k < order.size(); ++k) out[k] = v[order[k]];
    v.swap(out);
}

}  // namespace

void DiskStore::permute(const std::vector<std::uint32_t>& order) {
    gather(kin, order);
    gather(load, order);
    gather(inv_mass, order);
    gather(inv_inertia, order);
    gather(angle, order);
    gather(origin, order);
    gather(ref, order);
    gather(id, order);
    gather(clump, order);
    if (!applied.empty()) gather(applied, order);
}

}  // namespace grainlab
