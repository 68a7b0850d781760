// The Verlet list must not change physics: the contacts the engine sees, and
// the loads it applies, equal an all-pairs search over the same state, for any
// skin; and two skins give the same trajectories.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <utility>

#include <gtest/gtest.h>

#include "scenes.hpp"

namespace grainlab::testing {
namespace {

constexpr double kSpacing = 2e-3;   // lattice spacing = mean diameter [m]

// A dense, moving packing in a box whose walls overlap the outer disks.
Scene packing(double skin, double mu) {
    SceneSettings set;
    set.dt = 5e-7;    // fixed: the automatic step depends on the candidate list
    set.skin = skin;
    Material m;
    m["friction"] = mu;
    LatticeDef def;
    def.nx = def.ny = 18;
    def.spacing = kSpacing;
    def.overlap = 0.03;
    def.jitter = 0.02;
    def.speed = 0.5;    // ~0.25 um per step: many rebuilds with the small skin
    def.spin = 200.0;
    const auto disks = lattice_disks(def);
    const auto walls = box_walls(shrunk(outline(disks), 0.01 * kSpacing), kSpacing, 0);
    return build_scene(set, {m}, disks, walls);
}

// Steps n steps, returning the all-pairs contacts at the start of the last:
// the positions whose forces the engine's contact stage stores.
std::vector<RefContact> step_keeping_last_stage(Scene& s, std::uint64_t n) {
    s.step(n - 1);
    std::vector<RefContact> last = brute_force_contacts(s);
    s.step(1);
    return last;
}

// Engine contacts against the all-pairs search (the contacts touching now,
// with their normals), their normal forces against the search at the last
// contact stage (`last_stage`, from step_keeping_last_stage; a contact that
// began since carries no force yet); returns the number of contacts.
std::size_t expect_contacts_match(const Scene& s, const std::vector<RefContact>& last_stage, const char* label) {
    std::map<ContactKey, RefContact> ref, stage;
    for (const RefContact& c : brute_force_contacts(s)) ref[{c.a, c.b}] = c;
    for (const RefContact& c : last_stage) stage[{c.a, c.b}] = c;
    std::size_t matched = 0;
    for (const ContactInfo& c : s.contacts()) {
        const ContactKey k = key_of(c);
        const double sign = k.first == c.body_a ? 1.0 : -1.0;   // the normal points from a to b
        const auto it = ref.find(k);
        if (it == ref.end()) {
            ADD_FAILURE() << label << ": engine contact " << c.body_a << "-" << c.body_b << " not overlapping";
            continue;
        }
        const RefContact& r = it->second;
        // fn = kn overlap at the last stage; overlaps ~1e-5 m from coordinates
        // ~1e-2 m carry ~1e-12 relative cancellation error, far inside 1e-9.
        const auto was = stage.find(k);
        const double fn = was == stage.end() ? 0.0 : was->second.kn * was->second.overlap;
        EXPECT_NEAR(c.fn, fn, 1e-9 * fn) << label;
        EXPECT_NEAR(sign * c.normal.x, r.normal.x, 1e-9) << label;
        EXPECT_NEAR(sign * c.normal.y, r.normal.y, 1e-9) << label;
        ++matched;
    }
    EXPECT_EQ(matched, ref.size()) << label << ": contacts the engine missed";
    EXPECT_EQ(s.contact_count(), ref.size()) << label;
    return ref.size();
}

// Per-body net force the engine applies against the independent sum of
// kn * overlap along the reference normals (frictionless, undamped scene), and
// the same for the force of the bodies on each wall. Returns the worst error
// relative to the sum of the contact force magnitudes on that body or wall.
double worst_load_error(const Scene& s) {
    const auto contacts = brute_force_contacts(s);
    std::vector<double> scale;
    const auto ref = reference_normal_loads(s, contacts, &scale);
    std::vector<Vec2> wall_got;
    const auto got = engine_loads(s, &wall_got);
    double worst = 0.0;
    for (std::size_t k = 0; k < ref.size(); ++k) {
        if (scale[k] == 0.0) {
            EXPECT_EQ(norm(got[k]), 0.0);
            continue;
        }
        worst = std::max(worst, norm(got[k] - ref[k]) / scale[k]);
    }
    std::vector<Vec2> wall_ref(s.walls().size());
    std::vector<double> wall_scale(s.walls().size(), 0.0);
    for (const RefContact& c : contacts) {
        if (c.b >= 0) continue;
        const std::size_t w = s.wall_index(static_cast<std::uint32_t>(-1 - c.b));
        wall_ref[w] = wall_ref[w] + (c.kn * c.overlap) * c.normal;   // the disk pushes the wall along n
        wall_scale[w] += c.kn * c.overlap;
    }
    for (std::size_t w = 0; w < wall_ref.size(); ++w) {
        EXPECT_GT(wall_scale[w], 0.0) << "wall " << w << " is loaded";
        worst = std::max(worst, norm(wall_got[w] - wall_ref[w]) / wall_scale[w]);
    }
    return worst;
}

TEST(BroadPhase, ContactsAndLoadsEqualAllPairsSearchForTwoSkins) {
    for (double skin : {0.01 * kSpacing, 0.25 * kSpacing}) {
        Scene s = packing(skin, 0.0);
        double worst = 0.0;
        std::size_t contacts = 0;
        for (int check = 0; check < 6; ++check) {
            const std::vector<RefContact> last_stage = step_keeping_last_stage(s, 300);
            if (check == 2) {   // removals rewrite rows and pairs
                s.remove_disk(323);   // the last row
                s.remove_disk(5);     // replaced by the last row
                s.remove_disk(100);
            }
            contacts += expect_contacts_match(s, last_stage, skin < 1e-4 ? "small skin" : "large skin");
            worst = std::max(worst, worst_load_error(s));
        }
        std::printf("skin %.3g m: %llu rebuilds in %llu steps, %zu contacts checked\n", s.skin(),
                    static_cast<unsigned long long>(s.stage_times().rebuilds),
                    static_cast<unsigned long long>(s.steps()), contacts);
        EXPECT_EQ(s.skin(), skin);
        EXPECT_GT(contacts, 3000u);
        report("worst |F_engine - F_ref| / sum |f_c|, per body and per wall", worst, 0.0, 1e-9);
        // A sum of ~6 (disk) or ~18 (wall) contact forces: round-off ~1e-16 of the sum of magnitudes.
        EXPECT_LT(worst, 1e-9);
    }
}

TEST(BroadPhase, SkinDoesNotChangeTrajectories) {
    Scene small = packing(0.01 * kSpacing, 0.5), large = packing(0.25 * kSpacing, 0.5);
    for (int k = 0; k < 10; ++k) {
        const std::vector<RefContact> last_stage = step_keeping_last_stage(small, 200);
        large.step(200);
        if (k == 4) {
            small.remove_disk(17), large.remove_disk(17);
        }
        expect_contacts_match(small, last_stage, "frictional, small skin");
    }
    ASSERT_GT(small.stage_times().rebuilds, 10 * large.stage_times().rebuilds);
    ASSERT_EQ(small.disks().size(), large.disks().size());
    double dx = 0.0, dv = 0.0, ds = 0.0, smax = 0.0;
    for (std::size_t k = 0; k < small.disks().size(); ++k) {
        // Rows are an internal order (the engine re-sorts them): match by id.
        const DiskKin &a = small.disks().kin[k], &b = body(large, small.disks().id[k]);
        dx = std::max(dx, std::hypot(a.x - b.x, a.y - b.y) / a.r);
        dv = std::max(dv, std::hypot(a.vx - b.vx, a.vy - b.vy) / 0.5);
    }
    // Shear springs of the touching pairs, matched by body ids.
    std::map<ContactKey, double> shear;
    for (const ContactInfo& c : large.contacts()) shear[key_of(c)] = c.fs, smax = std::max(smax, std::fabs(c.fs));
    for (const ContactInfo& c : small.contacts()) ds = std::max(ds, std::fabs(c.fs - shear[key_of(c)]));
    ASSERT_GT(smax, 0.0);
    std::printf("rebuilds: %llu (small skin) vs %llu (large skin)\n",
                static_cast<unsigned long long>(small.stage_times().rebuilds),
                static_cast<unsigned long long>(large.stage_times().rebuilds));
    report("max position difference / r", dx, 0.0, 1e-9);
    report("max velocity difference / 0.5 m/s", dv, 0.0, 1e-9);
    report("max shear force difference / max shear", ds / smax, 0.0, 1e-9);
    // Same contacts in the same order give the same sums; 1e-9 allows for a
    // different summation order, which would stay at round-off over 2000 steps.
    EXPECT_LT(dx, 1e-9);
    EXPECT_LT(dv, 1e-9);
    EXPECT_LT(ds / smax, 1e-9);
}

}  // namespace
}  // namespace grainlab::testing
