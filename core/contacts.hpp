// Candidate pairs from the Verlet list, with the persistent state of the
// contact law stored beside them in the same order. A pair is a contact when
// its shapes overlap; its state resets to zero when they separate.
#pragma once

#include <algorithm>
#include <cstdint>
#include <array>
#include <type_traits>
#include <vector>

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
    std::size_t size() const { return pairs.size(); }
    // The state arrays, so merge and remap treat them all alike.
    auto state() { return std::array<std::vector<double>*, 3>{&shear, &dashpot, &rolling}; }
};

using DiskPairs = PairSet<DiskPair>;
using WallPairs = PairSet<WallPair>;

inline std::uint64_t key(const DiskPair& p) { return (std::uint64_t(p.i) << 32) | p.j; }
inline std::uint64_t key(const WallPair& p) { return (std::uint64_t(p.wall) << 32) | p.disk; }

// The stored order of the pairs, for the fixed two-part decomposition of the
// contact stage (core/thread_team.hpp, kParts): rows [0, split) are part 0, the rest part 1.
// Disk pairs come as [cross | part 0 | part 1] (cross: i in part 0, j in
// part 1), each group by (i, j); wall pairs as [part 0 | part 1], each by
// (wall, disk). A rank is that order as one integer (rows < 2^31).
struct PairOrder {
    std::uint32_t split = 0;
    enum : std::uint64_t { kCross = 0, kPart0 = 1, kPart1 = 2 };
    std::uint64_t group(const DiskPair& p) const { return p.j < split ? kPart0 : (p.i < split ? kCross : kPart1); }
    std::uint64_t group(const WallPair& p) const { return p.disk < split ? 0 : 1; }
    std::uint64_t rank(const DiskPair& p) const { return (group(p) << 62) | (std::uint64_t(p.i) << 31) | p.j; }
    std::uint64_t rank(const WallPair& p) const { return (group(p) << 62) | key(p); }
};

// Put pairs sorted by key (as the broad phase gives them) into `order`: a
// stable pass into the groups, which keeps the key order inside each.
template <typename Pair>
void order_pairs(std::vector<Pair>& pairs, const PairOrder& order, std::vector<Pair>& scratch) {
    std::array<std::size_t, 4> start{};
    for (const Pair& p : pairs) ++start[order.group(p) + 1];
    for (std::size_t g = 1; g < start.size(); ++g) start[g] += start[g - 1];
    scratch.resize(pairs.size());
    for (const Pair& p : pairs) scratch[start[order.group(p)]++] = p;
    pairs.swap(scratch);
}

// Where each group of a pair list in `order` starts: [begin[g], begin[g + 1]).
template <typename Pair>
std::array<std::size_t, 4> group_bounds(const std::vector<Pair>& pairs, const PairOrder& order) {
    std::array<std::size_t, 4> begin{};
    for (std::uint64_t g = 0; g < 3; ++g)
        begin[g + 1] = static_cast<std::size_t>(
            std::partition_point(pairs.begin(), pairs.end(), [&](const Pair& p) { return order.group(p) <= g; }) -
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
        const std::uint64_t k = order.rank(fresh[n]);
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
    old.pairs.swap(fresh);
}

inline DiskPair make_pair_sorted(std::uint32_t a, std::uint32_t b) { return a < b ? DiskPair{a, b} : DiskPair{b, a}; }
inline WallPair make_pair_sorted(const WallPair& p, std::uint32_t disk) { return {disk, p.wall}; }

constexpr std::uint32_t kDroppedRow = 0xffffffffu;

// Rows of disks changed (a removal, a re-sort): rewrite the pairs through
// `new_row[old_row]` (kDroppedRow drops the pair) and put them in `order`.
// Also the way to restore the order after the split moved (identity rows).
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
    // The shear force (along t = perp(n), n from the first body) and the
    // dashpot force are symmetric in the pair; the rolling torque, the one on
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
