#include "core/clumps.hpp"

namespace grainlab {

namespace {
template <typename T>
void reorder(std::vector<T>& v, const std::vector<std::uint32_t>& order) {
    if (v.empty()) return;   // optional arrays (applied) stay empty
    std::vector<T> out(order.size());
    for (std::size_t k = 0; k < order.size(); ++k) out[k] = v[order[k]];
    v.swap(out);
}
}  // namespace

void ClumpStore::permute(const std::vector<std::uint32_t>& order) {
    std::vector<std::uint32_t> new_first{0}, new_rows;
    std::vector<Vec2> new_offsets;
    new_rows.reserve(member_row.size());
    new_offsets.reserve(member_offset.size());
    for (const std::uint32_t c : order) {
        for (std::uint32_t m = first[c]; m < first[c + 1]; ++m) {
            new_rows.push_back(member_row[m]);
            new_offsets.push_back(member_offset[m]);
        }
        new_first.push_back(static_cast<std::uint32_t>(new_rows.size()));
    }
    first.swap(new_first);
    member_row.swap(new_rows);
    member_offset.swap(new_offsets);
    reorder(id, order), reorder(tmpl, order), reorder(fixity, order), reorder(scale, order);
    reorder(pos, order), reorder(vel, order), reorder(angle, order), reorder(w, order), reorder(rot, order);
    reorder(mass, order), reorder(inertia, order), reorder(inv_mass, order), reorder(inv_inertia, order);
    reorder(applied, order);
}

}  // namespace grainlab
