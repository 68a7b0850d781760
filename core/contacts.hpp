// Candidate pairs from the Verlet list, with the persistent state of the
// contact law stored beside them in the same order. A pair is a contact when
// its shapes overlap; its state resets to zero when they separate.
#pragma once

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

// Replace `old` by the sorted candidate list `fresh`, keeping the state of the
// pairs present in both and zeroing the rest.
template <typename Pair>
void merge_state(PairSet<Pair>& old, std::vector<Pair>& fresh) {
    // source[n]: the old index of fresh pair n, or npos when it is new.
    constexpr std::size_t npos = ~std::size_t{0};
    std::vector<std::size_t> source(fresh.size(), npos);
    std::size_t o = 0;
    for (std::size_t n = 0; n < fresh.size(); ++n) {
        const std::uint64_t k = key(fresh[n]);
        while (o < old.pairs.size() && key(old.pairs[o]) < k) ++o;
        if (o < old.pairs.size() && key(old.pairs[o]) == k) source[n] = o;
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
// `new_row[old_row]` (kDroppedRow drops the pair) and restore the key order.
template <typename Pair>
void remap_rows(PairSet<Pair>& set, const std::vector<std::uint32_t>& new_row);

}  // namespace grainlab

#include <algorithm>
#include <numeric>

namespace grainlab {

template <typename Pair>
void remap_rows(PairSet<Pair>& set, const std::vector<std::uint32_t>& new_row) {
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
    std::vector<std::size_t> order(pairs.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return key(pairs[a]) < key(pairs[b]); });
    for (std::vector<double>* values : set.state()) {
        std::vector<double> next(order.size(), 0.0);
        if (values->size() == set.pairs.size())
            for (std::size_t k = 0; k < order.size(); ++k) next[k] = (*values)[kept[order[k]]];
        values->swap(next);
    }
    // The shear force (along t = perp(n), n from the first body) and the
    // dashpot force are symmetric in the pair; the rolling torque, the one on
    // the first body, is antisymmetric: it changes sign with the pair's order.
    if constexpr (std::is_same_v<Pair, DiskPair>) {
        if (set.rolling.size() == order.size())
            for (std::size_t k = 0; k < order.size(); ++k)
                if (swapped[order[k]]) set.rolling[k] = -set.rolling[k];
    }
    set.pairs.resize(order.size());
    for (std::size_t k = 0; k < order.size(); ++k) set.pairs[k] = pairs[order[k]];
}

}  // namespace grainlab
