// The automatic step's eigenvalue bound against the eigenvalue itself, on
// packings big enough for Gershgorin-type bounds to lose what they lose.
// The reference assembles the mass-normalised stiffness matrix of every
// candidate pair densely (written here, from the contact geometry) and takes
// its largest eigenvalue with Eigen's symmetric solver. The bound must never
// be below it (the step's stability rests on that), and should be close: the
// scalar row sums used before were 1.5-2x above it in omega^2 (frictional
// disks 1.83, binary clumps 1.96, frictionless disks 1.52); this bound is
// 1.12-1.25 above it with friction, 1.44 without.
#include <cmath>
#include <cstdio>
#include <random>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "core/contact_normal.hpp"
#include "core/clump_template.hpp"
#include "scenes.hpp"

namespace grainlab::testing {
namespace {

struct Reference {
    double omega2_network = 0.0;   // largest eigenvalue of M^-1/2 K M^-1/2 [1/s^2]
    double omega2_rows = 0.0;      // the scalar Gershgorin bound of the same matrix (the old rule)
};

// Body columns: free disks by row, then clumps; x, y, theta each.

// The linear model's pair coefficients from the two materials, computed here
// (PFC's mixing: stiffnesses in series, the smaller friction), independently
// of the engine's model layer.
struct LinearPair {
    double kn, ks, friction, rolling_friction, rolling_k;
    double kr(double rr) const { return rolling_k > 0 ? rolling_k : ks * rr * rr; }
};
LinearPair linear_pair(const Material& a, const Material& b) {
    auto series = [](double x, double y) { return x * y / (x + y); };
    const double ra = a["rolling_stiffness"], rb = b["rolling_stiffness"];
    return {series(a["kn"], b["kn"]), (a["ks"] > 0 && b["ks"] > 0) ? series(a["ks"], b["ks"]) : 0.0,
            std::min(a["friction"], b["friction"]), std::min(a["rolling_friction"], b["rolling_friction"]),
            (ra > 0 && rb > 0) ? series(ra, rb) : std::max(ra, rb)};
}

Reference reference_eigenvalue(const Scene& s) {
    const DiskStore& d = s.disks();
    const ClumpStore& c = s.clumps();
    const std::size_t n = d.size(), dof = 3 * (n + c.size());
    Eigen::MatrixXd k = Eigen::MatrixXd::Zero(dof, dof);
    struct End {
        std::size_t col;
        double inv_m, inv_i;
        Vec2 centre;
    };
    auto end_of = [&](std::size_t row) {
        const std::uint32_t cl = d.clump[row];
        if (cl == kNoClump) return End{3 * row, d.inv_mass[row], d.inv_inertia[row], {d.kin[row].x, d.kin[row].y}};
        return End{3 * (n + cl), c.inv_mass[cl], c.inv_inertia[cl], c.pos[cl]};
    };
    // k g g^T with g the mass-normalised direction vector (d on one end, -d on the other).
    auto add = [&](double stiff, Vec2 dir, Vec2 p, const End& a, const End* b, double turn_a, double turn_b) {
        Eigen::VectorXd g = Eigen::VectorXd::Zero(dof);
        g[a.col] = dir.x * std::sqrt(a.inv_m);
        g[a.col + 1] = dir.y * std::sqrt(a.inv_m);
        g[a.col + 2] = (cross(p - a.centre, dir) + turn_a) * std::sqrt(a.inv_i);
        if (b) {
            g[b->col] -= dir.x * std::sqrt(b->inv_m);
            g[b->col + 1] -= dir.y * std::sqrt(b->inv_m);
            g[b->col + 2] -= (cross(p - b->centre, dir) + turn_b) * std::sqrt(b->inv_i);
        }
        k += stiff * g * g.transpose();
    };
    const MaterialTable& mats = s.materials();
    for (const DiskPair& p : s.disk_pairs().pairs) {
        const DiskKin &A = d.kin[p.i], &B = d.kin[p.j];
        const Vec2 ca{A.x, A.y}, cb{B.x, B.y};
        const double dist = norm(cb - ca), overlap = A.r + B.r - dist;
        const Vec2 nrm = (1.0 / dist) * (cb - ca);
        const Vec2 point = ca + (A.r - 0.5 * overlap) * nrm;
        const End a = end_of(p.i), b = end_of(p.j);
        const LinearPair pc = linear_pair(mats.materials[A.mat], mats.materials[B.mat]);
        add(pc.kn, nrm, point, a, &b, 0.0, 0.0);
        if (pc.friction > 0) add(pc.ks, perp(nrm), point, a, &b, 0.0, 0.0);
        // Rolling: a pure relative rotation, direction zero, turn 1 on each end.
        if (pc.rolling_friction > 0)
            add(pc.kr(A.r * B.r / (A.r + B.r)), {0.0, 0.0}, point, a, &b, 1.0, 1.0);
    }
    for (const WallPair& p : s.wall_pairs().pairs) {
        const DiskKin& D = d.kin[p.disk];
        const Wall& w = s.walls()[p.wall];
        const Vec2 centre{D.x, D.y};
        const Vec2 q = closest_on_segment(w.a, w.b, centre);
        if (duplicate_at_joint(s.walls(), p.wall, q, centre, D.r)) continue;   // one contact at a joint
        const double dist = norm(q - centre);
        const Vec2 nrm = (1.0 / dist) * (q - centre);
        const Vec2 point = centre + (D.r - 0.5 * (D.r - dist)) * nrm;   // the lever arm r - overlap / 2
        const End a = end_of(p.disk);
        const LinearPair pc = linear_pair(mats.materials[D.mat], mats.materials[w.mat]);
        add(pc.kn, nrm, point, a, nullptr, 0.0, 0.0);
        if (pc.friction > 0) add(pc.ks, perp(nrm), point, a, nullptr, 0.0, 0.0);
        if (pc.rolling_friction > 0) add(pc.kr(D.r), {0.0, 0.0}, point, a, nullptr, 1.0, 0.0);
    }
    Reference out;
    out.omega2_network = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(k, Eigen::EigenvaluesOnly).eigenvalues().maxCoeff();
    out.omega2_rows = k.cwiseAbs().rowwise().sum().maxCoeff();
    return out;
}

// The bound is safe (>= the eigenvalue; 1e-9: the eigensolver's round-off
// on a matrix of norm ~1e12) and within `tight` of it in omega^2.
void expect_tight(Scene& s, double tight, const char* label) {
    const StepBound b = s.step_bound();
    const Reference ref = reference_eigenvalue(s);
    const double bound2 = b.omega_max * b.omega_max;
    std::printf("%s: %zu disk pairs, %zu wall pairs; omega^2 bound / eigenvalue %.4f (scalar row sums %.4f)\n",
                label, s.disk_pairs().size(), s.wall_pairs().size(), bound2 / ref.omega2_network,
                ref.omega2_rows / ref.omega2_network);
    report("omega^2 bound / largest eigenvalue", bound2 / ref.omega2_network, 1.0, tight - 1.0);
    EXPECT_GE(bound2, ref.omega2_network * (1.0 - 1e-9)) << label;
    EXPECT_LE(bound2, tight * ref.omega2_network) << label;
}

Scene lattice_packing(double mu, double mu_r, std::uint64_t seed) {
    Material grain;
    grain["friction"] = mu, grain["rolling_friction"] = mu_r;
    Material wall;
    wall["kn"] = 1e9, wall["ks"] = 5e8, wall["friction"] = mu;
    LatticeDef def;
    def.nx = def.ny = 14;
    def.overlap = 0.3;   // radii 1-1.3 mm on a 2 mm lattice: polydisperse, many pairs
    def.jitter = 0.05;
    def.seed = seed;
    const auto disks = lattice_disks(def);
    Scene s = build_scene(SceneSettings{}, {grain, wall}, disks, box_walls(shrunk(outline(disks), 1e-4), 2e-3, 1));
    return s;
}

TEST(TimeStepBound, FrictionlessDisksInABox) {
    Scene s = lattice_packing(0.0, 0.0, 3);
    expect_tight(s, 1.48, "frictionless disks");   // the scalar row sums: 1.52
}

TEST(TimeStepBound, FrictionalDisksInABox) {
    for (std::uint64_t seed : {3u, 4u, 5u}) {
        Scene s = lattice_packing(0.5, 0.0, seed);
        expect_tight(s, 1.25, "frictional disks");
    }
}

TEST(TimeStepBound, RollingResistanceInABox) {
    Scene s = lattice_packing(0.5, 0.14, 3);
    expect_tight(s, 1.25, "disks with rolling resistance");
}

// Binary clumps (delta 1.1) on a jittered grid, turned at random: several
// contacts between one pair of clumps, and arms from the clumps' centroids.
TEST(TimeStepBound, BinaryClumps) {
    Scene s;
    Material m;
    s.add_material(m);
    const std::uint32_t tmpl = s.add_clump_template(binary_clump_template(1.10));
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const double r = 1e-3, pitch = 2.3e-3;
    for (int row = 0; row < 12; ++row)
        for (int col = 0; col < 12; ++col) {
            ClumpDef def;
            def.tmpl = tmpl, def.radius = r * (0.9 + 0.2 * u(rng));
            def.x = col * pitch, def.y = row * pitch, def.angle = 6.2832 * u(rng);
            s.add_clump(def);
        }
    expect_tight(s, 1.35, "binary clumps");
}

}  // namespace
}  // namespace grainlab::testing
