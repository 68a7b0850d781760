#include "bench/dense_packing.hpp"

#include <cmath>

#include "core/fill.hpp"
#include "core/measure.hpp"

namespace grainlab::bench {

namespace {
constexpr double kRmin = 0.75e-3, kRmax = 1.0e-3;
constexpr double kStart = 0.7;   // radii start at this fraction; RSA places them easily
}  // namespace

double box_width(std::size_t count) { return 0.09 * std::sqrt(double(count) / 5792.0); }

Packing make_dense_packing(const PackingSpec& spec) {
    Packing p;
    p.width = box_width(spec.count);
    p.height = 2.0 * p.width;
    SceneSettings settings;
    settings.local_damping = spec.local_damping;
    p.scene = std::make_unique<Scene>(settings);
    Scene& s = *p.scene;
    Material m;
    m["friction"] = 0.0;   // relax frictionless, as a radius expansion does
    const auto mat = s.add_material(m);
    const double w = p.width, h = p.height;
    const Vec2 corners[] = {{0, 0}, {w, 0}, {w, h}, {0, h}};
    for (int k = 0; k < 4; ++k) {
        WallDef wall;
        wall.a = corners[k];
        wall.b = corners[(k + 1) % 4];
        wall.material = mat;
        const auto id = s.add_wall(wall);
        if (k == 2) p.top_wall = id;
    }
    FillDef f;
    f.xmax = w;
    f.ymax = h;
    f.count = spec.count;
    f.rmin = kStart * kRmin;
    f.rmax = kStart * kRmax;
    f.seed = spec.seed;
    f.material = mat;
    if (spec.clump_delta > 0) f.clump_template = s.add_clump_template(binary_clump_template(spec.clump_delta));
    fill_disks(s, f);
    // Grow to full size in small increments, relaxing in between.
    const int increments = 40;
    const double factor = std::pow(1.0 / kStart, 1.0 / increments);
    for (int k = 0; k < increments; ++k) {
        s.scale_radii(factor);
        s.step(100);
    }
    s.step(3000);
    m["friction"] = spec.friction;
    m["rolling_friction"] = spec.rolling_friction;
    m["rolling_stiffness"] = spec.rolling_stiffness;
    s.set_material(mat, m);
    return p;
}

Packing make_tiled_packing(const Packing& tile, std::size_t count) {
    const Scene& t = *tile.scene;
    const std::size_t per_tile = t.disks().size();
    const auto tiles = (count + per_tile - 1) / per_tile;
    // Columns x rows of w x 2w tiles with the box's aspect 1:2 near: rows = columns.
    const auto cols = static_cast<std::size_t>(std::ceil(std::sqrt(double(tiles))));
    const std::size_t rows = (tiles + cols - 1) / cols;
    // The tile's lid, where it is (a tile stepped under compression has come down).
    const double tile_height = t.walls()[t.wall_index(tile.top_wall)].a.y;
    Packing p;
    p.width = double(cols) * tile.width;
    p.height = double(rows) * tile_height;
    SceneSettings settings = t.settings();
    settings.domain.reset();
    p.scene = std::make_unique<Scene>(settings);
    Scene& s = *p.scene;
    for (const Material& m : t.materials().materials) s.add_material(m);
    const Vec2 corners[] = {{0, 0}, {p.width, 0}, {p.width, p.height}, {0, p.height}};
    for (int k = 0; k < 4; ++k) {
        WallDef wall;
        wall.a = corners[k];
        wall.b = corners[(k + 1) % 4];
        const auto id = s.add_wall(wall);
        if (k == 2) p.top_wall = id;
    }
    for (std::size_t r = 0; r < rows; ++r)
        for (std::size_t c = 0; c < cols; ++c)
            for (const DiskKin& k : t.disks().kin) {
                DiskDef d;
                d.x = k.x + double(c) * tile.width;
                d.y = k.y + double(r) * tile_height;
                d.radius = k.r;
                d.material = k.mat;
                s.add_disk(d);
            }
    s.step(1000);   // settle the seams between tiles (until the pair list lasts as long as in one tile)
    return p;
}

void start_compression(Packing& p, double speed) {
    WallMotion down;
    down.velocity = Vec2{0.0, -speed};
    p.scene->set_wall_motion(p.top_wall, down);
}

}  // namespace grainlab::bench
