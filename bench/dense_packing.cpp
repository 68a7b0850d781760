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
    m.friction = 0.0;   // relax frictionless, as a radius expansion does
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
    m.friction = spec.friction;
    m.rolling_friction = spec.rolling_friction;
    m.rolling_stiffness = spec.rolling_stiffness;
    s.set_material(mat, m);
    return p;
}

void start_compression(Packing& p, double strain_rate) {
    p.scene->wall(p.top_wall).velocity = {0.0, -strain_rate * p.height};
}

}  // namespace grainlab::bench
