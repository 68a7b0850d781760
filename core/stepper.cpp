// The step pipeline, in its fixed order:
//   contact laws (disk-disk, disk-wall; loads onto disks and walls)
//   -> integration (leapfrog, with the scene's damping and gravity)
//   -> servos (wall velocities from the measured stresses) -> shear cells
//   (the walls' coupled motion, core/shear_cell.hpp) -> wall kinematics
//   -> energy ledger -> pair-list check (rebuild, time step).
// Kernels are picked once per call of step() for the scene's effect set.
#include <algorithm>
#include <atomic>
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
    const auto members = std::stable_partition(order.begin(), order.end(),
                                               [this](std::uint32_t r) { return disks_.clump[r] == kNoClump; });
    // Each clump's members in consecutive rows, in member order, where its
    // first member falls in the spatial order: the clump integrator then
    // reads and writes eight binary clumps as two 8-row blocks.
    std::vector<std::uint32_t> grouped;
    grouped.reserve(std::size_t(order.end() - members));
    std::vector<bool> placed(clumps_.size(), false);
    for (auto it = members; it != order.end(); ++it) {
        const std::uint32_t c = disks_.clump[*it];
        if (placed[c]) continue;
        placed[c] = true;
        for (std::uint32_t m = clumps_.first[c]; m < clumps_.first[c + 1]; ++m) grouped.push_back(clumps_.member_row[m]);
    }
    std::copy(grouped.begin(), grouped.end(), members);
    permute_rows(order);
    free_disks_ = free_disks();
    partitioned_ = true;
    sort_clumps_by_rows();
}

// Clumps in the order of their members' rows (the lowest row of each): the
// clump stage then walks the member rows in memory order instead of jumping
// about them (the clumps' creation order is anywhere in space).
void Scene::sort_clumps_by_rows() {
    ClumpStore& c = clumps_;
    std::vector<std::uint32_t> lowest(c.size()), order(c.size());
    for (std::size_t k = 0; k < c.size(); ++k) {
        lowest[k] = kDroppedRow;
        for (std::uint32_t m = c.first[k]; m < c.first[k + 1]; ++m) lowest[k] = std::min(lowest[k], c.member_row[m]);
        order[k] = static_cast<std::uint32_t>(k);
    }
    std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return lowest[a] < lowest[b]; });
    bool sorted = true;
    for (std::size_t k = 0; k < order.size(); ++k) sorted = sorted && order[k] == k;
    if (sorted) return;
    c.permute(order);
    for (std::size_t k = 0; k < c.size(); ++k) {
        row_of_id_[c.id[k]] = k;
        for (std::uint32_t m = c.first[k]; m < c.first[k + 1]; ++m) disks_.clump[c.member_row[m]] = std::uint32_t(k);
    }
}

void Scene::report_bad_state() const {
    for (std::size_t k = 0; k < disks_.size(); ++k) {
        const DiskKin& d = disks_.kin[k];
        if (!std::isfinite(d.x) || !std::isfinite(d.y) || !std::isfinite(d.vx) || !std::isfinite(d.vy) ||
            !std::isfinite(d.w))
            throw RunError(message("step ", step_count_ + 1, ": body ", disks_.id[k],
                                   " has a non-finite state: position (", d.x, ", ", d.y, "), velocity (", d.vx, ", ",
                                   d.vy, "), omega ", d.w, "; time step ", dt_, " s, critical bound ",
                                   compute_bound().critical_dt,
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
    broad_.build(disks_, walls_, skin_, fresh_disk_pairs_, fresh_wall_pairs_, &team_);
    const PairOrder order(static_cast<std::uint32_t>(disks_.size()));
    if (order.rows != pair_order_.rows) {
        // Bodies were added since the last build: the part bounds moved, and
        // the stored lists must be in the new order before the merge.
        std::vector<std::uint32_t> same(disks_.size());
        for (std::size_t k = 0; k < same.size(); ++k) same[k] = static_cast<std::uint32_t>(k);
        remap_rows(disk_pairs_, same, order);
        remap_rows(wall_pairs_, same, order);
        pair_order_ = order;
    }
    order_pairs(fresh_disk_pairs_, order, scratch_disk_pairs_);
    order_pairs(fresh_wall_pairs_, order, scratch_wall_pairs_);
    merge_state(disk_pairs_, fresh_disk_pairs_, order);
    merge_state(wall_pairs_, fresh_wall_pairs_, order);
    bound_groups();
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
        const double target = settings_.dt_safety * compute_bound().critical_dt;
        // Shrink at once (stability); grow only past 10% so the step does not jitter.
        if (dt_ == 0.0 || target < dt_ || target > 1.1 * dt_) dt_ = std::isfinite(target) ? target : dt_;
        if (dt_ == 0.0) dt_ = 1e-6;   // no disk at all: nothing limits the step
    }
    if (dt_prev_ == 0.0) dt_prev_ = dt_;
}

StepBound Scene::step_bound() {
    if (dirty_) rebuild();
    return compute_bound();
}

StepBound Scene::compute_bound() const {
    return critical_step(disks_, clumps_, walls_, materials_, disk_pairs_, wall_pairs_, bound_scratch_,
                         settings_.local_damping, skin_);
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
        w.moved_velocity = w.velocity;
        w.moved_omega = w.omega;
        if (w.moving()) w.advance(dt_);
    }
}

void Scene::bound_groups() {
    pair_order_ = PairOrder(static_cast<std::uint32_t>(disks_.size()));
    disk_groups_ = group_bounds(disk_pairs_.pairs, pair_order_);
    wall_groups_ = group_bounds(wall_pairs_.pairs, pair_order_);
    // The deferred slots: part a's cross pairs at [cross_begin_[a], ...), in
    // pair order; and per receiving part, its slots in slot order.
    std::size_t slots = 0;
    for (unsigned a = 0; a < kParts; ++a) {
        cross_begin_[a] = slots;
        slots += disk_groups_[2 * a + 1] - disk_groups_[2 * a];
    }
    deferred_.resize(slots);
    deferred_to_.resize(slots);
    std::array<std::size_t, kParts + 1> start{};
    auto for_each_slot = [&](auto visit) {
        for (unsigned a = 0; a < kParts; ++a)
            for (std::size_t k = disk_groups_[2 * a]; k < disk_groups_[2 * a + 1]; ++k)
                visit(a, disk_pairs_.pairs[k].j, static_cast<std::uint32_t>(cross_begin_[a] + k - disk_groups_[2 * a]));
    };
    for (unsigned b = 0; b < kParts; ++b) touching_[b] = 1u << b;
    for_each_slot([&](unsigned a, std::uint32_t j, std::uint32_t) {
        ++start[pair_order_.part(j) + 1];
        touching_[pair_order_.part(j)] |= 1u << a;
    });
    for (unsigned b = 0; b < kParts; ++b) start[b + 1] += start[b];
    deferred_into_ = start;
    for_each_slot([&](unsigned, std::uint32_t j, std::uint32_t slot) {
        deferred_to_[start[pair_order_.part(j)]++] = {j, slot};
    });
    // Within a part by row, for its row blocks; each row's loads stay in slot
    // order (the sum apply_deferred forms per row is that of before).
    for (unsigned b = 0; b < kParts; ++b)
        std::stable_sort(deferred_to_.begin() + std::ptrdiff_t(deferred_into_[b]),
                         deferred_to_.begin() + std::ptrdiff_t(deferred_into_[b + 1]),
                         [](const DeferredLoad& x, const DeferredLoad& y) { return x.row < y.row; });
    bound_row_blocks();
    for (auto& loads : wall_loads_) loads.resize(walls_.size());
    cache_dashpot_coefficients();
    grouped_ = true;
}

void Scene::bound_row_blocks() {
    row_blocks_.clear();
    wall_ranges_.clear();
    const std::vector<DiskPair>& dp = disk_pairs_.pairs;
    const std::vector<WallPair>& wp = wall_pairs_.pairs;
    std::vector<std::array<std::size_t, 2>> by_wall;   // the part's wall pairs, per wall: what is left
    for (unsigned a = 0; a < kParts; ++a) {
        part_blocks_[a] = row_blocks_.size();
        by_wall.clear();
        // A part's wall pairs are in (wall, disk) order.
        for (std::size_t k = wall_groups_[a]; k < wall_groups_[a + 1]; ++k)
            if (k == wall_groups_[a] || wp[k].wall != wp[k - 1].wall)
                by_wall.push_back({k, k + 1});
            else
                by_wall.back()[1] = k + 1;
        std::size_t own = disk_groups_[2 * a + 1], deferred = deferred_into_[a];
        const std::uint32_t last = pair_order_.part_begin(a + 1);
        for (std::uint32_t first = pair_order_.part_begin(a), end; first < last; first = end) {
            end = first + std::min(last - first, block_rows_);
            while (own < disk_groups_[2 * a + 2] && dp[own].i < end) ++own;
            while (deferred < deferred_into_[a + 1] && deferred_to_[deferred].row < end) ++deferred;
            for (auto& r : by_wall) {
                const std::size_t from = r[0];
                while (r[0] < r[1] && wp[r[0]].disk < end) ++r[0];
                if (r[0] > from) wall_ranges_.push_back({from, r[0]});
            }
            row_blocks_.push_back({end, own, deferred, wall_ranges_.size()});
        }
    }
    part_blocks_[kParts] = row_blocks_.size();
}

void Scene::cache_dashpot_coefficients() {
    // The linear model's own dashpot c = 2 z sqrt(m_eff k_n), through its
    // stiffness entry (the law in one place), at the kernels' effective mass: a
    // pair's c changes only with its bodies, and the kernels multiply by it
    // instead of taking a square root (and for a disk pair a division) per step.
    disk_pairs_.dashpot_coefficient.clear();
    wall_pairs_.dashpot_coefficient.clear();
    const ContactModel& model = materials_.model();
    if (model.name != std::string("linear") || !has(effects(), kViscous)) return;
    auto coefficient = [&](const DiskKin& d, std::uint32_t other_mat, double m_eff) {
        ContactGeometry g{};
        g.m_eff = m_eff;
        return pair_stiffness(model, materials_.pair(d.mat, other_mat), g).dashpot;
    };
    for (const DiskPair& p : disk_pairs_.pairs) {
        const DiskKin &A = disks_.kin[p.i], &B = disks_.kin[p.j];
        disk_pairs_.dashpot_coefficient.push_back(coefficient(A, B.mat, effective_mass(A, B)));
    }
    for (const WallPair& p : wall_pairs_.pairs) {
        const DiskKin& D = disks_.kin[p.disk];
        wall_pairs_.dashpot_coefficient.push_back(coefficient(D, walls_[p.wall].mat, D.m));
    }
}

namespace {
// The larger of two squared displacements, NaN if either is (std::max drops
// a NaN in its second argument).
double worst(double a, double b) { return (a != a || b != b) ? NAN : std::max(a, b); }

// Bound p of [0, n) cut into kParts ranges.
std::size_t range_bound(std::size_t n, unsigned p) { return (n * p) / kParts; }
}  // namespace

// Two phases of kParts tasks. Phase 0, task a: part a's contacts, its cross
// pairs putting their second body's load into their deferred slots, then block
// by block (row_blocks_) its own pairs and its wall pairs. Phase 1, task b: the
// loads deferred into part b, once every part with a pair that touches part
// b's bodies is done (touching_[b]: b and parts a < b, since a pair belongs to
// its first body's part); then part b's free disks advance, no pair left to
// read them. On one thread, where the other parts in touching_[b] are done when
// task b of phase 0 starts (always, in task order), it does phase 1's work itself, each
// block right behind its pairs while the block's rows are in the cache; its
// phase 1 task has nothing left. Either way every body's load is summed in
// one order: its part's cross pairs, its own pairs in list order, its wall
// pairs, then its deferred loads in slot order; the disks advance in the same
// blocks, and their energies go to a sum of their own. Then the wall loads,
// part by part. Returns the largest squared displacement of a free disk.
double Scene::contact_stage(PartEnergies& e, DiskContactFn disk, DiskContactFn cross, WallContactFn on_walls,
                            IntegrateFn loose) {
    std::atomic<unsigned> contacts_done{0};   // bit a: part a's contacts are done
    std::array<double, kParts> max_d2{};
    PartEnergies advance_energy{};
    std::array<unsigned char, kParts> advanced{};   // part b's disks advanced in its phase 0 task
    // Block m (of part b): its deferred loads, then its free disks advance.
    auto advance_block = [&](unsigned b, std::size_t m) {
        const bool head = m == part_blocks_[b];
        const std::uint32_t first = head ? pair_order_.part_begin(b) : row_blocks_[m - 1].rows_end;
        const std::size_t deferred = head ? deferred_into_[b] : row_blocks_[m - 1].deferred_end;
        apply_deferred(deferred_to_.data() + deferred, deferred_to_.data() + row_blocks_[m].deferred_end,
                       deferred_.data(), disks_.load.data());
        const std::size_t begin = std::min<std::size_t>(first, free_disks_);
        const std::size_t end = std::min<std::size_t>(row_blocks_[m].rows_end, free_disks_);
        if (begin < end)
            max_d2[b] = worst(max_d2[b], loose(IntegratorArgs{&disks_, &clumps_, begin, end, settings_.gravity,
                                                              settings_.local_damping, 0.5 * (dt_prev_ + dt_), dt_,
                                                              &advance_energy[b]}));
    };
    // On one thread only: with more, the parts whose neighbours are not done yet
    // (the first of each thread's block, and more) leave their disks to phase 1,
    // to their own thread, while the others idle (two threads: 9.9 -> 11.5 ns per
    // particle-step at 5792 disks).
    const bool fuse = fused_advance_ && team_.active() == 1;
    // The parts [first, end) of the thread's block that holds part p, in either phase.
    const unsigned threads = team_.active();
    auto block_of = [&](unsigned p) { return ThreadTeam::block_holding(p, kParts, threads); };
    auto job = [&](unsigned task) {
        if (task >= kParts) {
            // Each thread's block of these tasks runs its parts last to first: a part
            // waits for the lower parts it touches, and the lowest parts of a block
            // touch the block before it, whose thread is the last to finish them.
            const auto [first_b, end_b] = block_of(task - kParts);
            const unsigned b = first_b + end_b - 1 - (task - kParts);
            const unsigned needed = touching_[b];
            wait_until([&] { return (contacts_done.load(std::memory_order_acquire) & needed) == needed; });
            if (advanced[b]) return;
            // The part this thread advances next (b - 1, in its block) comes into this
            // core's cache for writing while b advances: its rows that the other
            // thread's cross pairs read this step are shared with that core, and each
            // write would first wait for the line to come back from it; and its
            // deferred loads, which the other thread wrote.
            if (b > first_b) {
                const std::uint32_t first = pair_order_.part_begin(b - 1),
                                    end = std::min<std::uint32_t>(pair_order_.part_begin(b),
                                                                  static_cast<std::uint32_t>(free_disks_));
                for (std::uint32_t r = first; r < end; ++r) __builtin_prefetch(&disks_.kin[r], 1);
                for (std::size_t d = deferred_into_[b - 1]; d < deferred_into_[b]; ++d)
                    __builtin_prefetch(&deferred_[deferred_to_[d].slot], 0);
            }
            for (std::size_t m = part_blocks_[b]; m < part_blocks_[b + 1]; ++m) advance_block(b, m);
            return;
        }
        const unsigned a = task;
        const unsigned others = touching_[a] & ~(1u << a);
        const bool fused = fuse && (contacts_done.load(std::memory_order_acquire) & others) == others;
        const ContactArgs base{disks_.kin.data(), disks_.load.data(), materials_.pairs.data(),
                               static_cast<unsigned>(materials_.size()), dt_, &e[a]};
        const std::size_t cross_begin = disk_groups_[2 * a], own_begin = disk_groups_[2 * a + 1];
        // With more than one thread, the second bodies of the next part's cross
        // pairs (a + 1, in this thread's block) come into this core's cache while
        // a's contacts run: those in the other thread's parts were last written by
        // that core.
        if (threads > 1 && a + 1 < block_of(a)[1])
            for (std::size_t k = disk_groups_[2 * a + 2]; k < disk_groups_[2 * a + 3]; ++k)
                __builtin_prefetch(&disks_.kin[disk_pairs_.pairs[k].j], 0);
        if (own_begin > cross_begin)
            cross(DiskContactArgs{base, &disk_pairs_, cross_begin, own_begin, deferred_.data() + cross_begin_[a]});
        std::vector<WallLoad>& loads = wall_loads_[a];
        std::fill(loads.begin(), loads.end(), WallLoad{});
        std::size_t own = own_begin;
        std::size_t walls = part_blocks_[a] > 0 ? row_blocks_[part_blocks_[a] - 1].walls_end : 0;
        for (std::size_t m = part_blocks_[a]; m < part_blocks_[a + 1]; ++m) {
            const RowBlock& block = row_blocks_[m];
            if (block.own_end > own) disk(DiskContactArgs{base, &disk_pairs_, own, block.own_end, nullptr});
            own = block.own_end;
            for (; walls < block.walls_end; ++walls)
                on_walls(WallContactArgs{base, &wall_pairs_, wall_ranges_[walls][0], wall_ranges_[walls][1], &walls_,
                                         loads.data()});
            if (fused) advance_block(a, m);
        }
        advanced[a] = fused;
        contacts_done.fetch_or(1u << a, std::memory_order_release);
    };
    team_.run(job, 2 * kParts, 2);
    for (std::size_t w = 0; w < walls_.size(); ++w) {
        WallLoad sum;
        for (unsigned a = 0; a < kParts; ++a) {
            const WallLoad& l = wall_loads_[a][w];
            sum.force = sum.force + l.force;
            sum.moment += l.moment;
            sum.contacts += l.contacts;
            sum.contact_stiffness += l.contact_stiffness;
        }
        Wall& wall_w = walls_[w];
        wall_w.force = sum.force;
        wall_w.moment = sum.moment;
        wall_w.contacts = sum.contacts;
        wall_w.contact_stiffness = sum.contact_stiffness;
    }
    for (unsigned b = 0; b < kParts; ++b) e[b] += advance_energy[b];
    double all = 0.0;
    for (double d2 : max_d2) all = worst(all, d2);
    return all;
}

// Part p advances its range of the clumps (once every member's load is in).
double Scene::clump_stage(PartEnergies& e, IntegrateFn rigid) {
    std::array<double, kParts> max_d2{};
    auto job = [&](unsigned p) {
        max_d2[p] = rigid(IntegratorArgs{&disks_, &clumps_, range_bound(clumps_.size(), p),
                                         range_bound(clumps_.size(), p + 1), settings_.gravity,
                                         settings_.local_damping, 0.5 * (dt_prev_ + dt_), dt_, &e[p]});
    };
    team_.run(job, kParts);
    double all = 0.0;
    for (double d2 : max_d2) all = worst(all, d2);
    return all;
}

void Scene::step(std::uint64_t n) {
    if (n == 0) return;
    if (dirty_) rebuild();
    if (!grouped_ || wall_loads_[0].size() != walls_.size()) bound_groups();
    team_.reset(settings_.threads);
    governor_.reset(settings_.threads);
    const unsigned fx = effects();
    const ContactModel& model = materials_.model();
    const DiskContactFn disk_kernel = disk_contact_kernel(model, fx);
    const DiskContactFn cross_kernel = disk_contact_kernel(model, fx, true);
    const WallContactFn wall_kernel = wall_contact_kernel(model, fx);
    const IntegrateFn integrate_disks = disk_integrator(fx);
    const IntegrateFn integrate_clumps = clumps_.size() ? clump_integrator(fx) : nullptr;
    const bool track = has(fx, kTrackEnergy);
    for (std::uint64_t s = 0; s < n; ++s) {
        if (const int sig = stop_requested(stop_))
            throw Stopped(message("interrupted by signal ", sig, " at step ", step_count_));
        team_.set_active(adaptive_threads_ ? governor_.threads() : team_.threads());
        auto t = Clock::now();
        PartEnergies parts{};
        double max_d2 = contact_stage(parts, disk_kernel, cross_kernel, wall_kernel, integrate_disks);
        const double contacts = seconds_since(t);
        times_.contacts += contacts;

        if (integrate_clumps) max_d2 = worst(max_d2, clump_stage(parts, integrate_clumps));
        const double integrate = seconds_since(t);
        governor_.record(contacts + integrate);
        times_.threads += team_.active();
        EnergyStep e;
        for (const EnergyStep& part : parts) e += part;
        times_.integrate += integrate;
        if (!servos_.empty()) apply_servos(servos_, walls_, dt_);
        for (ShearCell& cell : shear_cells_) apply_shear_cell(cell, walls_, dt_);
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
