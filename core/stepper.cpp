// The step pipeline, in its fixed order:
//   contact laws (disk-disk, disk-wall; loads onto disks and walls)
//   -> integration (leapfrog, with the scene's damping and gravity)
//   -> servos (wall velocities from the measured stresses) -> wall kinematics
//   -> energy ledger -> pair-list check (rebuild, time step).
// Kernels are picked once per call of step() for the scene's effect set.
#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/contact_kernels.hpp"
#include "core/effects.hpp"
#include "core/error.hpp"
#include "core/integrator.hpp"
#include "core/scene.hpp"

namespace grainlab {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point& t) {
    const auto now = Clock::now();
    const double s = std::chrono::duration<double>(now - t).count();
    t = now;
    return s;
}

double mean_radius(const DiskStore& disks) {
    double sum = 0.0;
    for (const DiskKin& d : disks.kin) sum += d.r;
    return disks.size() ? sum / double(disks.size()) : 0.0;
}

}  // namespace

// Disks drift apart in memory as they move; every this many rebuilds they are
// stored again in grid-cell order so that a pair's two ends share cache lines.
constexpr std::uint64_t kSortEvery = 20;

// Also restores the partition: free disks first, clump members after them.
void Scene::sort_by_cell() {
    std::vector<std::uint32_t> order = broad_.spatial_order(disks_, skin_);
    std::stable_partition(order.begin(), order.end(), [this](std::uint32_t r) { return disks_.clump[r] == kNoClump; });
    permute_rows(order);
    free_disks_ = free_disks();
    partitioned_ = true;
}

void Scene::report_bad_state() const {
    for (std::size_t k = 0; k < disks_.size(); ++k) {
        const DiskKin& d = disks_.kin[k];
        if (!std::isfinite(d.x) || !std::isfinite(d.y) || !std::isfinite(d.vx) || !std::isfinite(d.vy) ||
            !std::isfinite(d.w))
            throw RunError(message("step ", step_count_ + 1, ": body ", disks_.id[k],
                                   " has a non-finite state: position (", d.x, ", ", d.y, "), velocity (", d.vx, ", ",
                                   d.vy, "), omega ", d.w, "; time step ", dt_, " s, critical bound ",
                                   critical_step(disks_, clumps_, walls_, materials_, disk_pairs_, wall_pairs_)
                                       .critical_dt,
                                   " s"));
    }
    throw RunError(message("step ", step_count_ + 1, ": a non-finite state (body not found)"));
}

void Scene::check_domain() {
    if (!settings_.domain) {
        double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
        auto grow = [&](double x, double y) {
            x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x), y1 = std::max(y1, y);
        };
        for (const DiskKin& d : disks_.kin) grow(d.x, d.y);
        for (const Wall& w : walls_) grow(w.a.x, w.a.y), grow(w.b.x, w.b.y);
        if (!(x1 >= x0) || !(y1 >= y0)) return;   // nothing in the scene yet (or not finite: the broad phase says so)
        const double margin = 1000.0 * std::max(x1 - x0, y1 - y0) + 10.0;
        if (!std::isfinite(margin)) return;
        settings_.domain = std::array<double, 4>{x0 - margin, y0 - margin, x1 + margin, y1 + margin};
        return;
    }
    const auto& box = *settings_.domain;
    for (std::size_t k = 0; k < disks_.size(); ++k) {
        const DiskKin& d = disks_.kin[k];
        if (d.x < box[0] || d.x > box[2] || d.y < box[1] || d.y > box[3])
            throw RunError(message("step ", step_count_, ": body ", disks_.id[k], " left the domain at (", d.x, ", ",
                                   d.y, "), velocity (", d.vx, ", ", d.vy, "); domain [", box[0], ", ", box[2],
                                   "] x [", box[1], ", ", box[3], "]"));
    }
}

void Scene::rebuild() {
    check_domain();
    auto t = Clock::now();
    if (skin_ <= 0.0) skin_ = settings_.skin > 0 ? settings_.skin : 0.2 * mean_radius(disks_);
    if (times_.rebuilds % kSortEvery == 0 || !partitioned_) sort_by_cell();
    free_disks_ = free_disks();
    broad_.build(disks_, walls_, skin_, fresh_disk_pairs_, fresh_wall_pairs_);
    merge_state(disk_pairs_, fresh_disk_pairs_);
    merge_state(wall_pairs_, fresh_wall_pairs_);
    for (std::size_t k = 0; k < disks_.size(); ++k) disks_.ref[k] = {disks_.kin[k].x, disks_.kin[k].y};
    for (Wall& w : walls_) w.a_ref = w.a, w.b_ref = w.b;
    any_fixed_ = std::any_of(disks_.kin.begin(), disks_.kin.end(), [](const DiskKin& d) { return d.fixity != 0; });
    dirty_ = false;
    ++times_.rebuilds;
    choose_step();
    times_.broad_phase += seconds_since(t);
}

void Scene::choose_step() {
    if (settings_.dt > 0) {
        dt_ = settings_.dt;
    } else {
        const double target = settings_.dt_safety * critical_step(disks_, clumps_, walls_, materials_, disk_pairs_,
                                                                  wall_pairs_).critical_dt;
        // Shrink at once (stability); grow only past 10% so the step does not jitter.
        if (dt_ == 0.0 || target < dt_ || target > 1.1 * dt_) dt_ = std::isfinite(target) ? target : dt_;
        if (dt_ == 0.0) dt_ = 1e-6;   // no disk at all: nothing limits the step
    }
    if (dt_prev_ == 0.0) dt_prev_ = dt_;
}

StepBound Scene::step_bound() {
    if (dirty_) rebuild();
    return critical_step(disks_, clumps_, walls_, materials_, disk_pairs_, wall_pairs_);
}

bool Scene::needs_rebuild(double max_disk_d2) const {
    const double half = 0.5 * skin_;
    if (max_disk_d2 > half * half) return true;
    double wall_d2 = 0.0;
    for (const Wall& w : walls_) {
        wall_d2 = std::max(wall_d2, dot(w.a - w.a_ref, w.a - w.a_ref));
        wall_d2 = std::max(wall_d2, dot(w.b - w.b_ref, w.b - w.b_ref));
    }
    // A disk and a wall may close the gap from both sides.
    return std::sqrt(max_disk_d2) + std::sqrt(wall_d2) > skin_;
}

void Scene::advance_walls(EnergyStep& e) {
    for (Wall& w : walls_) {
        // The bodies push the wall with (force, moment); the wall does the opposite work on them.
        // Trapezoid rule, the one under which leapfrog conserves kinetic + elastic energy: a step's
        // work is the mean of the forces at its two ends times the wall's displacement, so this
        // step's force is booked with the mean of the last displacement and this one. (The force
        // times this step's displacement alone missed sum (F_n+1 - F_n).dx_n / 2: only end terms
        // for a wall at constant velocity, but 3% of the work of a servo wall, which brakes as its
        // force grows, in tests/core/test_hard_cases.cpp, case 6.)
        const Vec2 shift = dt_ * w.velocity;
        const double turn = dt_ * w.omega;
        e.wall_work -= dot(w.force, 0.5 * (w.last_shift + shift)) + w.moment * 0.5 * (w.last_turn + turn);
        w.last_shift = shift;
        w.last_turn = turn;
        if (w.moving()) w.advance(dt_);
    }
}

void Scene::step(std::uint64_t n) {
    if (n == 0) return;
    if (dirty_) rebuild();
    const unsigned fx = effects();
    const DiskContactFn disk_kernel = disk_contact_kernel(fx);
    const WallContactFn wall_kernel = wall_contact_kernel(fx);
    const IntegrateFn integrate_disks = disk_integrator(fx);
    const IntegrateFn integrate_clumps = clumps_.size() ? clump_integrator(fx) : nullptr;
    const bool track = has(fx, kTrackEnergy);
    for (std::uint64_t s = 0; s < n; ++s) {
        auto t = Clock::now();
        EnergyStep e;
        for (Wall& w : walls_) w.force = {}, w.moment = 0.0, w.contacts = 0, w.contact_stiffness = 0.0;
        const ContactArgs base{disks_.kin.data(), disks_.load.data(), materials_.pairs.data(),
                               static_cast<unsigned>(materials_.size()), dt_, &e};
        disk_kernel(DiskContactArgs{base, &disk_pairs_});
        wall_kernel(WallContactArgs{base, &wall_pairs_, &walls_});
        times_.contacts += seconds_since(t);

        const IntegratorArgs args{&disks_, free_disks_, &clumps_, settings_.gravity, settings_.local_damping,
                                  0.5 * (dt_prev_ + dt_), dt_, &e};
        double max_d2 = integrate_disks(args);
        if (integrate_clumps) max_d2 = std::max(max_d2, integrate_clumps(args));
        times_.integrate += seconds_since(t);
        if (!servos_.empty()) apply_servos(servos_, walls_, dt_);
        advance_walls(e);
        times_.walls += seconds_since(t);

        if (track) {
            energy_.kinetic = e.kinetic;
            energy_.elastic = e.elastic;
            energy_.gravity_potential = e.gravity_potential;
            if (!energy_started_) {
                // The first tracked step only sets the reference.
                energy_ = EnergyLedger{e.kinetic, e.elastic, e.gravity_potential};
                energy_.initial_stored = energy_.stored();
                energy_started_ = true;
            } else {
                energy_.friction += e.friction;
                energy_.local_damping += e.local_damping;
                energy_.viscous_damping += e.viscous_damping;
                energy_.rolling += e.rolling;
                energy_.wall_work += e.wall_work;
                energy_.boundary_work += e.boundary_work;
            }
        }
        if (!(max_d2 < INFINITY)) report_bad_state();
        ++step_count_;
        time_ += dt_;
        dt_prev_ = dt_;
        if (needs_rebuild(max_d2)) rebuild();
    }
}

}  // namespace grainlab
