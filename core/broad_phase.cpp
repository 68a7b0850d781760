#include "core/broad_phase.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace grainlab {

namespace {

// Grids with more cells than this per disk waste memory on sparse scenes; the
// cell size grows instead (correct, just more candidates per cell).
constexpr double kMaxCellsPerDisk = 4.0;

}  // namespace

std::size_t BroadPhase::cell_of(double x, double y) const {
    auto cx = static_cast<std::int64_t>((x - x0_) * inv_cell_);
    auto cy = static_cast<std::int64_t>((y - y0_) * inv_cell_);
    cx = std::clamp<std::int64_t>(cx, 0, nx_ - 1);
    cy = std::clamp<std::int64_t>(cy, 0, ny_ - 1);
    return static_cast<std::size_t>(cy * nx_ + cx);
}

void BroadPhase::bin(const DiskStore& disks, double cell) {
    const std::size_t n = disks.size();
    double xmin = INFINITY, ymin = INFINITY, xmax = -INFINITY, ymax = -INFINITY;
    for (std::size_t k = 0; k < n; ++k) {
        const DiskKin& d = disks.kin[k];
        if (!std::isfinite(d.x) || !std::isfinite(d.y))
            throw RunError(message("body ", disks.id[k], " has a non-finite position (", d.x, ", ", d.y,
                                   ")"));
        xmin = std::min(xmin, d.x);
        ymin = std::min(ymin, d.y);
        xmax = std::max(xmax, d.x);
        ymax = std::max(ymax, d.y);
    }
    if (n == 0) xmin = ymin = xmax = ymax = 0.0;
    // Bodies near +-1.8e308 can be farther apart than any double: the cell
    // counts below would come from inf * 0 = NaN (a cast with undefined result,
    // then a signed overflow in nx_ * ny_).
    if (!std::isfinite(xmax - xmin) || !std::isfinite(ymax - ymin))
        throw RunError(message("bodies spread over x in [", xmin, ", ", xmax, "], y in [", ymin, ", ", ymax,
                               "]: farther apart than the largest double"));
    const double area = (xmax - xmin + cell) * (ymax - ymin + cell);
    const double max_cells = kMaxCellsPerDisk * double(n) + 16.0;
    if (area / (cell * cell) > max_cells) cell = std::sqrt(area / max_cells);
    // That estimate takes the area with the old cell: for a long thin spread
    // (a body flung far along a line) it still leaves about dx/cell cells, as
    // many as 1e16 (bad_alloc) or beyond int64 (an undefined cast). Then take
    // the cell that bounds the count exactly, the root of
    // (dx + c)(dy + c) = M c^2, written so that it cannot overflow.
    const double dx = xmax - xmin, dy = ymax - ymin, sum = dx + dy;
    if ((dx + cell) * (dy + cell) > 2.0 * max_cells * cell * cell)
        cell = sum * (1.0 + std::sqrt(1.0 + 4.0 * (max_cells - 1.0) * (dx / sum) * (dy / sum))) /
               (2.0 * (max_cells - 1.0));
    x0_ = xmin;
    y0_ = ymin;
    inv_cell_ = 1.0 / cell;
    nx_ = static_cast<std::int64_t>((xmax - xmin) * inv_cell_) + 1;
    ny_ = static_cast<std::int64_t>((ymax - ymin) * inv_cell_) + 1;

    const auto cells = static_cast<std::size_t>(nx_ * ny_);
    cell_start_.assign(cells + 1, 0);
    cell_of_disk_.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
        const auto c = cell_of(disks.kin[k].x, disks.kin[k].y);
        cell_of_disk_[k] = static_cast<std::uint32_t>(c);
        ++cell_start_[c + 1];
    }
    for (std::size_t c = 0; c < cells; ++c) cell_start_[c + 1] += cell_start_[c];
    cell_items_.resize(n);
    scratch_.assign(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t k = 0; k < n; ++k) cell_items_[scratch_[cell_of_disk_[k]]++] = static_cast<std::uint32_t>(k);
}

double BroadPhase::cell_size(const DiskStore& disks, double skin) {
    double rmax = 0.0;
    for (const DiskKin& d : disks.kin) rmax = std::max(rmax, d.r);
    // Any candidate pair is closer than 2 rmax + skin, so a 3x3 block of cells finds it.
    return 2.0 * rmax + skin + 1e-300;
}

namespace {

// Interleaves the bits of x and y (Z-order): cells close in the plane get
// close keys in both directions, unlike row-major order.
std::uint64_t morton(std::uint32_t x, std::uint32_t y) {
    auto spread = [](std::uint64_t v) {
        v &= 0xffffffffull;
        v = (v | (v << 16)) & 0x0000ffff0000ffffull;
        v = (v | (v << 8)) & 0x00ff00ff00ff00ffull;
        v = (v | (v << 4)) & 0x0f0f0f0f0f0f0f0full;
        v = (v | (v << 2)) & 0x3333333333333333ull;
        v = (v | (v << 1)) & 0x5555555555555555ull;
        return v;
    };
    return spread(x) | (spread(y) << 1);
}

}  // namespace

std::vector<std::uint32_t> BroadPhase::spatial_order(const DiskStore& disks, double skin) {
    bin(disks, cell_size(disks, skin));
    const std::size_t n = disks.size();
    std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed(n);
    for (std::size_t k = 0; k < n; ++k) {
        const auto c = static_cast<std::int64_t>(cell_of_disk_[k]);
        keyed[k] = {morton(std::uint32_t(c % nx_), std::uint32_t(c / nx_)), static_cast<std::uint32_t>(k)};
    }
    std::sort(keyed.begin(), keyed.end());
    std::vector<std::uint32_t> order(n);
    for (std::size_t k = 0; k < n; ++k) order[k] = keyed[k].second;
    return order;
}

void BroadPhase::find_disk_pairs(const DiskStore& disks, double skin, std::size_t begin, std::size_t end,
                                 std::vector<DiskPair>& out) const {
    for (std::size_t i = begin; i < end; ++i) {
        const DiskKin& a = disks.kin[i];
        const std::int64_t c = cell_of_disk_[i];
        const std::int64_t cx = c % nx_, cy = c / nx_;
        const std::size_t first = out.size();
        for (std::int64_t y = std::max<std::int64_t>(cy - 1, 0); y <= std::min(cy + 1, ny_ - 1); ++y) {
            for (std::int64_t x = std::max<std::int64_t>(cx - 1, 0); x <= std::min(cx + 1, nx_ - 1); ++x) {
                const auto cc = static_cast<std::size_t>(y * nx_ + x);
                for (std::uint32_t s = cell_start_[cc]; s < cell_start_[cc + 1]; ++s) {
                    const std::uint32_t j = cell_items_[s];
                    if (j <= i) continue;
                    // Members of one clump never collide with each other.
                    if (disks.clump[i] != 0xffffffffu && disks.clump[i] == disks.clump[j]) continue;
                    const DiskKin& b = disks.kin[j];
                    const double dx = b.x - a.x, dy = b.y - a.y, reach = a.r + b.r + skin;
                    if (dx * dx + dy * dy < reach * reach) out.push_back({static_cast<std::uint32_t>(i), j});
                }
            }
        }
        // Cells are visited out of row order: sort this disk's few partners so
        // the whole list is sorted by (i, j) for the state merge.
        std::sort(out.begin() + static_cast<std::ptrdiff_t>(first), out.end(),
                  [](const DiskPair& p, const DiskPair& q) { return p.j < q.j; });
    }
}

void BroadPhase::build(const DiskStore& disks, const std::vector<Wall>& walls, double skin,
                       std::vector<DiskPair>& disk_pairs, std::vector<WallPair>& wall_pairs, ThreadTeam* team) {
    const std::size_t n = disks.size();
    double rmax = 0.0;
    for (const DiskKin& d : disks.kin) rmax = std::max(rmax, d.r);
    bin(disks, cell_size(disks, skin));

    disk_pairs.clear();
    if (!team || team->active() == 1) {
        find_disk_pairs(disks, skin, 0, n, disk_pairs);
    } else {
        auto job = [&](unsigned part) {
            found_[part].clear();
            find_disk_pairs(disks, skin, n * part / kParts, n * (part + 1) / kParts, found_[part]);
        };
        team->run(job, kParts);
        for (const auto& found : found_) disk_pairs.insert(disk_pairs.end(), found.begin(), found.end());
    }

    wall_pairs.clear();
    const double reach_pad = rmax + skin;
    for (std::size_t w = 0; w < walls.size(); ++w) {
        const Wall& wall = walls[w];
        const std::size_t first = wall_pairs.size();
        const double wx0 = std::min(wall.a.x, wall.b.x) - reach_pad, wx1 = std::max(wall.a.x, wall.b.x) + reach_pad;
        const double wy0 = std::min(wall.a.y, wall.b.y) - reach_pad, wy1 = std::max(wall.a.y, wall.b.y) + reach_pad;
        const std::size_t c0 = cell_of(wx0, wy0), c1 = cell_of(wx1, wy1);
        const std::int64_t cx0 = std::int64_t(c0) % nx_, cy0 = std::int64_t(c0) / nx_;
        const std::int64_t cx1 = std::int64_t(c1) % nx_, cy1 = std::int64_t(c1) / nx_;
        for (std::int64_t y = cy0; y <= cy1; ++y) {
            for (std::int64_t x = cx0; x <= cx1; ++x) {
                const auto cc = static_cast<std::size_t>(y * nx_ + x);
                for (std::uint32_t s = cell_start_[cc]; s < cell_start_[cc + 1]; ++s) {
                    const std::uint32_t k = cell_items_[s];
                    const DiskKin& d = disks.kin[k];
                    const Vec2 q = closest_on_segment(wall.a, wall.b, {d.x, d.y});
                    const double dx = d.x - q.x, dy = d.y - q.y, reach = d.r + skin;
                    if (dx * dx + dy * dy < reach * reach)
                        wall_pairs.push_back({k, static_cast<std::uint32_t>(w)});
                }
            }
        }
        std::sort(wall_pairs.begin() + static_cast<std::ptrdiff_t>(first), wall_pairs.end(),
                  [](const WallPair& p, const WallPair& q) { return p.disk < q.disk; });
    }
}

}  // namespace grainlab
