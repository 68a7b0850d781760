#include "core/scene.hpp"

#include <algorithm>
#include <cmath>

#include "core/effects.hpp"
#include "core/error.hpp"

namespace grainlab {

void validate(const SceneSettings& s, const char* where) {
    require(std::isfinite(s.gravity.x) && std::isfinite(s.gravity.y), where, "gravity", "finite", s.gravity.y);
    require(s.local_damping >= 0 && s.local_damping < 1, where, "local_damping", "in [0, 1)", s.local_damping);
    require(std::isfinite(s.dt) && s.dt >= 0, where, "dt", ">= 0 (0 = automatic)", s.dt);
    require(s.dt_safety > 0 && s.dt_safety <= 1, where, "dt_safety", "in (0, 1]", s.dt_safety);
    require(std::isfinite(s.skin), where, "skin", "finite", s.skin);
}

Scene::Scene(SceneSettings settings) : settings_(settings) { validate(settings_, "scene"); }

std::uint32_t Scene::add_material(const Material& m) { return static_cast<std::uint32_t>(materials_.add(m)); }

std::uint32_t Scene::add_disk(const DiskDef& def) {
    const char* where = "disk";
    require(std::isfinite(def.radius) && def.radius > 0, where, "radius", "> 0", def.radius);
    require(std::isfinite(def.x) && std::isfinite(def.y), where, "x, y", "finite", def.x);
    require(std::isfinite(def.vx) && std::isfinite(def.vy) && std::isfinite(def.omega), where, "velocity",
            "finite", def.vx);
    require(def.material < materials_.size(), where, "material", "an existing material", def.material);
    require(def.fixity <= (kFixX | kFixY | kFixRotation), where, "fixity", "a combination of x, y, rotation",
            def.fixity);
    const double mass = materials_.materials[def.material].density * M_PI * def.radius * def.radius;
    const auto id = static_cast<std::uint32_t>(row_of_id_.size());
    DiskKin k{def.x, def.y, def.vx, def.vy, def.omega, def.radius, mass, def.material, def.fixity};
    disks_.push(k, 0.5 * mass * def.radius * def.radius, id);
    row_of_id_.push_back(disks_.size() - 1);
    dirty_ = true;
    return id;
}

std::uint32_t Scene::add_wall(const WallDef& def) {
    const char* where = "wall";
    require(std::isfinite(def.a.x) && std::isfinite(def.a.y) && std::isfinite(def.b.x) && std::isfinite(def.b.y),
            where, "end points", "finite", def.a.x);
    require(norm(def.b - def.a) > 0, where, "length", "> 0", norm(def.b - def.a));
    require(def.material < materials_.size(), where, "material", "an existing material", def.material);
    Wall w;
    w.a = def.a;
    w.b = def.b;
    w.velocity = def.velocity;
    w.omega = def.omega;
    w.pivot = def.pivot ? *def.pivot : 0.5 * (def.a + def.b);
    w.mat = def.material;
    w.id = next_wall_id_++;
    w.a_ref = w.a;
    w.b_ref = w.b;
    walls_.push_back(w);
    dirty_ = true;
    return w.id;
}

void Scene::remove_disk(std::uint32_t id) {
    const std::size_t row = disk_row(id);
    const std::size_t last = disks_.size() - 1;
    std::vector<std::uint32_t> new_row(disks_.size());
    for (std::size_t k = 0; k < new_row.size(); ++k) new_row[k] = static_cast<std::uint32_t>(k);
    new_row[row] = kDroppedRow;
    new_row[last] = static_cast<std::uint32_t>(row);
    if (row == last) new_row[row] = kDroppedRow;
    remap_rows(disk_pairs_, new_row);
    remap_rows(wall_pairs_, new_row);
    row_of_id_[disks_.id[last]] = row;
    row_of_id_[id] = kNoRow;
    disks_.erase(row);
    dirty_ = true;
}

bool Scene::has_disk(std::uint32_t id) const { return id < row_of_id_.size() && row_of_id_[id] != kNoRow; }

std::size_t Scene::disk_row(std::uint32_t id) const {
    if (id >= row_of_id_.size()) throw InputError(message("no body with id ", id));
    if (row_of_id_[id] == kNoRow) throw InputError(message("body ", id, " was removed"));
    return row_of_id_[id];
}

DiskStore& Scene::disks_mutable() {
    dirty_ = true;
    return disks_;
}

void Scene::set_velocity(std::uint32_t id, Vec2 v) {
    DiskKin& d = disks_.kin[disk_row(id)];
    d.vx = v.x;
    d.vy = v.y;
}

void Scene::set_omega(std::uint32_t id, double w) { disks_.kin[disk_row(id)].w = w; }

void Scene::set_applied_load(std::uint32_t id, Vec2 force, double torque) {
    require(std::isfinite(force.x) && std::isfinite(force.y) && std::isfinite(torque), "disk:apply", "load",
            "finite", torque);
    const std::size_t row = disk_row(id);
    if (disks_.applied.empty()) disks_.applied.assign(disks_.size(), Load{});
    disks_.applied[row] = {force.x, force.y, torque};
}

std::size_t Scene::wall_index(std::uint32_t id) const {
    for (std::size_t k = 0; k < walls_.size(); ++k)
        if (walls_[k].id == id) return k;
    throw InputError(message("no wall with id ", id));
}

Wall& Scene::wall(std::uint32_t id) { return walls_[wall_index(id)]; }

void Scene::scale_radii(double factor) {
    require(std::isfinite(factor) && factor > 0, "scene:scale_radii", "factor", "> 0", factor);
    for (std::size_t k = 0; k < disks_.size(); ++k) {
        DiskKin& d = disks_.kin[k];
        d.r *= factor;
        d.m = materials_.materials[d.mat].density * M_PI * d.r * d.r;
        disks_.inv_mass[k] = 1.0 / d.m;
        disks_.inv_inertia[k] = 2.0 / (d.m * d.r * d.r);
    }
    dirty_ = true;
}

void Scene::set_material(std::uint32_t index, const Material& m) {
    require(index < materials_.size(), "scene:set_material", "material", "an existing material", index);
    materials_.replace(index, m);
    // Densities may have changed: masses follow.
    scale_radii(1.0);
}

void Scene::set_local_damping(double alpha) {
    require(alpha >= 0 && alpha < 1, "scene", "local_damping", "in [0, 1)", alpha);
    settings_.local_damping = alpha;
}

void Scene::set_track_energy(bool on) {
    if (on && !settings_.track_energy) energy_started_ = false;
    settings_.track_energy = on;
}

unsigned Scene::effects() const {
    unsigned e = 0;
    if (materials_.any_friction()) e |= kFriction;
    if (materials_.any_viscous()) e |= kViscous;
    if (materials_.any_rolling()) e |= kRolling;
    if (settings_.track_energy) e |= kTrackEnergy;
    if (settings_.local_damping > 0) e |= kLocalDamping;
    if (settings_.gravity.x != 0 || settings_.gravity.y != 0) e |= kGravity;
    if (any_fixed_) e |= kFixity;
    if (!disks_.applied.empty()) e |= kAppliedLoad;
    return e;
}

std::size_t Scene::contact_count() const {
    std::size_t n = 0;
    for (const DiskPair& p : disk_pairs_.pairs) {
        const DiskKin& a = disks_.kin[p.i];
        const DiskKin& b = disks_.kin[p.j];
        const double dx = b.x - a.x, dy = b.y - a.y, r = a.r + b.r;
        n += dx * dx + dy * dy < r * r;
    }
    for (const WallPair& p : wall_pairs_.pairs) {
        const DiskKin& d = disks_.kin[p.disk];
        const Vec2 q = closest_on_segment(walls_[p.wall].a, walls_[p.wall].b, {d.x, d.y});
        n += dot(q - Vec2{d.x, d.y}, q - Vec2{d.x, d.y}) < d.r * d.r;
    }
    return n;
}

std::vector<ContactInfo> Scene::contacts() const {
    std::vector<ContactInfo> out;
    for (std::size_t k = 0; k < disk_pairs_.size(); ++k) {
        const DiskPair& p = disk_pairs_.pairs[k];
        const DiskKin& a = disks_.kin[p.i];
        const DiskKin& b = disks_.kin[p.j];
        const Vec2 ca{a.x, a.y}, cb{b.x, b.y};
        const double d = norm(cb - ca), overlap = a.r + b.r - d;
        if (overlap <= 0) continue;
        const Vec2 n = (1.0 / d) * (cb - ca);
        const double kn = materials_.pair(a.mat, b.mat).kn;
        out.push_back({disks_.id[p.i], disks_.id[p.j], ca + (a.r - 0.5 * overlap) * n, n, ca, cb, kn * overlap,
                       disk_pairs_.shear.empty() ? 0.0 : disk_pairs_.shear[k]});
    }
    for (std::size_t k = 0; k < wall_pairs_.size(); ++k) {
        const WallPair& p = wall_pairs_.pairs[k];
        const DiskKin& a = disks_.kin[p.disk];
        const Wall& w = walls_[p.wall];
        const Vec2 ca{a.x, a.y};
        const Vec2 q = closest_on_segment(w.a, w.b, ca);
        const double d = norm(q - ca), overlap = a.r - d;
        if (overlap <= 0 || d <= 0) continue;
        const Vec2 n = (1.0 / d) * (q - ca);
        const double kn = materials_.pair(a.mat, w.mat).kn;
        out.push_back({disks_.id[p.disk], -1 - std::int64_t(w.id), ca + (a.r - 0.5 * overlap) * n, n, ca, q,
                       kn * overlap, wall_pairs_.shear.empty() ? 0.0 : wall_pairs_.shear[k]});
    }
    return out;
}

}  // namespace grainlab
