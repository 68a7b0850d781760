// A scene: materials, disks, walls, the candidate pairs with their contact
// state, and the step pipeline. Bodies and walls are reached through stable
// ids (creation order, never reused); rows are an internal detail.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "core/broad_phase.hpp"
#include "core/clump_template.hpp"
#include "core/clumps.hpp"
#include "core/contact_kernels.hpp"
#include "core/contact_geometry.hpp"
#include "core/contacts.hpp"
#include "core/disks.hpp"
#include "core/energy.hpp"
#include "core/integrator.hpp"
#include "core/material.hpp"
#include "core/memory.hpp"
#include "core/servo.hpp"
#include "core/shear_cell.hpp"
#include "core/stop_flag.hpp"
#include "core/thread_governor.hpp"
#include "core/thread_team.hpp"
#include "core/time_step.hpp"
#include "core/wall.hpp"

namespace grainlab {

struct SceneSettings {
    Vec2 gravity{0.0, 0.0};      // [m/s^2]
    double local_damping = 0.0;  // Cundall's alpha, in [0, 1)
    double dt = 0.0;             // > 0: fixed step [s]; 0: automatic
    double dt_safety = 0.8;      // automatic step = safety * critical (Gershgorin) bound
    double skin = -1.0;          // Verlet skin [m]; < 0: 0.2 x mean radius at the first step
    bool track_energy = false;
    // 1 .. ThreadTeam::kMaxThreads. Results are bit-identical for any count
    // (core/thread_team.hpp).
    unsigned threads = 1;
    // Bodies must stay inside {xmin, ymin, xmax, ymax}; checked at each pair-list
    // build. Unset: the first build sets it to the scene's extent (bodies and
    // walls) enlarged 1000 times plus 10 m, which no physical run leaves but a
    // blow-up (above the critical step: bodies fly off, values stay finite)
    // leaves within a few steps.
    std::optional<std::array<double, 4>> domain;
};

void validate(const SceneSettings& s, const char* where);

struct DiskDef {
    double x = 0, y = 0, radius = 0;
    double vx = 0, vy = 0, omega = 0;
    std::uint32_t material = 0;
    std::uint32_t fixity = kFreeAll;
};

struct ClumpDef {
    std::uint32_t tmpl = 0;      // index from add_clump_template
    double x = 0, y = 0;         // centroid
    double angle = 0;            // rotation of the template [rad]
    double radius = 0;           // equal-area radius R2 (the template is scaled to it)
    double vx = 0, vy = 0, omega = 0;
    std::uint32_t material = 0;
    std::uint32_t fixity = kFreeAll;
};

struct WallDef {
    Vec2 a, b;
    Vec2 velocity;
    double omega = 0.0;
    std::optional<Vec2> pivot;   // default: the midpoint
    std::uint32_t material = 0;
};

// One active contact, for output and measurements.
struct ContactInfo {
    std::uint32_t body_a;        // id
    std::int64_t body_b;         // id, or -1 - wall id for a wall contact
    Vec2 point, normal;          // normal from a to b
    Vec2 from, to;               // centre of a; centre of b or the point on the wall
    double fn, fs;               // elastic normal force (>= 0), shear force, of the last contact stage
    double kn, ks;               // the pair's stiffnesses at this overlap (pair_stiffness)
    double overlap;              // > 0
    double rolling;              // rolling resistance torque on a (0 without rolling resistance)
    double elastic_energy;       // of the normal and shear springs at fn, fs (the model's)
    bool sliding;                // |fs| at the Coulomb limit (see kSlidingFraction)
};

// A contact counts as sliding when |fs| >= kSlidingFraction mu fn. Both are
// the last contact stage's, and a sliding contact's shear force is mu fn to
// round-off; the margin keeps that round-off from deciding.
constexpr double kSlidingFraction = 1.0 - 1e-3;

struct WallMotion {
    std::optional<Vec2> velocity;   // [m/s]
    std::optional<double> omega;    // [rad/s] about the pivot
    std::optional<Vec2> pivot;
};

struct ContactCounts {
    std::size_t disk_disk = 0, disk_wall = 0;
    std::size_t total() const { return disk_disk + disk_wall; }
};

struct StageTimes {
    // contacts: the contact stage, which also advances the free disks (each
    // part's as soon as its loads are complete); integrate: the clumps.
    double broad_phase = 0, contacts = 0, integrate = 0, walls = 0;
    std::uint64_t rebuilds = 0;
    std::uint64_t threads = 0;   // threads used, summed over the steps (/ steps: the mean)
};

class Scene {
public:
    explicit Scene(SceneSettings settings = {});

    // --- building ---
    std::uint32_t add_material(const Material& m, const char* where = "material");
    std::uint32_t add_disk(const DiskDef& def);
    std::uint32_t add_wall(const WallDef& def);
    std::uint32_t add_clump_template(ClumpTemplate t);
    std::uint32_t add_clump(const ClumpDef& def);   // a body id, in the same id space as disks
    void remove_disk(std::uint32_t id);
    std::uint32_t add_servo(const ServoDef& def);   // an index
    const Servo& servo(std::uint32_t index) const;
    // Change a servo's target or law, or switch it on or off; each resets its
    // convergence count (convergence must be shown again from there).
    void change_servo(std::uint32_t index, const ServoChange& change);
    void set_servo_target(std::uint32_t index, double target);
    void enable_servo(std::uint32_t index, bool on);
    const std::vector<Servo>& servos() const { return servos_; }
    // Simple-shear kinematics over four walls (core/shear_cell.hpp), applied
    // every step after the servos.
    std::uint32_t add_shear_cell(const ShearCellDef& def);   // an index
    const ShearCell& shear_cell(std::uint32_t index) const;
    void set_shear_rate(std::uint32_t index, double omega);      // the ramp's target from now on
    void hold_shear_cell(std::uint32_t index, bool hold);        // held: gamma stays
    // w and its ramp from now, running (core/shear_cell.hpp, restart_shear_cell).
    void restart_shear_cell(std::uint32_t index, double omega, double ramp_time);
    const std::vector<ShearCell>& shear_cells() const { return shear_cells_; }
    // Sum of the areas of all bodies (a clump's is its union's): the solid area for porosity.
    double solid_area() const;

    // --- stepping ---
    // Polls the stop flag before each step: Stopped leaves the scene after a whole step.
    void step(std::uint64_t n = 1);
    // Long loops (step, fill_disks) poll this flag (core/stop_flag.hpp); null: never stopped.
    void set_stop_flag(StopFlag flag) { stop_ = flag; }
    StopFlag stop_flag() const { return stop_; }
    double dt() const { return dt_; }
    std::uint64_t steps() const { return step_count_; }
    double time() const { return time_; }
    StepBound step_bound();   // rebuilds the pair list if needed

    // --- state access by id ---
    bool has_disk(std::uint32_t id) const;
    std::size_t disk_row(std::uint32_t id) const;   // throws InputError for a bad id
    bool has_clump(std::uint32_t id) const;
    std::size_t clump_index(std::uint32_t id) const;   // throws InputError for a bad id
    const ClumpStore& clumps() const { return clumps_; }
    const std::vector<ClumpTemplate>& clump_templates() const { return templates_; }
    std::size_t body_count() const { return free_disks() + clumps_.size(); }
    std::size_t free_disks() const;
    const DiskStore& disks() const { return disks_; }
    // A disk moved: the pair list is rebuilt before the next step.
    void set_position(std::uint32_t id, Vec2 p);
    // Held degrees of freedom (Fixity bits) of a disk; the next step's
    // rebuild picks the integrator that holds them.
    void set_fixity(std::uint32_t id, std::uint32_t fixity);
    // Velocities change no geometry: no rebuild.
    void set_velocity(std::uint32_t id, Vec2 v);
    void set_omega(std::uint32_t id, double w);
    // A constant force and torque on the body, added every step (work counted
    // as boundary work). Zero to remove.
    void set_applied_load(std::uint32_t id, Vec2 force, double torque);
    void set_clump_velocity(std::uint32_t id, Vec2 v, double omega);
    std::size_t wall_index(std::uint32_t id) const;
    const std::vector<Wall>& walls() const { return walls_; }
    const Wall& wall(std::uint32_t id) const;
    // A wall's velocity, angular velocity and pivot (those given change).
    // They enter the contacts once the wall has moved with them (Wall::moved_velocity).
    void set_wall_motion(std::uint32_t id, const WallMotion& motion);
    const MaterialTable& materials() const { return materials_; }
    const SceneSettings& settings() const { return settings_; }
    // Multiply every disk's and clump's size by `factor`, with mass and inertia
    // to match (radius expansion; clumps grow about their centroids). Contact
    // state is kept.
    void scale_radii(double factor);
    // Replace material `index` (e.g. switch friction off to relax a sample):
    // masses follow the density (refresh_mass_properties); with the automatic
    // step, the next step re-chooses it (a rebuild), since every property of
    // a material enters the stability bound.
    void set_material(std::uint32_t index, const Material& m);
    // Masses and inertias of every body from its size and its material's
    // density; positions and the pair list stay as they are.
    void refresh_mass_properties();
    // With energy tracking on, the jump of the gravity potential is booked as
    // boundary work (the work of whoever changes gravity), so the ledger stays closed.
    void set_gravity(Vec2 g);
    void set_local_damping(double alpha);
    void set_track_energy(bool on);
    void set_threads(unsigned threads);   // 1 .. ThreadTeam::kMaxThreads
    // On (the default): a step uses as many of the threads as pay on this
    // machine now (core/thread_governor.hpp; the results are the same bits).
    // Off: always all of them (the thread-count tests, the benchmarks of one count).
    void set_adaptive_threads(bool on) { adaptive_threads_ = on; }
    // Whether a part's free disks may advance in its contact task, block by
    // block behind its pairs, while they are in the cache (when every other part
    // with a pair on its bodies is done). The same bits either way; off only
    // for the tests and benchmarks that compare.
    void set_fused_advance(bool on) { fused_advance_ = on; }
    // Rows per block of a part (the default kBlockRows); for the tests, which
    // compare blocks with a part in one block.
    void set_block_rows(std::uint32_t rows) {
        block_rows_ = std::max<std::uint32_t>(8, rows / 8 * 8);   // whole blocks of the integrator's eight
        grouped_ = false;
    }
    // dt > 0: fixed step from the next step on; 0: automatic (safety x bound),
    // computed at the next step.
    void set_time_step(double dt, double safety);

    // --- derived quantities ---
    std::vector<ContactInfo> contacts() const;
    // visit(const ContactInfo&) for every active contact, building no list
    // (what a measurement per history row wants).
    template <typename Visit>
    void for_each_contact(Visit&& visit) const;
    // Overlapping pairs now, without building the list (a history column's cost).
    ContactCounts contact_counts() const;
    std::size_t contact_count() const { return contact_counts().total(); }
    const EnergyLedger& energy() const { return energy_; }
    double skin() const { return skin_; }
    const DiskPairs& disk_pairs() const { return disk_pairs_; }
    const WallPairs& wall_pairs() const { return wall_pairs_; }
    const StageTimes& stage_times() const { return times_; }
    // Disk pairs between the parts of the decomposition (core/contacts.hpp,
    // PairOrder; their second body's load is deferred) and inside a part.
    struct PairSplit {
        std::size_t cross = 0, own = 0;
    };
    PairSplit pair_split() const {
        PairSplit split;
        for (unsigned a = 0; a < kParts; ++a) {
            split.cross += disk_groups_[2 * a + 1] - disk_groups_[2 * a];
            split.own += disk_groups_[2 * a + 2] - disk_groups_[2 * a + 1];
        }
        return split;
    }
    unsigned effects() const;   // the Effect mask the next step will use (valid after a rebuild)

private:
    friend struct SceneArchiver;   // checkpoints: core/archive.cpp
    friend MemoryUse memory_use(const Scene&);
    void rebuild();
    void sort_by_cell();
    void sort_clumps_by_rows();
    void permute_rows(const std::vector<std::uint32_t>& order);
    void place_members(std::size_t clump);
    bool needs_rebuild(double max_disk_d2) const;
    void choose_step();
    StepBound compute_bound() const;   // the bound on the current pair lists (core/time_step.hpp)
    void advance_walls(EnergyStep& e);
    [[noreturn]] void report_bad_state() const;
    void check_domain();
    void begin_energy_tracking();
    void bound_groups();
    void bound_row_blocks();             // (bound_groups)
    void cache_dashpot_coefficients();   // (bound_groups)
    using PartEnergies = std::array<EnergyStep, kParts>;
    double contact_stage(PartEnergies& e, DiskContactFn disk, DiskContactFn cross, WallContactFn on_walls,
                         IntegrateFn loose);
    double clump_stage(PartEnergies& e, IntegrateFn rigid);

    SceneSettings settings_;
    MaterialTable materials_;
    DiskStore disks_;
    std::vector<Wall> walls_;
    std::vector<std::size_t> row_of_id_;   // disk row, or clump index for a clump id; kNoRow once removed
    std::vector<bool> id_is_clump_;
    std::vector<ClumpTemplate> templates_;
    std::vector<Servo> servos_;
    std::vector<ShearCell> shear_cells_;
    ClumpStore clumps_;
    std::size_t free_disks_ = 0;           // rows [0, free_disks_) once partitioned by a rebuild
    bool partitioned_ = true;
    std::uint32_t next_wall_id_ = 0;
    BroadPhase broad_;
    DiskPairs disk_pairs_;
    WallPairs wall_pairs_;
    std::vector<DiskPair> fresh_disk_pairs_, scratch_disk_pairs_;
    std::vector<WallPair> fresh_wall_pairs_, scratch_wall_pairs_;
    mutable StepBoundScratch bound_scratch_;   // compute_bound's arrays, kept from one rebuild to the next
    // The fixed decomposition (core/contacts.hpp, kParts): the order the pair
    // lists are stored in, where their groups begin (disk pairs: cross, own
    // per part; wall pairs: one per part), and the deferred loads of the cross
    // pairs: part a's from slot cross_begin_[a] on, and the slots each part
    // receives, deferred_to_[deferred_into_[b], deferred_into_[b + 1]) (by row,
    // each row's in slot order);
    // touching_[b]: bit a set if a pair of part a touches a body of part b.
    PairOrder pair_order_;
    GroupBounds<DiskPair> disk_groups_{};
    GroupBounds<WallPair> wall_groups_{};
    bool grouped_ = false;   // the bounds above belong to the stored lists
    std::array<std::size_t, kParts> cross_begin_{};
    std::vector<Load> deferred_;
    std::vector<DeferredLoad> deferred_to_;
    std::array<std::size_t, kParts + 1> deferred_into_{};
    std::array<std::uint32_t, kParts> touching_{};
    std::array<std::vector<WallLoad>, kParts> wall_loads_;  // per part, per wall
    // Each part's rows in blocks of kBlockRows from its first row: where the
    // block's own pairs, its deferred loads (deferred_to_ is in row order within
    // a part, slot order within a row) and its wall-pair ranges (wall_ranges_,
    // one per wall the block's disks touch) end. A block's bodies have all their
    // loads once its own pairs, its wall pairs and its deferred loads are in
    // (a pair's second body never comes before its first), so it may advance
    // while the pairs of the next blocks are still to come.
    struct RowBlock {
        std::uint32_t rows_end;
        std::size_t own_end, deferred_end, walls_end;
    };
    // Rows of a block: its rows, loads and pairs (~60 kB) stay in the core's
    // level 2 cache from its pairs to its advance. A multiple of 8.
    static constexpr std::uint32_t kBlockRows = 512;
    std::uint32_t block_rows_ = kBlockRows;
    std::vector<RowBlock> row_blocks_;
    std::array<std::size_t, kParts + 1> part_blocks_{};   // part a's: row_blocks_[part_blocks_[a], part_blocks_[a + 1])
    std::vector<std::array<std::size_t, 2>> wall_ranges_;
    bool fused_advance_ = true;
    ThreadTeam team_;
    ThreadGovernor governor_;
    bool adaptive_threads_ = true;
    bool dirty_ = true;
    bool energy_started_ = false;
    bool any_fixed_ = false;   // refreshed by rebuild(), which any change of fixity triggers
    double skin_ = 0.0;
    double dt_ = 0.0, dt_prev_ = 0.0;
    StopFlag stop_ = nullptr;
    std::uint64_t step_count_ = 0;
    double time_ = 0.0;
    EnergyLedger energy_;
    StageTimes times_;

    static constexpr std::size_t kNoRow = std::numeric_limits<std::size_t>::max();
};

// The contacts touching now (the narrow phase at the current positions) with
// the forces of the last contact stage, as the kernels stored them: a contact
// that began since has fn = 0 until the next step.
template <typename Visit>
void Scene::for_each_contact(Visit&& visit) const {
    auto stored = [](const std::vector<double>& v, std::size_t k) { return v.empty() ? 0.0 : v[k]; };
    const ContactModel& model = materials_.model();
    auto info = [&](const ContactGeometry& g, const PairCoefficients& pm, const auto& pairs, std::size_t k,
                    std::uint32_t body_a, std::int64_t body_b, Vec2 from) {
        const double fn = stored(pairs.normal, k), fs = stored(pairs.shear, k);
        const PairStiffness st = pair_stiffness(model, pm, g);
        return ContactInfo{body_a, body_b, g.point, g.n, from, g.other, fn, fs, st.kn, st.ks, g.overlap,
                           stored(pairs.rolling, k), model.elastic_energy(pm, g, fn, fs),
                           st.friction > 0 && std::fabs(fs) >= kSlidingFraction * st.friction * fn};
    };
    for (std::size_t k = 0; k < disk_pairs_.size(); ++k) {
        const DiskPair& p = disk_pairs_.pairs[k];
        const DiskKin& a = disks_.kin[p.i];
        const DiskKin& b = disks_.kin[p.j];
        const DiskDiskProbe probed = probe(a, b);
        if (!probed.touching()) continue;
        visit(info(geometry(a, b, probed), materials_.pair(a.mat, b.mat), disk_pairs_, k, disks_.id[p.i],
                   disks_.id[p.j], {a.x, a.y}));
    }
    for (std::size_t k = 0; k < wall_pairs_.size(); ++k) {
        const WallPair& p = wall_pairs_.pairs[k];
        const DiskKin& a = disks_.kin[p.disk];
        const Wall& w = walls_[p.wall];
        const DiskWallProbe probed = probe(a, walls_, p.wall);
        if (!probed.touching()) continue;
        visit(info(geometry(a, w, probed), materials_.pair(a.mat, w.mat), wall_pairs_, k, disks_.id[p.disk],
                   -1 - std::int64_t(w.id), {a.x, a.y}));
    }
}

}  // namespace grainlab
