#include "scenes.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "core/fill.hpp"
#include "core/random.hpp"

namespace grainlab::testing {

std::vector<DiskDef> lattice_disks(const LatticeDef& def) {
    Random rng(def.seed);
    std::vector<DiskDef> out;
    out.reserve(def.nx * def.ny);
    const double row_height = def.spacing * std::sqrt(3.0) / 2.0;
    for (std::size_t j = 0; j < def.ny; ++j) {
        for (std::size_t i = 0; i < def.nx; ++i) {
            DiskDef d;
            d.x = def.origin.x + def.spacing * (double(i) + 0.5 * double(j % 2));
            d.y = def.origin.y + row_height * double(j);
            d.x += def.jitter * def.spacing * rng.uniform(-1.0, 1.0);
            d.y += def.jitter * def.spacing * rng.uniform(-1.0, 1.0);
            d.radius = 0.5 * def.spacing * (1.0 + def.overlap * rng.uniform());
            d.vx = def.drift.x + def.speed * rng.uniform(-1.0, 1.0);
            d.vy = def.drift.y + def.speed * rng.uniform(-1.0, 1.0);
            d.omega = def.spin * rng.uniform(-1.0, 1.0);
            d.material = def.material;
            out.push_back(d);
        }
    }
    return out;
}

Rect outline(const std::vector<DiskDef>& disks) {
    Rect r{INFINITY, INFINITY, -INFINITY, -INFINITY};
    for (const DiskDef& d : disks) {
        r.xmin = std::min(r.xmin, d.x - d.radius);
        r.ymin = std::min(r.ymin, d.y - d.radius);
        r.xmax = std::max(r.xmax, d.x + d.radius);
        r.ymax = std::max(r.ymax, d.y + d.radius);
    }
    return r;
}

Rect shrunk(const Rect& box, double d) { return {box.xmin + d, box.ymin + d, box.xmax - d, box.ymax - d}; }

std::vector<WallDef> box_walls(const Rect& box, double ext, std::uint32_t material) {
    std::vector<WallDef> w(4);
    w[0].a = {box.xmin, box.ymin - ext};
    w[0].b = {box.xmin, box.ymax + ext};
    w[1].a = {box.xmax, box.ymax + ext};
    w[1].b = {box.xmax, box.ymin - ext};
    w[2].a = {box.xmax + ext, box.ymin};
    w[2].b = {box.xmin - ext, box.ymin};
    w[3].a = {box.xmin - ext, box.ymax};
    w[3].b = {box.xmax + ext, box.ymax};
    for (WallDef& d : w) d.material = material;
    return w;
}

Scene build_scene(const SceneSettings& settings, const std::vector<Material>& materials,
                  const std::vector<DiskDef>& disks, const std::vector<WallDef>& walls) {
    Scene s(settings);
    for (const Material& m : materials) s.add_material(m);
    for (const DiskDef& d : disks) s.add_disk(d);
    for (const WallDef& w : walls) s.add_wall(w);
    return s;
}

Scene gas_box(const SceneSettings& settings, const Material& disk, const Material& wall, std::size_t count,
              double speed, std::uint64_t seed) {
    Scene s(settings);
    s.add_material(disk);
    s.add_material(wall);
    const double rmin = 0.8e-3, rmax = 1.0e-3;
    const double mean_area = kPi * (rmin * rmin + rmin * rmax + rmax * rmax) / 3.0;
    const double side = std::sqrt(double(count) * mean_area / 0.4);
    for (const WallDef& w : box_walls({0.0, 0.0, side, side}, rmax, 1)) s.add_wall(w);
    FillDef f;
    f.xmin = 0.0, f.ymin = 0.0, f.xmax = side, f.ymax = side;
    f.count = count, f.rmin = rmin, f.rmax = rmax, f.seed = seed, f.material = 0;
    fill_disks(s, f);
    Random rng(seed + 1);
    for (std::size_t row = 0; row < s.disks().size(); ++row) {
        const double vx = speed * rng.uniform(-1.0, 1.0);
        const double vy = speed * rng.uniform(-1.0, 1.0);
        s.set_velocity(s.disks().id[row], {vx, vy});
    }
    return s;
}

Vec2 rotated(Vec2 p, Vec2 centre, double angle) {
    return centre + rotate(p - centre, std::cos(angle), std::sin(angle));
}

DiskDef rotated(const DiskDef& d, Vec2 centre, double angle) {
    DiskDef r = d;
    const Vec2 p = rotated(Vec2{d.x, d.y}, centre, angle);
    const Vec2 v = rotate({d.vx, d.vy}, std::cos(angle), std::sin(angle));
    r.x = p.x, r.y = p.y, r.vx = v.x, r.vy = v.y;
    return r;
}

WallDef rotated(const WallDef& w, Vec2 centre, double angle) {
    WallDef r = w;
    r.a = rotated(w.a, centre, angle);
    r.b = rotated(w.b, centre, angle);
    r.velocity = rotate(w.velocity, std::cos(angle), std::sin(angle));
    if (w.pivot) r.pivot = rotated(*w.pivot, centre, angle);
    return r;
}

std::vector<RefContact> brute_force_contacts(const Scene& scene) {
    const DiskStore& d = scene.disks();
    const auto& mats = scene.materials().materials;
    std::vector<RefContact> out;
    for (std::size_t i = 0; i < d.size(); ++i) {
        const DiskKin& a = d.kin[i];
        for (std::size_t j = i + 1; j < d.size(); ++j) {
            const DiskKin& b = d.kin[j];
            const double dx = b.x - a.x, dy = b.y - a.y;
            const double dist = std::hypot(dx, dy);
            const double overlap = a.r + b.r - dist;
            if (overlap <= 0) continue;
            std::uint32_t ia = d.id[i], ib = d.id[j];
            Vec2 n{dx / dist, dy / dist};
            if (ib < ia) std::swap(ia, ib), n = -1.0 * n;
            out.push_back({ia, ib, overlap, n, series_k(mats[a.mat]["kn"], mats[b.mat]["kn"])});
        }
        for (const Wall& w : scene.walls()) {
            // Closest point of the segment, by projection clamped to [0, 1].
            const Vec2 ab = w.b - w.a, p{a.x, a.y};
            const double s = std::clamp(dot(p - w.a, ab) / dot(ab, ab), 0.0, 1.0);
            const Vec2 q = w.a + s * ab;
            const double dist = norm(q - p);
            if (dist >= a.r) continue;
            out.push_back({d.id[i], -1 - std::int64_t(w.id), a.r - dist, (1.0 / dist) * (q - p),
                           series_k(mats[a.mat]["kn"], mats[w.mat]["kn"])});
        }
    }
    return out;
}

std::vector<Vec2> reference_normal_loads(const Scene& scene, const std::vector<RefContact>& contacts,
                                         std::vector<double>* magnitude) {
    std::vector<Vec2> f(scene.disks().size());
    if (magnitude) magnitude->assign(f.size(), 0.0);
    for (const RefContact& c : contacts) {
        const double fn = c.kn * c.overlap;
        const std::size_t ra = scene.disk_row(c.a);
        f[ra] = f[ra] - fn * c.normal;   // pushes a away from b
        if (magnitude) (*magnitude)[ra] += fn;
        if (c.b >= 0) {
            const std::size_t rb = scene.disk_row(static_cast<std::uint32_t>(c.b));
            f[rb] = f[rb] + fn * c.normal;
            if (magnitude) (*magnitude)[rb] += fn;
        }
    }
    return f;
}

std::vector<Vec2> engine_loads(const Scene& scene, std::vector<Vec2>* wall_forces) {
    Scene probe = scene;
    for (std::size_t row = 0; row < probe.disks().size(); ++row) {
        if (probe.disks().clump[row] != kNoClump) continue;
        probe.set_velocity(probe.disks().id[row], {0.0, 0.0});
        probe.set_omega(probe.disks().id[row], 0.0);
    }
    for (std::uint32_t id : probe.clumps().id) probe.set_clump_velocity(id, {0.0, 0.0}, 0.0);
    probe.step(1);
    if (wall_forces) {
        wall_forces->clear();
        for (const Wall& w : probe.walls()) wall_forces->push_back(w.force);
    }
    std::vector<Vec2> f(scene.disks().size());
    for (std::size_t k = 0; k < f.size(); ++k) {
        const DiskKin& q = body(probe, scene.disks().id[k]);
        f[k] = (q.m / probe.dt()) * Vec2{q.vx, q.vy};
    }
    return f;
}

BinaryCollision binary_collision(const Material& m1, const Material& m2, double r1, double r2, double v0, double gap,
                                 const SceneSettings& set) {
    const Vec2 n{std::cos(0.4), std::sin(0.4)};
    Scene s(set);
    s.add_material(m1);
    s.add_material(m2);
    DiskDef a, b;
    a.x = 0.1, a.y = -0.2, a.radius = r1, a.material = 0;
    a.vx = 0.5 * v0 * n.x, a.vy = 0.5 * v0 * n.y;
    const Vec2 pb = Vec2{a.x, a.y} + (r1 + r2 + gap) * n;
    b.x = pb.x, b.y = pb.y, b.radius = r2, b.material = 1;
    b.vx = -0.5 * v0 * n.x, b.vy = -0.5 * v0 * n.y;
    const std::uint32_t ia = s.add_disk(a), ib = s.add_disk(b);
    auto overlap = [&] {
        const DiskKin& p = body(s, ia);
        const DiskKin& q = body(s, ib);
        return r1 + r2 - std::hypot(q.x - p.x, q.y - p.y);
    };
    double prev = overlap(), t_prev = s.time(), t_in = -1.0, t_out = -1.0;
    for (int n_step = 0; n_step < 100000 && t_out < 0; ++n_step) {
        s.step();
        const double cur = overlap(), t = s.time();
        if (prev <= 0 && cur > 0) t_in = t_prev + (t - t_prev) * (-prev) / (cur - prev);
        if (prev > 0 && cur <= 0 && t_in >= 0) t_out = t_prev + (t - t_prev) * prev / (prev - cur);
        prev = cur, t_prev = t;
    }
    EXPECT_GE(t_in, 0.0);
    EXPECT_GE(t_out, 0.0);
    s.step(10);   // well separated: velocities are final
    const DiskKin& p = body(s, ia);
    const DiskKin& q = body(s, ib);
    BinaryCollision out;
    out.duration = t_out - t_in;
    out.restitution = -((p.vx - q.vx) * n.x + (p.vy - q.vy) * n.y) / v0;
    out.imbalance = s.energy().imbalance();
    out.viscous = s.energy().viscous_damping;
    return out;
}

Scene disk_between_walls(const Material& material, double r, double overlap, const SceneSettings& set) {
    Scene s(set);
    s.add_material(material);
    DiskDef d;
    d.x = 1e-12, d.radius = r;
    s.add_disk(d);
    WallDef left, right;
    left.a = {-(r - overlap), -1}, left.b = {-(r - overlap), 1};
    right.a = {r - overlap, 1}, right.b = {r - overlap, -1};
    s.add_wall(left);
    s.add_wall(right);
    return s;
}

double largest_excursion(Scene s, int steps) {
    double worst = 0.0;
    for (int k = 0; k < steps; ++k) {
        s.step();
        worst = std::max(worst, std::fabs(s.disks().kin[0].x) / 1e-12);
    }
    return worst;
}

void report(const char* what, double measured, double reference, double tolerance) {
    if (reference != 0.0)
        std::printf("[measured] %s: %.10g vs %.10g (relative deviation %.3g, tolerance %.3g)\n", what, measured,
                    reference, measured / reference - 1.0, tolerance);
    else
        std::printf("[measured] %s: %.10g vs %.10g (tolerance %.3g)\n", what, measured, reference, tolerance);
}

Vec2 linear_momentum(const Scene& scene) {
    Vec2 p;
    for (const DiskKin& q : scene.disks().kin) p = p + q.m * Vec2{q.vx, q.vy};
    return p;
}

double angular_momentum(const Scene& scene, Vec2 about) {
    double l = 0.0;
    for (const DiskKin& q : scene.disks().kin)
        l += q.m * cross(Vec2{q.x, q.y} - about, {q.vx, q.vy}) + 0.5 * q.m * q.r * q.r * q.w;
    return l;
}

}  // namespace grainlab::testing
