// The linear model's disk-disk kernel eight pairs at a time
// (core/contact_kernel_avx512.hpp) against its one-pair kernel on the same
// candidates: every load, deferred load and history value must be the same
// bits in the Release build (the energy terms, summed in eight lanes, the same
// to round-off; see kSameBits for the sanitizer build), for
// every variant of the effects, one material and
// several (gathered coefficients, a pair without a shear spring, explicit and
// derived rolling stiffness), touching, apart, coincident and grazing pairs,
// list lengths that leave a partial last block of eight, a list out of
// first-body order, and the pairs' dashpot coefficients cached.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <random>
#include <vector>

#include "core/contact_kernels.hpp"
#include "core/contact_models.hpp"
#include "core/effects.hpp"
#include "core/wall.hpp"

namespace grainlab {
namespace {

struct Bed {
    std::vector<DiskKin> kin;
    DiskPairs pairs;
    std::vector<PairCoefficients> coeff;
    unsigned materials = 1;
};

// Disks on a jittered lattice (neighbours overlap, apart or just touch),
// some pairs coincident; every pair of neighbours within reach + a skin.
// `reversed`: the list in decreasing first-body order (the kernels must not rely on the order).
Bed make_bed(unsigned materials, unsigned seed, bool reversed = false) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    Bed b;
    b.materials = materials;
    const int side = 13;
    for (int y = 0; y < side; ++y)
        for (int x = 0; x < side; ++x) {
            DiskKin d{};
            d.r = 1e-3 * (0.8 + 0.4 * u(rng));
            d.x = 2e-3 * x + 2e-4 * (u(rng) - 0.5);
            d.y = 2e-3 * y + 2e-4 * (u(rng) - 0.5);
            d.vx = u(rng) - 0.5, d.vy = u(rng) - 0.5, d.w = 200.0 * (u(rng) - 0.5);
            d.m = 1e-5 * (0.5 + u(rng));
            d.mat = static_cast<std::uint32_t>(rng() % materials);
            b.kin.push_back(d);
        }
    // Coincident centres (the fixed normal) and a pair exactly at reach.
    b.kin[20].x = b.kin[21].x, b.kin[20].y = b.kin[21].y;
    b.kin[40].x = b.kin[41].x - (b.kin[40].r + b.kin[41].r), b.kin[40].y = b.kin[41].y;
    for (std::uint32_t i = 0; i < b.kin.size(); ++i)
        for (std::uint32_t j = i + 1; j < b.kin.size(); ++j) {
            const double dx = b.kin[j].x - b.kin[i].x, dy = b.kin[j].y - b.kin[i].y;
            const double reach = b.kin[i].r + b.kin[j].r + 4e-4;
            if (dx * dx + dy * dy < reach * reach) b.pairs.pairs.push_back({i, j});
        }
    // First bodies in decreasing order: a pair's second body is then often the
    // first body of the pair before it (the case the wide kernel's held load must
    // hand back to memory first).
    if (reversed)
        std::sort(b.pairs.pairs.begin(), b.pairs.pairs.end(),
                  [](const DiskPair& x, const DiskPair& y) { return x.i != y.i ? x.i > y.i : x.j < y.j; });
    const std::size_t n = b.pairs.size();
    for (std::size_t k = 0; k < n; ++k) {
        // Old shear forces and rolling torques about the size of their caps (mu fe with fe up
        // to ~1e5 N here; mu_r R_r fe): some contacts stick, others slip.
        b.pairs.shear.push_back(1e5 * (u(rng) - 0.5));
        b.pairs.rolling.push_back(10.0 * (u(rng) - 0.5));
        b.pairs.dashpot.push_back(k % 3 == 0 ? 0.0 : 10.0 * (u(rng) - 0.5));   // some ended contacts book it
        b.pairs.normal.push_back(0.0);
    }
    // Coefficients per pair of materials: the linear model's slots
    // (core/contact_laws.hpp: kn, 1/kn; ks, 1/ks, mu; mu_r, kr; z).
    for (unsigned a = 0; a < materials; ++a)
        for (unsigned c = 0; c < materials; ++c) {
            PairCoefficients p;
            p.normal[0] = 2.5e8 * (1.0 + a + c);
            p.normal[1] = 1.0 / p.normal[0];
            p.shear[0] = (a == 1 && c == 1) ? 0.0 : 1.2e8 * (1.0 + a * c);   // 1-1: no shear spring
            p.shear[1] = p.shear[0] > 0 ? 1.0 / p.shear[0] : 0.0;
            p.shear[2] = 0.3 + 0.1 * (a + c);
            p.rolling[0] = 0.1 + 0.05 * a;
            p.rolling[1] = (a + c) % 2 ? 250.0 : 0.0;   // explicit k_r, or k_s R_r^2
            p.damping = 0.05 + 0.1 * c;
            b.coeff.push_back(p);
        }
    return b;
}

struct Result {
    std::vector<Load> load, deferred;
    std::vector<double> shear, rolling, normal, dashpot;
    EnergyStep energy;
};

// The arguments both pair kinds share, with loads that start nonzero (the
// kernels add to them) in `load`.
template <typename Args, typename AnyBed>
Args bed_args(const AnyBed& b, std::vector<Load>& load, EnergyStep* energy) {
    load.assign(b.kin.size(), Load{});
    for (std::size_t k = 0; k < load.size(); ++k) load[k] = {1e-3 * double(k), -2e-3 * double(k), 1e-6};
    Args a{};
    a.kin = b.kin.data();
    a.load = load.data();
    a.coeff = b.coeff.data();
    a.materials = b.materials;
    a.dt = 2e-7;
    a.energy = energy;
    return a;
}

Result run(DiskContactFn kernel, Bed b, std::size_t begin, std::size_t end, bool cross) {
    Result r;
    r.deferred.assign(end - begin, Load{7.0, 7.0, 7.0});   // the cross kernel must overwrite every slot
    DiskContactArgs a = bed_args<DiskContactArgs>(b, r.load, &r.energy);
    a.pairs = &b.pairs;
    a.begin = begin;
    a.end = end;
    a.deferred = cross ? r.deferred.data() : nullptr;
    kernel(a);
    r.shear = b.pairs.shear;
    r.rolling = b.pairs.rolling;
    r.normal = b.pairs.normal;
    r.dashpot = b.pairs.dashpot;
    return r;
}

// The wide kernel does the operations GCC makes of the one-pair kernel's
// source at -O3 (the Release build), where the two give the same bits. The
// sanitizer build (-O2, instrumented) fuses the one-pair kernel's
// multiply-adds differently (a shear force's fx one ulp apart), so there they
// agree to round-off only: the wide kernel's own bits are the same in both.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__) || !defined(__OPTIMIZE__)
constexpr bool kSameBits = false;
#else
constexpr bool kSameBits = true;
#endif

// "" when x and y agree (the same bits, or with kSameBits off within 1e-12 of
// the largest magnitude among them), else the first difference.
template <typename T>
std::string difference(const std::vector<T>& x, const std::vector<T>& y) {
    if (x.size() != y.size()) return "sizes " + std::to_string(x.size()) + " and " + std::to_string(y.size());
    constexpr std::size_t per = sizeof(T) / sizeof(double);
    const auto* a = reinterpret_cast<const double*>(x.data());
    const auto* b = reinterpret_cast<const double*>(y.data());
    double scale = 0.0;
    for (std::size_t k = 0; k < x.size() * per; ++k) scale = std::max(scale, std::fabs(b[k]));
    for (std::size_t k = 0; k < x.size() * per; ++k) {
        const bool same = kSameBits ? std::memcmp(a + k, b + k, sizeof(double)) == 0
                                    : std::fabs(a[k] - b[k]) <= 1e-12 * scale;
        if (!same) {
            char text[160];
            std::snprintf(text, sizeof text, "element %zu (double %zu of %zu): %.17g against %.17g", k / per, k % per,
                          per, a[k], b[k]);
            return text;
        }
    }
    return "";
}

// The wide kernel's energy terms against the one-pair kernel's: sums of a few
// hundred terms in another order, so within 1e-12 of the one-pair sum. True
// when every term the effects book was booked at all (nonzero).
bool same_energies(const EnergyStep& wide, const EnergyStep& one, unsigned effects, const std::string& what) {
    auto near = [&](double x, double y, const char* name) {
        EXPECT_NEAR(x, y, 1e-12 * std::max(std::fabs(y), 1e-30)) << name << ", " << what;
    };
    near(wide.elastic, one.elastic, "elastic energy");
    near(wide.friction, one.friction, "slip work");
    near(wide.viscous_damping, one.viscous_damping, "dashpot work");
    near(wide.rolling, one.rolling, "rolling work");
    return one.elastic != 0.0 && (!has(effects, kFriction) || one.friction != 0.0) &&
           (!has(effects, kViscous) || one.viscous_damping != 0.0) && (!has(effects, kRolling) || one.rolling != 0.0);
}

TEST(ContactAvx512, EightPairsAtATimeGiveTheOnePairKernelsBits) {
#if !defined(__AVX512F__)
    GTEST_SKIP() << "built without AVX-512: the linear model runs its one-pair kernel";
#endif
    const ContactModel& linear = linear_model();
    int compared = 0, energies = 0;
    for (unsigned materials : {1u, 3u})
        for (unsigned seed : {1u, 2u, 3u}) {
            const Bed bed = make_bed(materials, seed, seed == 3);
            // The same bed with the dashpot coefficients cached per pair, as
            // Scene::bound_groups does for the linear model (the wide kernel reads them).
            Bed cached = bed;
            for (const DiskPair& p : bed.pairs.pairs) {
                const DiskKin &A = bed.kin[p.i], &B = bed.kin[p.j];
                ContactGeometry g{};
                g.m_eff = effective_mass(A, B);
                cached.pairs.dashpot_coefficient.push_back(
                    pair_stiffness(linear, bed.coeff[A.mat * bed.materials + B.mat], g).dashpot);
            }
            const std::size_t n = bed.pairs.size();
            ASSERT_GT(n, 250u);
            int touching = 0;
            for (const auto& [lo, hi] : {std::pair<std::size_t, std::size_t>{0, n}, {3, n - 5}, {11, 16}}) {
                for (unsigned effects = 0; effects < (1u << kContactEffectBits); ++effects) {
                    for (bool cross : {false, true}) {
                        const Result wide = run(linear.disk_kernel(effects, cross), bed, lo, hi, cross);
                        const Result one = run(linear_one_pair_disk_kernel(effects, cross), bed, lo, hi, cross);
                        const Result wide_cached = run(linear.disk_kernel(effects, cross), cached, lo, hi, cross);
                        const std::string what = "effects " + std::to_string(effects) + (cross ? " cross" : "") +
                                                 ", " + std::to_string(materials) + " materials, pairs [" +
                                                 std::to_string(lo) + ", " + std::to_string(hi) + ")";
                        EXPECT_EQ(difference(wide.load, one.load), "") << "loads, " << what;
                        EXPECT_EQ(difference(wide.deferred, one.deferred), "") << "deferred loads, " << what;
                        EXPECT_EQ(difference(wide.shear, one.shear), "") << "shear history, " << what;
                        EXPECT_EQ(difference(wide.rolling, one.rolling), "") << "rolling history, " << what;
                        EXPECT_EQ(difference(wide.normal, one.normal), "") << "normal forces, " << what;
                        EXPECT_EQ(difference(wide_cached.load, one.load), "") << "loads, cached dashpots, " << what;
                        EXPECT_EQ(difference(wide_cached.deferred, one.deferred), "")
                            << "deferred loads, cached dashpots, " << what;
                        if (has(effects, kTrackEnergy)) {
                            EXPECT_EQ(difference(wide.dashpot, one.dashpot), "") << "dashpot history, " << what;
                            energies += same_energies(wide.energy, one.energy, effects, what) &&
                                        one.energy.friction != 0.0;
                        }
                        ++compared;
                        if (effects == 0 && !cross && lo == 0)
                            for (double f : one.normal) touching += f > 0.0;
                    }
                }
            }
            // The bed must hold both kinds of candidate, or the comparison proves little.
            EXPECT_GT(touching, int(n / 10)) << "touching pairs of " << n;
            EXPECT_LT(touching, int(n - n / 10)) << "touching pairs of " << n;
        }
    EXPECT_EQ(compared, 2 * 3 * 3 * 16 * 2);
    EXPECT_GT(energies, 0);   // slip and stored energy were booked at all
}

// The disk-wall kernels: a closed box of four walls joined at its corners
// (the joint rule), a fifth wall, tilted, moving and turning, and a wall of
// zero length; disks along each, some touching, some apart, some in the
// corners (a block with an end-point contact goes the one-pair way), one with
// its centre on a wall's line (the fixed normal). The pairs in (wall, disk)
// order, as a part's are.
struct WallBed {
    std::vector<DiskKin> kin;
    std::vector<Wall> walls;
    WallPairs pairs;
    std::vector<PairCoefficients> coeff;
    unsigned materials = 1;
};

WallBed make_wall_bed(unsigned materials, unsigned seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    WallBed b;
    b.materials = materials;
    auto wall = [&](Vec2 p, Vec2 q) {
        Wall w;
        w.a = p, w.b = q;
        w.pivot = 0.5 * (p + q);
        w.mat = static_cast<std::uint32_t>(b.walls.size() % materials);
        w.id = static_cast<std::uint32_t>(b.walls.size());
        b.walls.push_back(w);
    };
    const double L = 0.03;
    wall({0, 0}, {L, 0}), wall({L, 0}, {L, L}), wall({L, L}, {0, L}), wall({0, L}, {0, 0});
    wall({0.01, 0.012}, {0.02, 0.018});
    wall({0.015, 0.005}, {0.015, 0.005});   // zero length
    b.walls[4].moved_velocity = {0.3, -0.2}, b.walls[4].moved_omega = 4.0;
    b.walls[0].moved_velocity = {0.0, 0.05};
    for (int k = 0; k < 400; ++k) {
        DiskKin d{};
        d.r = 1e-3 * (0.8 + 0.4 * u(rng));
        // Near a wall: along one of the box's sides, or about the tilted wall.
        const int side = k % 6;
        const double t = u(rng), gap = d.r * (0.8 + 0.4 * u(rng));
        if (side < 4) {
            const double along = L * (k % 40 == 0 ? (k % 80 == 0 ? 0.0 : 1.0) : t);   // some in the corners
            const Vec2 pts[4] = {{along, gap}, {L - gap, along}, {along, L - gap}, {gap, along}};
            d.x = pts[side].x, d.y = pts[side].y;
        } else if (side == 4) {
            d.x = 0.01 + 0.01 * t - 0.6 * gap * (u(rng) - 0.5), d.y = 0.012 + 0.006 * t + gap * (u(rng) - 0.5);
        } else {
            d.x = 0.015 + gap * (u(rng) - 0.5), d.y = 0.005 + gap * (u(rng) - 0.5);
        }
        d.vx = u(rng) - 0.5, d.vy = u(rng) - 0.5, d.w = 200.0 * (u(rng) - 0.5);
        d.m = 1e-5 * (0.5 + u(rng));
        d.mat = static_cast<std::uint32_t>(rng() % materials);
        b.kin.push_back(d);
    }
    b.kin[6].x = 0.015, b.kin[6].y = 0.015;   // its centre on the tilted wall's line
    for (std::uint32_t w = 0; w < b.walls.size(); ++w)
        for (std::uint32_t i = 0; i < b.kin.size(); ++i) {
            const Vec2 c{b.kin[i].x, b.kin[i].y};
            const Vec2 q = closest_on_segment(b.walls[w].a, b.walls[w].b, c);
            const double reach = b.kin[i].r + 4e-4;
            if (dot(q - c, q - c) < reach * reach) b.pairs.pairs.push_back({i, w});
        }
    for (std::size_t k = 0; k < b.pairs.size(); ++k) {
        b.pairs.shear.push_back(1e5 * (u(rng) - 0.5));
        b.pairs.rolling.push_back(10.0 * (u(rng) - 0.5));
        b.pairs.dashpot.push_back(k % 3 == 0 ? 0.0 : 10.0 * (u(rng) - 0.5));   // some ended contacts book it
        b.pairs.normal.push_back(0.0);
    }
    b.coeff = make_bed(materials, seed).coeff;
    return b;
}

struct WallResult {
    std::vector<Load> load;
    std::vector<WallLoad> on_walls;
    std::vector<double> shear, rolling, normal, dashpot;
    EnergyStep energy;
};

WallResult run_walls(WallContactFn kernel, WallBed b, std::size_t begin, std::size_t end) {
    WallResult r;
    r.on_walls.assign(b.walls.size(), WallLoad{});
    WallContactArgs a = bed_args<WallContactArgs>(b, r.load, &r.energy);
    a.pairs = &b.pairs;
    a.begin = begin;
    a.end = end;
    a.walls = &b.walls;
    a.wall_loads = r.on_walls.data();
    kernel(a);
    r.shear = b.pairs.shear;
    r.rolling = b.pairs.rolling;
    r.normal = b.pairs.normal;
    r.dashpot = b.pairs.dashpot;
    return r;
}

TEST(ContactAvx512, WallPairsEightAtATimeGiveTheOnePairKernelsBits) {
#if !defined(__AVX512F__)
    GTEST_SKIP() << "built without AVX-512: the linear model runs its one-pair kernel";
#endif
    const ContactModel& linear = linear_model();
    int compared = 0, energies = 0;
    for (unsigned materials : {1u, 3u})
        for (unsigned seed : {1u, 2u}) {
            const WallBed bed = make_wall_bed(materials, seed);
            WallBed cached = bed;   // (const below: the list of the two beds)
            for (const WallPair& p : bed.pairs.pairs) {
                ContactGeometry g{};
                g.m_eff = bed.kin[p.disk].m;
                cached.pairs.dashpot_coefficient.push_back(
                    pair_stiffness(linear, bed.coeff[bed.kin[p.disk].mat * bed.materials + bed.walls[p.wall].mat], g)
                        .dashpot);
            }
            const std::size_t n = bed.pairs.size();
            ASSERT_GT(n, 300u);
            int touching = 0;
            for (const auto& [lo, hi] : {std::pair<std::size_t, std::size_t>{0, n}, {5, n - 3}}) {
                for (unsigned effects = 0; effects < (1u << kContactEffectBits); ++effects) {
                    const WallResult one = run_walls(linear_one_pair_wall_kernel(effects), bed, lo, hi);
                    for (const WallBed* b : {&bed, static_cast<const WallBed*>(&cached)}) {
                        const WallResult wide = run_walls(linear.wall_kernel(effects), *b, lo, hi);
                        const std::string what = "effects " + std::to_string(effects) + ", " +
                                                 std::to_string(materials) + " materials, pairs [" +
                                                 std::to_string(lo) + ", " + std::to_string(hi) + ")" +
                                                 (b == &cached ? ", cached dashpots" : "");
                        EXPECT_EQ(difference(wide.load, one.load), "") << "loads, " << what;
                        EXPECT_EQ(difference(wide.shear, one.shear), "") << "shear history, " << what;
                        EXPECT_EQ(difference(wide.rolling, one.rolling), "") << "rolling history, " << what;
                        EXPECT_EQ(difference(wide.normal, one.normal), "") << "normal forces, " << what;
                        for (std::size_t w = 0; w < bed.walls.size(); ++w) {
                            const WallLoad &x = wide.on_walls[w], &y = one.on_walls[w];
                            const std::vector<double> xs{x.force.x, x.force.y, x.moment, x.contact_stiffness};
                            const std::vector<double> ys{y.force.x, y.force.y, y.moment, y.contact_stiffness};
                            EXPECT_EQ(difference(xs, ys), "") << "wall " << w << ", " << what;
                            EXPECT_EQ(x.contacts, y.contacts) << "wall " << w << ", " << what;
                        }
                        if (has(effects, kTrackEnergy)) {
                            EXPECT_EQ(difference(wide.dashpot, one.dashpot), "") << "dashpot history, " << what;
                            energies += same_energies(wide.energy, one.energy, effects, what);
                        }
                        ++compared;
                    }
                    if (effects == 0 && lo == 0)
                        for (double f : one.normal) touching += f > 0.0;
                }
            }
            EXPECT_GT(touching, int(n / 10)) << "touching pairs of " << n;
            EXPECT_LT(touching, int(n - n / 10)) << "touching pairs of " << n;
        }
    EXPECT_EQ(compared, 2 * 2 * 2 * 16 * 2);
    EXPECT_EQ(energies, 2 * 2 * 2 * 8 * 2);   // every bookkeeping variant booked each of its terms
}

}  // namespace
}  // namespace grainlab
