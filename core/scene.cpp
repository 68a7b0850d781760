#include "core/scene.hpp"

#include <algorithm>
#include <cmath>

#include "core/effects.hpp"
#include "core/error.hpp"

namespace grainlab {

void validate(const SceneSettings& s, const char* where) {
    require_finite(s.gravity.x, where, "gravity x");
    require_finite(s.gravity.y, where, "gravity y");
    require(s.local_damping >= 0 && s.local_damping < 1, where, "local_damping", "in [0, 1)", s.local_damping);
    require(std::isfinite(s.dt) && s.dt >= 0, where, "dt", ">= 0 (0 = automatic)", s.dt);
    require(s.dt_safety > 0 && s.dt_safety <= 1, where, "dt_safety", "in (0, 1]", s.dt_safety);
    require(std::isfinite(s.skin), where, "skin", "finite", s.skin);
    require(s.threads >= 1 && s.threads <= ThreadTeam::kMaxThreads, where, "threads",
            message("in [1, ", ThreadTeam::kMaxThreads, "]").c_str(), s.threads);
    if (s.domain) {
        const auto& d = *s.domain;
        require(d[2] > d[0], where, "domain xmax", message("> xmin = ", d[0]).c_str(), d[2]);
        require(d[3] > d[1], where, "domain ymax", message("> ymin = ", d[1]).c_str(), d[3]);
    }
}

Scene::Scene(SceneSettings settings) : settings_(settings) { validate(settings_, "scene"); }

void Scene::set_gravity(Vec2 g) {
    require_finite(g.x, "scene:set", "gravity x");
    require_finite(g.y, "scene:set", "gravity y");
    if (settings_.track_energy && energy_started_) {
        // The ledger takes the potential -m g.x at the start of each step and
        // the kinetic energy as 1/2 m v(n-1/2).v(n+1/2), so gravity's work over
        // a step is the trapezoid 1/2 m (g_before + g_after).dx: the potential
        // that changes with g is the one at the middle of the last step,
        // x - 1/2 v dt (the bodies the integrator moves: free disks and clumps).
        Vec2 moment{0.0, 0.0};
        for (std::size_t k = 0; k < disks_.size(); ++k) {
            if (disks_.clump[k] != kNoClump) continue;
            const DiskKin& q = disks_.kin[k];
            moment = moment + q.m * Vec2{q.x - 0.5 * dt_prev_ * q.vx, q.y - 0.5 * dt_prev_ * q.vy};
        }
        for (std::size_t k = 0; k < clumps_.size(); ++k)
            moment = moment + clumps_.mass[k] * (clumps_.pos[k] - (0.5 * dt_prev_) * clumps_.vel[k]);
        const Vec2 change = g - settings_.gravity;
        energy_.boundary_work -= change.x * moment.x + change.y * moment.y;
    }
    settings_.gravity = g;
}

void Scene::set_threads(unsigned threads) {
    SceneSettings s = settings_;
    s.threads = threads;
    validate(s, "threads");
    settings_.threads = threads;
}

std::uint32_t Scene::add_material(const Material& m, const char* where) {
    return static_cast<std::uint32_t>(materials_.add(m, where));
}

std::uint32_t Scene::add_disk(const DiskDef& def) {
    const char* where = "disk";
    require(std::isfinite(def.radius) && def.radius > 0, where, "radius", "> 0", def.radius);
    require_finite(def.x, where, "x");
    require_finite(def.y, where, "y");
    require_finite(def.vx, where, "vx");
    require_finite(def.vy, where, "vy");
    require_finite(def.omega, where, "omega");
    require(def.material < materials_.size(), where, "material", "an existing material", def.material);
    require(def.fixity <= (kFixX | kFixY | kFixRotation), where, "fixity", "a combination of x, y, rotation",
            def.fixity);
    const double mass = materials_.materials[def.material].density * M_PI * def.radius * def.radius;
    const auto id = static_cast<std::uint32_t>(row_of_id_.size());
    DiskKin k{def.x, def.y, def.vx, def.vy, def.omega, def.radius, mass, def.material, def.fixity};
    disks_.push(k, 0.5 * mass * def.radius * def.radius, id);
    row_of_id_.push_back(disks_.size() - 1);
    id_is_clump_.resize(row_of_id_.size(), false);
    // A free disk added after members must move before them: the next rebuild re-sorts.
    if (!clumps_.member_row.empty()) partitioned_ = false;
    dirty_ = true;
    return id;
}

std::uint32_t Scene::add_wall(const WallDef& def) {
    const char* where = "wall";
    require_finite(def.a.x, where, "from x");
    require_finite(def.a.y, where, "from y");
    require_finite(def.b.x, where, "to x");
    require_finite(def.b.y, where, "to y");
    require(norm(def.b - def.a) > 0, where, "length", "> 0", norm(def.b - def.a));
    require(def.material < materials_.size(), where, "material", "an existing material", def.material);
    Wall w;
    w.a = def.a;
    w.b = def.b;
    w.velocity = def.velocity;
    w.omega = def.omega;
    // A wall made moving counts as moving already (its first step as before).
    w.moved_velocity = def.velocity;
    w.moved_omega = def.omega;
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
    std::vector<std::uint32_t> order;
    order.reserve(disks_.size() - 1);
    for (std::size_t k = 0; k < disks_.size(); ++k)
        if (k != row) order.push_back(static_cast<std::uint32_t>(k));
    permute_rows(order);
    row_of_id_[id] = kNoRow;
    if (row < free_disks_) --free_disks_;
    dirty_ = true;
}

std::uint32_t Scene::add_servo(const ServoDef& def) {
    validate(def, "servo");
    Servo s;
    s.def = def;
    for (std::uint32_t id : def.walls) s.wall_index.push_back(wall_index(id));
    if (def.span) s.span_index = std::make_pair(wall_index(def.span->first), wall_index(def.span->second));
    servos_.push_back(std::move(s));
    return static_cast<std::uint32_t>(servos_.size() - 1);
}

const Servo& Scene::servo(std::uint32_t index) const {
    require(index < servos_.size(), "servo", "index", "an existing servo", index);
    return servos_[index];
}

void Scene::set_servo_target(std::uint32_t index, double target) {
    ServoChange c;
    c.target = target;
    change_servo(index, c);
}

void Scene::enable_servo(std::uint32_t index, bool on) {
    ServoChange c;
    c.enabled = on;
    change_servo(index, c);
}

void Scene::change_servo(std::uint32_t index, const ServoChange& change) {
    (void)servo(index);   // checks the index
    Servo& s = servos_[index];
    ServoDef d = s.def;
    if (change.target) d.target = *change.target;
    if (change.alpha) d.alpha = *change.alpha;
    if (change.max_speed) d.max_speed = *change.max_speed;
    if (change.tolerance) d.tolerance = *change.tolerance;
    if (change.hold) d.hold = *change.hold;
    if (change.mean) d.mean = *change.mean;
    validate(d, "servo:set");
    s.def = d;
    if (change.enabled) s.enabled = *change.enabled;
    // A new target or law: convergence must be shown again from here.
    s.steps_within = 0;
    s.max_error = 0.0;
}

void Scene::set_time_step(double dt, double safety) {
    SceneSettings s = settings_;
    s.dt = dt;
    s.dt_safety = safety;
    validate(s, "scene:set");
    settings_.dt = dt;
    settings_.dt_safety = safety;
    if (dt > 0) {
        dt_ = dt;
    } else {
        // Back to automatic: the next step's rebuild computes the bound
        // (and shrinks the step at once if the fixed one was above it).
        dirty_ = true;
    }
}

std::uint32_t Scene::add_shear_cell(const ShearCellDef& def) {
    // Every cell sets its walls' velocities each step, held or running: a
    // second cell on a wall would fight the first (e.g. the consolidation's
    // levelling cell, which simple_shear.start{cell =} shears on with).
    for (const ShearCell& other : shear_cells_)
        for (std::uint32_t id : {def.bottom, def.right, def.top, def.left})
            for (std::uint32_t taken : {other.def.bottom, other.def.right, other.def.top, other.def.left})
                require(id != taken, "shear cell", "walls", "walls of no other shear cell (restart that cell instead); wall id",
                        id);
    shear_cells_.push_back(make_shear_cell(def, walls_, wall_index(def.bottom), wall_index(def.right),
                                           wall_index(def.top), wall_index(def.left)));
    return static_cast<std::uint32_t>(shear_cells_.size() - 1);
}

const ShearCell& Scene::shear_cell(std::uint32_t index) const {
    require(index < shear_cells_.size(), "shear cell", "index", "an existing shear cell", index);
    return shear_cells_[index];
}

void Scene::set_shear_rate(std::uint32_t index, double omega) {
    require_finite(omega, "cell:set_omega", "omega");
    (void)shear_cell(index);
    shear_cells_[index].def.omega = omega;
}

void Scene::hold_shear_cell(std::uint32_t index, bool hold) {
    (void)shear_cell(index);
    shear_cells_[index].running = !hold;
}

void Scene::restart_shear_cell(std::uint32_t index, double omega, double ramp_time) {
    (void)shear_cell(index);
    grainlab::restart_shear_cell(shear_cells_[index], omega, ramp_time);
}

double Scene::solid_area() const {
    double a = 0.0;
    for (std::size_t k = 0; k < disks_.size(); ++k)
        if (disks_.clump[k] == kNoClump) a += M_PI * disks_.kin[k].r * disks_.kin[k].r;
    for (std::size_t c = 0; c < clumps_.size(); ++c)
        a += templates_[clumps_.tmpl[c]].area * clumps_.scale[c] * clumps_.scale[c];
    return a;
}

std::uint32_t Scene::add_clump_template(ClumpTemplate t) {
    require(!t.members.empty() && t.area > 0, "clump template", "members", "at least one disk", t.members.size());
    templates_.push_back(std::move(t));
    return static_cast<std::uint32_t>(templates_.size() - 1);
}

std::uint32_t Scene::add_clump(const ClumpDef& def) {
    const char* where = "clump";
    require(def.tmpl < templates_.size(), where, "template", "an existing clump template", def.tmpl);
    require(std::isfinite(def.radius) && def.radius > 0, where, "radius", "> 0", def.radius);
    require_finite(def.x, where, "x");
    require_finite(def.y, where, "y");
    require_finite(def.angle, where, "angle");
    require_finite(def.vx, where, "vx");
    require_finite(def.vy, where, "vy");
    require_finite(def.omega, where, "omega");
    require(def.material < materials_.size(), where, "material", "an existing material", def.material);
    require(def.fixity <= (kFixX | kFixY | kFixRotation), where, "fixity", "a combination of x, y, rotation",
            def.fixity);
    const ClumpTemplate& t = templates_[def.tmpl];
    const double scale = def.radius / t.equal_area_radius;
    const double density = materials_.materials[def.material].density;
    const double mass = density * t.area * scale * scale;
    const double inertia = density * t.polar_moment * scale * scale * scale * scale;
    const auto id = static_cast<std::uint32_t>(row_of_id_.size());
    const std::size_t c = clumps_.size();
    ClumpStore& cs = clumps_;
    cs.id.push_back(id);
    cs.tmpl.push_back(def.tmpl);
    cs.fixity.push_back(def.fixity);
    cs.scale.push_back(scale);
    cs.pos.push_back({def.x, def.y});
    cs.vel.push_back({def.vx, def.vy});
    cs.angle.push_back(def.angle);
    cs.rot.push_back({std::cos(def.angle), std::sin(def.angle)});
    cs.w.push_back(def.omega);
    cs.mass.push_back(mass);
    cs.inertia.push_back(inertia);
    cs.inv_mass.push_back(1.0 / mass);
    cs.inv_inertia.push_back(1.0 / inertia);
    // Once a load is applied (disks_.applied is then in use) every clump needs a
    // row, including those added later: the table may have been sized 0 when
    // the first load went on a disk, and the integrator reads it for each clump.
    if (!cs.applied.empty() || !disks_.applied.empty()) cs.applied.resize(cs.id.size());
    if (cs.first.empty()) cs.first.push_back(0);
    for (const MemberDisk& m : t.members) {
        cs.member_row.push_back(static_cast<std::uint32_t>(disks_.size()));
        cs.member_offset.push_back(scale * m.offset);
        // Members carry the clump's mass (for the dashpot's effective mass) and fixity.
        DiskKin k{0, 0, 0, 0, 0, scale * m.radius, mass, def.material, def.fixity};
        disks_.push(k, inertia, id, static_cast<std::uint32_t>(c));
    }
    cs.first.push_back(static_cast<std::uint32_t>(cs.member_row.size()));
    place_members(c);
    for (std::uint32_t m = cs.first[c]; m < cs.first[c + 1]; ++m) {
        const DiskKin& k = disks_.kin[cs.member_row[m]];
        disks_.origin[cs.member_row[m]] = disks_.ref[cs.member_row[m]] = {k.x, k.y};
    }
    row_of_id_.push_back(c);
    id_is_clump_.resize(row_of_id_.size(), false);
    id_is_clump_[id] = true;
    dirty_ = true;
    return id;
}

void Scene::place_members(std::size_t c) {
    ClumpStore& cs = clumps_;
    for (std::uint32_t m = cs.first[c]; m < cs.first[c + 1]; ++m) {
        const Vec2 arm = rotate(cs.member_offset[m], cs.rot[c].x, cs.rot[c].y);
        DiskKin& d = disks_.kin[cs.member_row[m]];
        d.x = cs.pos[c].x + arm.x;
        d.y = cs.pos[c].y + arm.y;
        d.vx = cs.vel[c].x - cs.w[c] * arm.y;
        d.vy = cs.vel[c].y + cs.w[c] * arm.x;
        d.w = cs.w[c];
        disks_.angle[cs.member_row[m]] = cs.angle[c];
    }
}

void Scene::permute_rows(const std::vector<std::uint32_t>& order) {
    std::vector<std::uint32_t> new_row(disks_.size(), kDroppedRow);
    for (std::size_t k = 0; k < order.size(); ++k) new_row[order[k]] = static_cast<std::uint32_t>(k);
    pair_order_ = PairOrder(static_cast<std::uint32_t>(order.size()));
    remap_rows(disk_pairs_, new_row, pair_order_);
    remap_rows(wall_pairs_, new_row, pair_order_);
    grouped_ = false;
    disks_.permute(order);
    for (std::uint32_t& r : clumps_.member_row) r = new_row[r];
    for (std::size_t k = 0; k < disks_.size(); ++k)
        if (disks_.clump[k] == kNoClump) row_of_id_[disks_.id[k]] = k;
}

std::size_t Scene::free_disks() const {
    return disks_.size() - clumps_.member_row.size();
}

bool Scene::has_clump(std::uint32_t id) const {
    return id < row_of_id_.size() && id_is_clump_[id] && row_of_id_[id] != kNoRow;
}

std::size_t Scene::clump_index(std::uint32_t id) const {
    if (id >= row_of_id_.size()) throw InputError(message("no body with id ", id));
    if (!id_is_clump_[id]) throw InputError(message("body ", id, " is a disk, not a clump"));
    return row_of_id_[id];
}

void Scene::set_clump_velocity(std::uint32_t id, Vec2 v, double omega) {
    require_finite(v.x, "clump:set_velocity", "vx");
    require_finite(v.y, "clump:set_velocity", "vy");
    require_finite(omega, "clump:set_velocity", "omega");
    const std::size_t c = clump_index(id);
    clumps_.vel[c] = v;
    clumps_.w[c] = omega;
    place_members(c);
}

bool Scene::has_disk(std::uint32_t id) const {
    return id < row_of_id_.size() && !id_is_clump_[id] && row_of_id_[id] != kNoRow;
}

std::size_t Scene::disk_row(std::uint32_t id) const {
    if (id >= row_of_id_.size()) throw InputError(message("no body with id ", id));
    if (id_is_clump_[id]) throw InputError(message("body ", id, " is a clump, not a disk"));
    if (row_of_id_[id] == kNoRow) throw InputError(message("body ", id, " was removed"));
    return row_of_id_[id];
}

void Scene::set_position(std::uint32_t id, Vec2 p) {
    require_finite(p.x, "disk:set_position", "x");
    require_finite(p.y, "disk:set_position", "y");
    DiskKin& d = disks_.kin[disk_row(id)];
    d.x = p.x;
    d.y = p.y;
    dirty_ = true;
}

void Scene::set_fixity(std::uint32_t id, std::uint32_t fixity) {
    require(fixity <= (kFixX | kFixY | kFixRotation), "disk:fix", "fixity", "a combination of x, y, rotation",
            fixity);
    disks_.kin[disk_row(id)].fixity = fixity;
    // any_fixed_ (the integrator with held degrees of freedom) is refreshed by the rebuild.
    dirty_ = true;
}

void Scene::set_velocity(std::uint32_t id, Vec2 v) {
    DiskKin& d = disks_.kin[disk_row(id)];
    d.vx = v.x;
    d.vy = v.y;
}

void Scene::set_omega(std::uint32_t id, double w) { disks_.kin[disk_row(id)].w = w; }

void Scene::set_applied_load(std::uint32_t id, Vec2 force, double torque) {
    require_finite(force.x, "disk:apply", "fx");
    require_finite(force.y, "disk:apply", "fy");
    require_finite(torque, "disk:apply", "torque");
    if (disks_.applied.empty()) disks_.applied.assign(disks_.size(), Load{});
    if (clumps_.applied.empty()) clumps_.applied.assign(clumps_.size(), Load{});
    if (has_clump(id))
        clumps_.applied[clump_index(id)] = {force.x, force.y, torque};
    else
        disks_.applied[disk_row(id)] = {force.x, force.y, torque};
}

std::size_t Scene::wall_index(std::uint32_t id) const {
    for (std::size_t k = 0; k < walls_.size(); ++k)
        if (walls_[k].id == id) return k;
    throw InputError(message("no wall with id ", id));
}

const Wall& Scene::wall(std::uint32_t id) const { return walls_[wall_index(id)]; }

void Scene::set_wall_motion(std::uint32_t id, const WallMotion& motion) {
    const char* where = "wall motion";
    if (motion.velocity) {
        require_finite(motion.velocity->x, where, "vx");
        require_finite(motion.velocity->y, where, "vy");
    }
    if (motion.omega) require_finite(*motion.omega, where, "omega");
    if (motion.pivot) {
        require_finite(motion.pivot->x, where, "pivot x");
        require_finite(motion.pivot->y, where, "pivot y");
    }
    Wall& w = walls_[wall_index(id)];
    if (motion.velocity) w.velocity = *motion.velocity;
    if (motion.omega) w.omega = *motion.omega;
    if (motion.pivot) w.pivot = *motion.pivot;
}

void Scene::scale_radii(double factor) {
    require(std::isfinite(factor) && factor > 0, "scene:scale_radii", "factor", "> 0", factor);
    // A clump grows about its centroid: offsets and radii by f (mass by f^2,
    // inertia by f^4: refresh_mass_properties).
    for (std::size_t c = 0; c < clumps_.size(); ++c) {
        clumps_.scale[c] *= factor;
        for (std::uint32_t m = clumps_.first[c]; m < clumps_.first[c + 1]; ++m) {
            clumps_.member_offset[m] = factor * clumps_.member_offset[m];
            disks_.kin[clumps_.member_row[m]].r *= factor;
        }
    }
    for (std::size_t k = 0; k < disks_.size(); ++k)
        if (disks_.clump[k] == kNoClump) disks_.kin[k].r *= factor;
    refresh_mass_properties();
    for (std::size_t c = 0; c < clumps_.size(); ++c) place_members(c);
    dirty_ = true;
}

void Scene::refresh_mass_properties() {
    grouped_ = false;   // the pairs' cached dashpots (bound_groups) follow the masses
    for (std::size_t c = 0; c < clumps_.size(); ++c) {
        const ClumpTemplate& t = templates_[clumps_.tmpl[c]];
        const double density = materials_.materials[disks_.kin[clumps_.member_row[clumps_.first[c]]].mat].density;
        const double s = clumps_.scale[c];
        clumps_.mass[c] = density * t.area * s * s;
        clumps_.inertia[c] = density * t.polar_moment * s * s * s * s;
        clumps_.inv_mass[c] = 1.0 / clumps_.mass[c];
        clumps_.inv_inertia[c] = 1.0 / clumps_.inertia[c];
        // Members carry the clump's mass (the dashpot's effective mass) and inverses.
        for (std::uint32_t m = clumps_.first[c]; m < clumps_.first[c + 1]; ++m) {
            const std::uint32_t row = clumps_.member_row[m];
            disks_.kin[row].m = clumps_.mass[c];
            disks_.inv_mass[row] = clumps_.inv_mass[c];
            disks_.inv_inertia[row] = clumps_.inv_inertia[c];
        }
    }
    for (std::size_t k = 0; k < disks_.size(); ++k) {
        if (disks_.clump[k] != kNoClump) continue;
        DiskKin& d = disks_.kin[k];
        d.m = materials_.materials[d.mat].density * M_PI * d.r * d.r;
        disks_.inv_mass[k] = 1.0 / d.m;
        disks_.inv_inertia[k] = 2.0 / (d.m * d.r * d.r);
    }
}

void Scene::set_material(std::uint32_t index, const Material& m) {
    require(index < materials_.size(), "scene:set_material", "material", "an existing material", index);
    materials_.replace(index, m);
    refresh_mass_properties();
    if (settings_.dt <= 0) dirty_ = true;
}

void Scene::set_local_damping(double alpha) {
    require(alpha >= 0 && alpha < 1, "scene", "local_damping", "in [0, 1)", alpha);
    // Local damping scales the forces by up to 1 + alpha, and the
    // automatic step with it (core/time_step.hpp): choose it again.
    if (alpha != settings_.local_damping && settings_.dt <= 0) dirty_ = true;
    settings_.local_damping = alpha;
}

void Scene::set_track_energy(bool on) {
    if (on && !settings_.track_energy) energy_started_ = false;
    settings_.track_energy = on;
}

unsigned Scene::effects() const {
    unsigned e = 0;
    e |= materials_.effects();   // kFriction, kViscous, kRolling
    if (settings_.track_energy) e |= kTrackEnergy;
    if (settings_.local_damping > 0) e |= kLocalDamping;
    if (settings_.gravity.x != 0 || settings_.gravity.y != 0) e |= kGravity;
    if (any_fixed_) e |= kFixity;
    if (!disks_.applied.empty()) e |= kAppliedLoad;
    return e;
}

ContactCounts Scene::contact_counts() const {
    ContactCounts n;
    for (const DiskPair& p : disk_pairs_.pairs) n.disk_disk += probe(disks_.kin[p.i], disks_.kin[p.j]).touching();
    for (const WallPair& p : wall_pairs_.pairs) n.disk_wall += probe(disks_.kin[p.disk], walls_, p.wall).touching();
    return n;
}

std::vector<ContactInfo> Scene::contacts() const {
    std::vector<ContactInfo> out;
    out.reserve(disk_pairs_.size() + wall_pairs_.size());
    for_each_contact([&out](const ContactInfo& c) { out.push_back(c); });
    return out;
}

}  // namespace grainlab
