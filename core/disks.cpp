#include "core/disks.hpp"

namespace grainlab {

void DiskStore::push(const DiskKin& k, double inertia, std::uint32_t body_id) {
    kin.push_back(k);
    load.push_back({});
    inv_mass.push_back(1.0 / k.m);
    inv_inertia.push_back(1.0 / inertia);
    angle.push_back(0.0);
    origin.push_back({k.x, k.y});
    ref.push_back({k.x, k.y});
    id.push_back(body_id);
    if (!applied.empty()) applied.push_back({});
}

void DiskStore::erase(std::size_t row) {
    const std::size_t last = size() - 1;
    kin[row] = kin[last];
    load[row] = load[last];
    inv_mass[row] = inv_mass[last];
    inv_inertia[row] = inv_inertia[last];
    angle[row] = angle[last];
    origin[row] = origin[last];
    ref[row] = ref[last];
    id[row] = id[last];
    if (!applied.empty()) {
        applied[row] = applied[last];
        applied.pop_back();
    }
    kin.pop_back();
    load.pop_back();
    inv_mass.pop_back();
    inv_inertia.pop_back();
    angle.pop_back();
    origin.pop_back();
    ref.pop_back();
    id.pop_back();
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
    if (!applied.empty()) gather(applied, order);
}

}  // namespace grainlab
