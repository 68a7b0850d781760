// fill_disks: random sequential placement inside a rectangle, without overlap
// (also with disks already in the scene), reproducible by seed.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "core/fill.hpp"
#include "core/memory.hpp"
#include "core/stop_flag.hpp"
#include "scenes.hpp"

namespace grainlab::testing {
namespace {

FillDef region(std::uint64_t seed) {
    FillDef f;
    f.xmin = -0.02, f.ymin = 0.01, f.xmax = 0.03, f.ymax = 0.05;
    f.count = 400, f.rmin = 0.5e-3, f.rmax = 1e-3, f.seed = seed;
    return f;
}

TEST(Fill, DisksLieInsideAndDoNotOverlap) {
    Scene s;
    s.add_material(Material{});
    DiskDef big;   // a disk already there must be avoided too
    big.x = 0.0, big.y = 0.03, big.radius = 5e-3;
    s.add_disk(big);
    const FillDef f = region(3);
    const auto ids = fill_disks(s, f);
    ASSERT_EQ(ids.size(), f.count);
    const auto& k = s.disks().kin;
    ASSERT_EQ(k.size(), f.count + 1);
    for (std::size_t i = 1; i < k.size(); ++i) {
        EXPECT_GE(k[i].r, f.rmin);
        EXPECT_LE(k[i].r, f.rmax);
        // Exactly inside: placement draws the centre in [min + r, max - r].
        EXPECT_GE(k[i].x - k[i].r, f.xmin);
        EXPECT_LE(k[i].x + k[i].r, f.xmax);
        EXPECT_GE(k[i].y - k[i].r, f.ymin);
        EXPECT_LE(k[i].y + k[i].r, f.ymax);
    }
    std::size_t overlaps = 0;
    for (std::size_t i = 0; i < k.size(); ++i)
        for (std::size_t j = i + 1; j < k.size(); ++j) {
            const double dx = k[j].x - k[i].x, dy = k[j].y - k[i].y, reach = k[i].r + k[j].r;
            overlaps += dx * dx + dy * dy < reach * reach;
        }
    EXPECT_EQ(overlaps, 0u);   // the same strict test as the engine's contact detection
    EXPECT_EQ(brute_force_contacts(s).size(), 0u);
}

std::vector<DiskKin> filled(std::uint64_t seed) {
    Scene s;
    s.add_material(Material{});
    fill_disks(s, region(seed));
    return s.disks().kin;
}

TEST(Fill, SameSeedSameDisksOtherSeedOtherDisks) {
    const auto a = filled(5), b = filled(5), c = filled(6);
    ASSERT_EQ(a.size(), b.size());
    std::size_t same = 0, same_other = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        same += a[i].x == b[i].x && a[i].y == b[i].y && a[i].r == b[i].r;
        same_other += a[i].x == c[i].x || a[i].y == c[i].y || a[i].r == c[i].r;
    }
    EXPECT_EQ(same, a.size());   // bit-identical
    EXPECT_EQ(same_other, 0u);
}

TEST(Fill, ImpossibleFillThrowsNamingFill) {
    Scene s;
    s.add_material(Material{});
    FillDef f;
    f.xmin = 0, f.ymin = 0, f.xmax = 0.01, f.ymax = 0.01;
    f.count = 100, f.rmin = f.rmax = 1e-3;   // 100 disks of area 3.1e-6 in 1e-4 m^2: 314%
    f.max_attempts = 2000;
    try {
        fill_disks(s, f);
        FAIL() << "an impossible fill did not throw";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("fill"), std::string::npos) << e.what();
    }
    // All or nothing: the disks placed before the one that found no place are not kept.
    EXPECT_EQ(s.disks().size(), 0u);
    // Nor beside bodies already there: the scene is as it was.
    DiskDef d;
    d.x = d.y = 5e-3, d.radius = 1e-3;
    s.add_disk(d);
    EXPECT_THROW(fill_disks(s, f), InputError);
    EXPECT_EQ(s.disks().size(), 1u);
    EXPECT_EQ(s.body_count(), 1u);
    // A region narrower than one disk is refused before any placement.
    f.xmax = 1e-3;
    EXPECT_THROW(fill_disks(s, f), InputError);
}


// A count whose disks cannot fit in this process's memory is refused before
// anything is placed (it used to grow the scene until std::bad_alloc).
TEST(Fill, CountBeyondMemoryIsRefusedBeforeAllocating) {
    Scene s;
    s.add_material(Material{});
    FillDef f;
    f.xmin = 0, f.ymin = 0, f.xmax = 1e6, f.ymax = 1e6;
    f.rmin = f.rmax = 1e-3;
    f.count = memory_limit() / kMinBytesPerDisk + 1;
    try {
        fill_disks(s, f);
        FAIL() << "expected InputError";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("this process can have"), std::string::npos) << e.what();
    }
    EXPECT_EQ(s.disks().size(), 0u);
}

// Long loops poll the stop flag and stop at a consistent point.
TEST(Fill, StopFlagEndsFillAndSteps) {
    Scene s;
    s.add_material(Material{});
    volatile std::sig_atomic_t flag = 0;
    s.set_stop_flag(&flag);
    FillDef f = region(5);
    fill_disks(s, f);
    s.step(3);
    flag = 2;
    try {
        s.step(10);
        FAIL() << "expected Stopped";
    } catch (const Stopped& e) {
        EXPECT_NE(std::string(e.what()).find("interrupted by signal 2 at step 3"), std::string::npos) << e.what();
    }
    EXPECT_EQ(s.steps(), 3u);   // no step was begun
    f.seed = 6;
    EXPECT_THROW(fill_disks(s, f), Stopped);
    EXPECT_EQ(s.disks().size(), region(5).count);
}

}  // namespace
}  // namespace grainlab::testing
