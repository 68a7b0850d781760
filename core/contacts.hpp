// Candidate pairs from the Verlet list, with the persistent state of the
// contact law stored beside them in the same order. A pair is a contact when
// its shapes overlap; its state resets to zero when they separate.
#pragma once

#include <algorithm>
#include <cstdint>
#include <array>
#include <type_traits>
#include <utility>
#include <vector>

#include "core/contact_model.hpp"

namespace grainlab {

struct DiskPair {
    std::uint32_t i, j;   // disk rows, i < j
};

struct WallPair {
    std::uint32_t disk, wall;   // disk row, wall index
};

// Pairs sorted by key, with the contact state per pair beside them. Sorted
// keys let a rebuild carry the state over by one merge instead of a hash
// lookup per contact.
template <typename Pair>
struct PairSet {
    std::vector<Pair> pairs;
    std::vector<double> shear;     // incremental shear force, along t = perp(n)
    std::vector<double> dashpot;   // last step's dashpot force, for exact energy bookkeeping
    std::vector<double> rolling;   // rolling resistance torque on the first body
    // Elastic normal force (>= 0) of the last contact stage, 0 where the pair
    // did not touch: what the measurements read (Scene::for_each_contact), so
    // that no one re-derives the law. Not contact history: the law never reads it.
    std::vector<double> normal;
    // Not state: the linear law's dashpot coefficient c = 2 z sqrt(m_eff k_n)
    // per pair, which no step changes, filled in by Scene::bound_groups when
    // the linear model has dashpots (empty otherwise) and read by its AVX-512
    // kernel. Computed there every step, its division and square root kept the
    // divider busy for a fifth of the contact stage.
    std::vector<double> dashpot_coefficient;
    std::size_t size() const { return pairs.size(); }
    // The array of a history slot a model declares (core/contact_model.hpp).
    const std::vector<double>& history(History h) const { return h == History::kShear ? shear : rolling; }
    // The per-pair arrays, so merge and remap treat them all alike.
    auto state() { return std::array<std::vector<double>*, 4>{&shear, &dashpot, &rolling, &normal}; }
};

using DiskPairs = PairSet<DiskPair>;
using WallPairs = PairSet<WallPair>;

inline std::uint64_t key(const DiskPair& p) { return (std::uint64_t(p.i) << 32) | p.j; }
inline std::uint64_t key(const WallPair& p) { return (std::uint64_t(p.wall) << 32) | p.disk; }

// The fixed decomposition of the step (core/stepper.cpp): the rows, in grid-cell
// order (Scene::sort_by_cell), cut into kParts ranges of near-equal size,
// whatever the number of threads. Every sum of the step is formed part by part
// in one order, so results are bit-identical for any thread count.
constexpr unsigned kParts = 16;

// The stored order of the pairs for that decomposition. A disk pair belongs to
// the part of its first body (i < j, so part(i) <= part(j)); it is a cross pair
// when j lies in a later part, whose load it defers. Disk pairs come part by
// part as [cross | own] (group 2 part, 2 part + 1), wall pairs part by part
// (group = part of the disk), each group by key. A rank is that order.
struct PairOrder {
    PairOrder() = default;
    explicit PairOrder(std::uint32_t row_count)
        : rows(row_count), scale(row_count ? (std::uint64_t(kParts) << 32) / row_count : 0) {}

    std::uint32_t rows = 0;
    std::uint64_t scale = 0;   // part(r) = r * scale >> 32: a multiply, not a division, per pair

    std::uint32_t part(std::uint32_t row) const { return static_cast<std::uint32_t>((row * scale) >> 32); }
    // The first row of part p (rows for p = kParts): the least r with part(r) >= p.
    std::uint32_t part_begin(unsigned p) const {
        if (p >= kParts || scale == 0) return p == 0 ? 0 : rows;
        return static_cast<std::uint32_t>(std::min<std::uint64_t>(((std::uint64_t(p) << 32) + scale - 1) / scale, rows));
    }
    std::uint64_t group(const DiskPair& p) const {
        const std::uint32_t a = part(p.i);
        return 2 * std::uint64_t(a) + (part(p.j) == a ? 1 : 0);
    }
    std::uint64_t group(const WallPair& p) const { return part(p.disk); }
    template <typename Pair>
    std::pair<std::uint64_t, std::uint64_t> rank(const Pair& p) const { return {group(p), key(p)}; }
};

// Groups of each pair type: disk pairs [cross | own] per part, wall pairs one per part.
template <typename Pair>
constexpr std::size_t kGroups = std::is_same_v<Pair, DiskPair> ? 2 * kParts : kParts;
template <typename Pair>
using GroupBounds = std::array<std::size_t, kGroups<Pair> + 1>;

// Put pairs sorted by key (as the broad phase gives them) into `order`: a
// stable pass into the groups, which keeps the key order inside each.
template <typename Pair>
void order_pairs(std::vector<Pair>& pairs, const PairOrder& order, std::vector<Pair>& scratch) {
    std::array<std::size_t, kGroups<Pair> + 1> start{};
    for (const Pair& p : pairs) ++start[order.group(p) + 1];
    for (std::size_t g = 1; g < start.size(); ++g) start[g] += start[g - 1];
    scratch.resize(pairs.size());
    for (const Pair& p : pairs) scratch[start[order.group(p)]++] = p;
    pairs.swap(scratch);
}

// Where each group of a pair list in `order` starts: [begin[g], begin[g + 1]).
template <typename Pair>
GroupBounds<Pair> group_bounds(const std::vector<Pair>& pairs, const PairOrder& order) {
    GroupBounds<Pair> begin{};
    for (std::uint64_t g = 0; g < kGroups<Pair>; ++g)
        begin[g + 1] = static_cast<std::size_t>(
            std::partition_point(pairs.begin() + std::ptrdiff_t(begin[g]), pairs.end(),
                                 [&](const Pair& p) { return order.group(p) <= g; }) -
            pairs.begin());
    return begin;
}

// Replace `old` by the candidate list `fresh` (in `order`), keeping the state
// of the pairs present in both and zeroing the rest.
template <typename Pair>
void merge_state(PairSet<Pair>& old, std::vector<Pair>& fresh, const PairOrder& order) {
    // source[n]: the old index of fresh pair n, or npos when it is new.
    constexpr std::size_t npos = ~std::size_t{0};
    std::vector<std::size_t> source(fresh.size(), npos);
    std::size_t o = 0;
    for (std::size_t n = 0; n < fresh.size(); ++n) {
        const auto k = order.rank(fresh[n]);
        while (o < old.pairs.size() && order.rank(old.pairs[o]) < k) ++o;
        if (o < old.pairs.size() && order.rank(old.pairs[o]) == k) source[n] = o;
    }
    for (std::vector<double>* values : old.state()) {
        std::vector<double> next(fresh.size(), 0.0);
        if (values->size() == old.pairs.size())
            for (std::size_t n = 0; n < fresh.size(); ++n)
                if (source[n] != npos) next[n] = (*values)[source[n]];
        values->swap(next);
    }
    // The list as a copy of exactly its size, and `fresh` (refilled by the next
    // build) takes the old list's vector: swapping `fresh` in kept the broad
    // phase's doubling slack in one of the two, up to 20 bytes a disk.
    std::vector<Pair> exact(fresh.begin(), fresh.end());
    fresh.swap(old.pairs);
    old.pairs.swap(exact);
}

inline DiskPair make_pair_sorted(std::uint32_t a, std::uint32_t b) { return a < b ? DiskPair{a, b} : DiskPair{b, a}; }
inline WallPair make_pair_sorted(const WallPair& p, std::uint32_t disk) { return {disk, p.wall}; }

constexpr std::uint32_t kDroppedRow = 0xffffffffu;

// Rows of disks changed (a removal, a re-sort): rewrite the pairs through
// `new_row[old_row]` (kDroppedRow drops the pair) and put them in `order`.
// Also the way to restore the order after the part bounds moved (identity rows).
template <typename Pair>
void remap_rows(PairSet<Pair>& set, const std::vector<std::uint32_t>& new_row, const PairOrder& order);

}  // namespace grainlab

#include <algorithm>
#include <numeric>

namespace grainlab {

template <typename Pair>
void remap_rows(PairSet<Pair>& set, const std::vector<std::uint32_t>& new_row, const PairOrder& order) {
    std::vector<Pair> pairs;
    std::vector<std::size_t> kept;
    std::vector<bool> swapped;   // the pair's first body is now its other body
    for (std::size_t k = 0; k < set.size(); ++k) {
        const Pair& p = set.pairs[k];
        if constexpr (std::is_same_v<Pair, DiskPair>) {
            const std::uint32_t a = new_row[p.i], b = new_row[p.j];
            if (a == kDroppedRow || b == kDroppedRow) continue;
            pairs.push_back(make_pair_sorted(a, b));
            swapped.push_back(a > b);
        } else {
            const std::uint32_t d = new_row[p.disk];
            if (d == kDroppedRow) continue;
            pairs.push_back(make_pair_sorted(p, d));
        }
        kept.push_back(k);
    }
    std::vector<std::size_t> sorted(pairs.size());
    std::iota(sorted.begin(), sorted.end(), std::size_t{0});
    std::sort(sorted.begin(), sorted.end(),
              [&](std::size_t a, std::size_t b) { return order.rank(pairs[a]) < order.rank(pairs[b]); });
    for (std::vector<double>* values : set.state()) {
        std::vector<double> next(sorted.size(), 0.0);
        if (values->size() == set.pairs.size())
            for (std::size_t k = 0; k < sorted.size(); ++k) next[k] = (*values)[kept[sorted[k]]];
        values->swap(next);
    }
    // The shear force (along t = perp(n), n from the first body), the
    // dashpot force and the normal force are symmetric in the pair; the rolling torque, the one on
    // the first body, is antisymmetric: it changes sign with the pair's order.
    if constexpr (std::is_same_v<Pair, DiskPair>) {
        if (set.rolling.size() == sorted.size())
            for (std::size_t k = 0; k < sorted.size(); ++k)
                if (swapped[sorted[k]]) set.rolling[k] = -set.rolling[k];
    }
    set.pairs.resize(sorted.size());
    for (std::size_t k = 0; k < sorted.size(); ++k) set.pairs[k] = pairs[sorted[k]];
}

}  // namespace grainlab
