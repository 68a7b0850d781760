// Broad phase: a uniform grid binned by counting sort, from which the Verlet
// candidate lists are built (every pair closer than the skin). Cost O(N).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "core/contacts.hpp"
#include "core/disks.hpp"
#include "core/thread_team.hpp"
#include "core/wall.hpp"

namespace grainlab {

class BroadPhase {
public:
    // Fill `disk_pairs` (sorted by (i, j)) and `wall_pairs` (sorted by (wall, disk))
    // with every candidate whose gap is below `skin`. Throws RunError when a
    // centre is not finite (the first place a blown-up state shows). With a
    // team, the disk pairs are searched in kParts ranges of first bodies on
    // its active threads and joined in range order: the same list.
    void build(const DiskStore& disks, const std::vector<Wall>& walls, double skin,
               std::vector<DiskPair>& disk_pairs, std::vector<WallPair>& wall_pairs, ThreadTeam* team = nullptr);

    // Rows in Z-order of their grid cells (rows in a cell ascending): the
    // order to store disks in so that neighbours sit close in memory.
    std::vector<std::uint32_t> spatial_order(const DiskStore& disks, double skin);

    std::size_t memory_bytes() const {
        std::size_t found = 0;
        for (const auto& f : found_) found += f.capacity() * sizeof(DiskPair);
        return 4 * (cell_start_.capacity() + cell_items_.capacity() + cell_of_disk_.capacity() + scratch_.capacity()) +
               found;
    }

private:
    static double cell_size(const DiskStore& disks, double skin);
    void bin(const DiskStore& disks, double cell);
    // Appends the candidates (i, j > i) for first bodies i in [begin, end).
    void find_disk_pairs(const DiskStore& disks, double skin, std::size_t begin, std::size_t end,
                         std::vector<DiskPair>& out) const;
    std::size_t cell_of(double x, double y) const;

    double x0_ = 0, y0_ = 0, inv_cell_ = 1;
    std::int64_t nx_ = 1, ny_ = 1;
    std::vector<std::uint32_t> cell_start_;   // CSR offsets, size cells + 1
    std::vector<std::uint32_t> cell_items_;   // disk rows grouped by cell
    std::vector<std::uint32_t> cell_of_disk_;
    std::vector<std::uint32_t> scratch_;
    std::array<std::vector<DiskPair>, kParts> found_;   // per range, with a team
};

}  // namespace grainlab
