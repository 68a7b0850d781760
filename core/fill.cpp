#include "core/fill.hpp"

#include <algorithm>
#include <cmath>
#include <array>
#include <unordered_map>

#include "core/error.hpp"
#include "core/memory.hpp"
#include "core/random.hpp"

namespace grainlab {

namespace {

// Occupancy grid with cells of one largest diameter: an overlap can only come
// from the 3x3 block around a candidate.
class OccupancyGrid {
public:
    OccupancyGrid(double x0, double y0, double cell) : x0_(x0), y0_(y0), cell_(cell) {}
    void insert(Vec2 c, double r) {
        cells_[key(c)].push_back({c.x, c.y, r});
    }
    bool free(Vec2 c, double r) const {
        const auto [cx, cy] = index(c);
        for (std::int64_t y = cy - 1; y <= cy + 1; ++y)
            for (std::int64_t x = cx - 1; x <= cx + 1; ++x) {
                const auto it = cells_.find(pack(x, y));
                if (it == cells_.end()) continue;
                for (const auto& d : it->second) {
                    const double dx = d[0] - c.x, dy = d[1] - c.y, s = d[2] + r;
                    if (dx * dx + dy * dy < s * s) return false;
                }
            }
        return true;
    }

private:
    std::pair<std::int64_t, std::int64_t> index(Vec2 c) const {
        return {std::int64_t(std::floor((c.x - x0_) / cell_)), std::int64_t(std::floor((c.y - y0_) / cell_))};
    }
    static std::uint64_t pack(std::int64_t x, std::int64_t y) {
        return (std::uint64_t(std::uint32_t(x)) << 32) | std::uint32_t(y);
    }
    std::uint64_t key(Vec2 c) const {
        const auto [x, y] = index(c);
        return pack(x, y);
    }
    double x0_, y0_, cell_;
    std::unordered_map<std::uint64_t, std::vector<std::array<double, 3>>> cells_;
};

}  // namespace

std::vector<std::uint32_t> fill_disks(Scene& scene, const FillDef& def) {
    const char* where = "fill";
    require(def.rmin > 0 && std::isfinite(def.rmin), where, "radius min", "> 0", def.rmin);
    require(def.rmax >= def.rmin && std::isfinite(def.rmax), where, "radius max", ">= radius min", def.rmax);
    require(def.xmax - def.xmin > 2 * def.rmax, where, "region width", "> the largest diameter",
            def.xmax - def.xmin);
    require(def.ymax - def.ymin > 2 * def.rmax, where, "region height", "> the largest diameter",
            def.ymax - def.ymin);
    // The occupancy grid numbers its cells (one diameter or more) with int64,
    // +-1 around a candidate: an infinite region, or one of ~1e300 diameters,
    // would overflow that (and give no usable positions anyway).
    require_finite(def.xmin, where, "region xmin");
    require_finite(def.ymin, where, "region ymin");
    require((def.xmax - def.xmin) / def.rmax < 1e15, where, "region width", "finite and less than 1e15 radii",
            def.xmax - def.xmin);
    require((def.ymax - def.ymin) / def.rmax < 1e15, where, "region height", "finite and less than 1e15 radii",
            def.ymax - def.ymin);
    require(def.material < scene.materials().size(), where, "material", "an existing material", def.material);

    double rbig = def.rmax;
    for (const DiskKin& d : scene.disks().kin) rbig = std::max(rbig, d.r);
    OccupancyGrid grid(def.xmin, def.ymin, 2.0 * rbig);
    for (const DiskKin& d : scene.disks().kin) grid.insert({d.x, d.y}, d.r);

    // A shape to place: its members as (offset from the centre, radius) at scale 1
    // and orientation 0; a disk is one member at the centre.
    std::vector<MemberDisk> shape{{{0.0, 0.0}, 1.0}};
    double reach = 1.0;   // farthest member edge from the centre, at scale 1
    double unit = 1.0;    // equal-area radius at scale 1
    if (def.clump_template) {
        require(*def.clump_template < scene.clump_templates().size(), where, "template", "an existing template",
                *def.clump_template);
        const ClumpTemplate& t = scene.clump_templates()[*def.clump_template];
        shape = t.members;
        unit = t.equal_area_radius;
        reach = 0.0;
        for (const MemberDisk& m : shape) reach = std::max(reach, norm(m.offset) + m.radius);
        require(def.xmax - def.xmin > 2 * def.rmax * reach / unit && def.ymax - def.ymin > 2 * def.rmax * reach / unit,
                where, "region", "larger than the largest clump", def.xmax - def.xmin);
        rbig = std::max(rbig, def.rmax * reach / unit);
        grid = OccupancyGrid(def.xmin, def.ymin, 2.0 * rbig);
        for (const DiskKin& d : scene.disks().kin) grid.insert({d.x, d.y}, d.r);
    }

    // Refused before anything is allocated: a count whose disks cannot fit in
    // memory would otherwise grow the scene until the allocator fails.
    const double need = double(def.count) * double(shape.size()) * double(kMinBytesPerDisk);
    const double have = double(memory_limit());
    if (need > have)
        throw InputError(message(where, ": count ", def.count, " needs at least ", need / 1e9, " GB (",
                                 kMinBytesPerDisk, " bytes per disk), more than the ", have / 1e9,
                                 " GB this process can have"));

    Random rng(def.seed);
    const std::size_t attempts = def.max_attempts ? def.max_attempts : 100000;
    // All or nothing: the places are chosen first and the bodies added only
    // once every one has its place, so a fill that fails (or is interrupted)
    // leaves the scene as it was.
    struct Place {
        Vec2 centre;
        double angle, size;
    };
    std::vector<Place> places;
    // The count is the caller's: an absurd one must end in "placed only N of
    // count" below, not in the allocator (std::bad_alloc, an ASan abort).
    places.reserve(std::min<std::size_t>(def.count, 1u << 16));
    std::vector<std::pair<Vec2, double>> placed_members;
    for (std::size_t n = 0; n < def.count; ++n) {
        const double size = rng.uniform(def.rmin, def.rmax);
        const double scale = size / unit, r = reach * scale;
        bool placed = false;
        if (const int sig = stop_requested(scene.stop_flag()))
            throw Stopped(message(where, ": interrupted by signal ", sig, " after placing ", n, " of ", def.count,
                                  " (none added)"));
        for (std::size_t a = 0; a < attempts && !placed; ++a) {
            const Vec2 c{rng.uniform(def.xmin + r, def.xmax - r), rng.uniform(def.ymin + r, def.ymax - r)};
            const double angle = def.clump_template ? rng.uniform(0.0, 2.0 * M_PI) : 0.0;
            const double cs = std::cos(angle), sn = std::sin(angle);
            placed_members.clear();
            bool free = true;
            for (const MemberDisk& m : shape) {
                const Vec2 p = c + rotate(scale * m.offset, cs, sn);
                free = free && grid.free(p, scale * m.radius);
                placed_members.push_back({p, scale * m.radius});
            }
            if (!free) continue;
            for (const auto& [p, mr] : placed_members) grid.insert(p, mr);
            places.push_back({c, angle, size});
            placed = true;
        }
        if (!placed)
            throw InputError(message(where, ": placed only ", n, " of ", def.count,
                                     def.clump_template ? " clumps" : " disks", " after ", attempts,
                                     " attempts for the next one (none added); enlarge the region or lower count"));
    }
    std::vector<std::uint32_t> ids;
    ids.reserve(places.size());
    for (const Place& p : places) {
        if (def.clump_template) {
            ClumpDef d;
            d.tmpl = *def.clump_template;
            d.x = p.centre.x;
            d.y = p.centre.y;
            d.angle = p.angle;
            d.radius = p.size;
            d.material = def.material;
            ids.push_back(scene.add_clump(d));
        } else {
            DiskDef d;
            d.x = p.centre.x;
            d.y = p.centre.y;
            d.radius = p.size;
            d.material = def.material;
            ids.push_back(scene.add_disk(d));
        }
    }
    return ids;
}

}  // namespace grainlab
