#include "core/time_step.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

#include "core/contact_geometry.hpp"
#include "core/contact_model.hpp"
#include "core/effects.hpp"

namespace grainlab {

namespace {

// A body's three degrees of freedom (x, y, theta), mass-normalised.
using Vec3 = std::array<double, 3>;
// A 3x3 block of the mass-normalised stiffness matrix, row-major.
using Block = std::array<double, 9>;

void add_outer(Block& m, double k, const Vec3& u, const Vec3& v) {
    for (int p = 0; p < 3; ++p)
        for (int q = 0; q < 3; ++q) m[3 * p + q] += k * u[p] * v[q];
}
// The upper triangle of k u u^T (all that largest_eigenvalue reads).
void add_square(Block& m, double k, const Vec3& u) {
    for (int p = 0; p < 3; ++p)
        for (int q = p; q < 3; ++q) m[3 * p + q] += k * u[p] * u[q];
}
double dot3(const Vec3& u, const Vec3& v) { return u[0] * v[0] + u[1] * v[1] + u[2] * v[2]; }

// Largest eigenvalue of a symmetric 3x3 matrix (its upper triangle), closed
// form (the trigonometric solution of the characteristic cubic).
double largest_eigenvalue(const Block& a) {
    const double p1 = a[1] * a[1] + a[2] * a[2] + a[5] * a[5];
    const double q = (a[0] + a[4] + a[8]) / 3.0;
    const double d0 = a[0] - q, d1 = a[4] - q, d2 = a[8] - q;
    const double p2 = d0 * d0 + d1 * d1 + d2 * d2 + 2.0 * p1;
    if (!(p2 > 0.0)) return q;   // a multiple of the identity (or zero)
    const double p = std::sqrt(p2 / 6.0), inv_p = 1.0 / p;
    // det((A - qI) / p) / 2, clamped against round-off.
    const double b0 = d0 * inv_p, b1 = d1 * inv_p, b2 = d2 * inv_p, x = a[1] * inv_p, y = a[2] * inv_p,
                 z = a[5] * inv_p;
    const double r = 0.5 * (b0 * (b1 * b2 - z * z) - x * (x * b2 - z * y) + y * (x * z - b1 * y));
    const double phi = std::acos(std::clamp(r, -1.0, 1.0)) / 3.0;
    return q + 2.0 * p * std::cos(phi);
}

// The spectral norm of a 3x3 block: sqrt of the largest eigenvalue of B^T B.
double spectral_norm(const Block& b) {
    Block g{};
    for (int p = 0; p < 3; ++p)
        for (int q = p; q < 3; ++q)
            for (int k = 0; k < 3; ++k) g[3 * p + q] += b[3 * k + p] * b[3 * k + q];
    return std::sqrt(std::max(largest_eigenvalue(g), 0.0));
}

// The spectral norm of one contact's coupling block B = sum_t k_t u_t v_t^T
// (one to three directions: normal, shear, rolling). One direction: |k| |u|
// |v|. Two: B = U K V^T, and the nonzero eigenvalues of B^T B are those of
// the 2x2 product (K U^T U K)(V^T V), from its trace and discriminant, with
// no cubic to solve. The discriminant is enlarged by 32 eps tr^2, more than
// its round-off, so the root stays an upper bound (looser by < 1e-7).
// Three: the block itself.
double coupling_norm(int terms, const double* k, const Vec3* u, const Vec3* v) {
    if (terms == 1) return std::fabs(k[0]) * std::sqrt(dot3(u[0], u[0]) * dot3(v[0], v[0]));
    if (terms == 2) {
        const double a00 = k[0] * k[0] * dot3(u[0], u[0]), a01 = k[0] * k[1] * dot3(u[0], u[1]),
                     a11 = k[1] * k[1] * dot3(u[1], u[1]);
        const double g00 = dot3(v[0], v[0]), g01 = dot3(v[0], v[1]), g11 = dot3(v[1], v[1]);
        const double p00 = a00 * g00 + a01 * g01, p01 = a00 * g01 + a01 * g11;
        const double p10 = a01 * g00 + a11 * g01, p11 = a01 * g01 + a11 * g11;
        const double tr = p00 + p11, disc = (p00 - p11) * (p00 - p11) + 4.0 * p01 * p10;
        const double lambda = 0.5 * (tr + std::sqrt(std::max(disc, 0.0) + 32.0 * 2.3e-16 * tr * tr));
        return std::sqrt(std::max(lambda, 0.0));
    }
    Block b{};
    for (int t = 0; t < terms; ++t) add_outer(b, k[t], u[t], v[t]);
    return spectral_norm(b);
}

// The mass-normalised matrix of a contact network (stiffness, or dashpots) as
// 3x3 blocks: one diagonal block per body, one coupling block per contact.
//
// Its largest eigenvalue is bounded by the block form of Gershgorin's theorem
// (Feingold & Varga 1962): every eigenvalue lambda of a symmetric matrix with
// blocks A_ij satisfies, for some i, lambda - lambda_max(A_ii) <= sum_j
// ||A_ij||_2 w_j / w_i, for any positive weights w (the theorem applied to the
// similar matrix W^-1 A W). The norm of a sum of coupling blocks is at most
// the sum of their norms, so two contacts between one pair of clumps may
// enter one by one. Unlike the scalar row sums used before, the block's
// spectral norm does not add the normal and the shear rows of a contact
// blindly, nor the x and y entries of one direction (|n_x| + |n_y| is up to
// sqrt(2) times |n|). The weights are a few power iterations of the matrix of
// those norms, whose Collatz-Wielandt ratio max_i (N w)_i / w_i is then the
// bound: rigorous for any positive w, tighter as w nears N's Perron vector.
class BlockNetwork {
public:
    // `contacts`: the couplings to make room for (growing the vector copied
    // it over and over: a third of the bound's time at a rebuild).
    BlockNetwork(std::size_t bodies, std::size_t contacts) : diag_(bodies, Block{}) { couplings_.reserve(contacts); }

    // One direction's rows, u on body a and v on body b (b < 0: a wall, which
    // has no rows), with stiffness (or dashpot) k.
    void add(double k, long a, const Vec3& u, long b, const Vec3& v) {
        add_square(diag_[a], k, u);
        if (b < 0) return;
        add_square(diag_[b], k, v);
        if (terms_ == 0) a_ = a, b_ = b;
        k_[terms_] = k, u_[terms_] = u, v_[terms_] = v;
        ++terms_;
    }
    // Ends the contact begun by the add() calls since the last end_contact():
    // its coupling block enters by its norm alone.
    void end_contact() {
        if (terms_ > 0) couplings_.push_back({std::size_t(a_), std::size_t(b_), coupling_norm(terms_, k_, u_, v_)});
        terms_ = 0;
    }

    // An upper bound on the largest eigenvalue, and the body where it is reached.
    std::pair<double, std::size_t> bound(int iterations = 8) const {
        const std::size_t n = diag_.size();
        if (n == 0) return {0.0, 0};
        std::vector<double> own(n), w(n, 1.0), next(n);
        for (std::size_t i = 0; i < n; ++i) own[i] = std::max(largest_eigenvalue(diag_[i]), 0.0);
        auto apply = [&](const std::vector<double>& x, std::vector<double>& y) {
            for (std::size_t i = 0; i < n; ++i) y[i] = own[i] * x[i];
            for (const Coupling& c : couplings_) {
                y[c.a] += c.norm * x[c.b];
                y[c.b] += c.norm * x[c.a];
            }
        };
        for (int it = 0; it < iterations; ++it) {
            apply(w, next);
            const double top = *std::max_element(next.begin(), next.end());
            if (!(top > 0.0)) return {0.0, 0};
            // A body with nothing on it keeps weight 1: it couples to no one.
            for (std::size_t i = 0; i < n; ++i) w[i] = next[i] > 0.0 ? next[i] / top : 1.0;
        }
        apply(w, next);
        double best = 0.0;
        std::size_t where = 0;
        for (std::size_t i = 0; i < n; ++i)
            if (next[i] / w[i] > best) best = next[i] / w[i], where = i;
        // The closed-form eigenvalues carry round-off of order 1e-15 relative.
        return {best * (1.0 + 1e-12), where};
    }

private:
    struct Coupling {
        std::size_t a, b;
        double norm;   // of the contact's coupling block
    };
    std::vector<Block> diag_;   // upper triangles
    std::vector<Coupling> couplings_;
    // The open contact's directions.
    int terms_ = 0;
    long a_ = 0, b_ = 0;
    double k_[3] = {};
    Vec3 u_[3] = {}, v_[3] = {};
};

// One end of a contact as the rigid body that carries it: its index among
// the bodies (free disks by row, then clumps), its mass scalings (zero where
// held), and its centroid (a clump member's contacts turn the clump about
// the clump's centroid).
struct Body {
    long index;
    double tx, ty, r;     // 1/sqrt(m), 1/sqrt(m), 1/sqrt(I), zero where held
    Vec2 centre;
};

Body body_of(const DiskStore& disks, const ClumpStore& clumps, std::size_t row) {
    const std::uint32_t c = disks.clump[row];
    const auto fix = disks.kin[row].fixity;
    double im, ii;
    Body b;
    if (c == kNoClump) {
        im = disks.inv_mass[row], ii = disks.inv_inertia[row];
        b.index = long(row);
        b.centre = {disks.kin[row].x, disks.kin[row].y};
    } else {
        im = clumps.inv_mass[c], ii = clumps.inv_inertia[c];
        b.index = long(disks.size() + c);
        b.centre = clumps.pos[c];
    }
    const double st = std::sqrt(im);
    b.tx = (fix & kFixX) ? 0.0 : st;
    b.ty = (fix & kFixY) ? 0.0 : st;
    b.r = (fix & kFixRotation) ? 0.0 : std::sqrt(ii);
    return b;
}

// The mass-normalised rows of a unit direction d acting at point p on body
// a: (d_x, d_y, arm x d) scaled; body b takes the negative.
Vec3 direction_row(Vec2 d, Vec2 p, const Body& a) {
    return {d.x * a.tx, d.y * a.ty, cross(p - a.centre, d) * a.r};
}
Vec3 negated(const Vec3& v) { return {-v[0], -v[1], -v[2]}; }

// The normal stiffness of a disk touching its twin (same radius and
// material) at overlap `overlap`: the floor below.
double twin_stiffness(const MaterialTable& materials, const DiskKin& d, double overlap) {
    DiskKin twin = d;
    twin.x += 2.0 * d.r;
    ContactGeometry g = geometry(d, twin, probe(d, twin));
    g.overlap = overlap;
    return pair_stiffness(materials.model(), materials.pair(d.mat, d.mat), g).kn;
}

}  // namespace

StepBound critical_step(const DiskStore& disks, const ClumpStore& clumps, const std::vector<Wall>& walls,
                        const MaterialTable& materials, const DiskPairs& disk_pairs, const WallPairs& wall_pairs,
                        double local_damping, double overlap_margin) {
    const std::size_t n = disks.size(), bodies = n + clumps.size();
    BlockNetwork stiffness(bodies, disk_pairs.size());
    // The dashpot matrix, built like the normal stiffness with c = 2 z
    // sqrt(m_eff kn) (see below); only when some pair has dashpots.
    std::optional<BlockNetwork> damping;
    // A pair's stiffnesses come from its contact model (pair_stiffness).
    const ContactModel& model = materials.model();
    // Adds one contact acting at `point`; `b` is null for a wall contact.
    auto add_contact = [&](const PairCoefficients& c, ContactGeometry g, Vec2 point, const Body& a,
                           const Body* b) {
        const long bi = b ? b->index : -1;
        g.overlap = std::max(g.overlap, 0.0) + overlap_margin;
        const PairStiffness k = pair_stiffness(model, c, g);
        const unsigned laws = model.effects(c);
        const Vec3 un = direction_row(g.n, point, a), vn = b ? negated(direction_row(g.n, point, *b)) : Vec3{};
        stiffness.add(k.kn, a.index, un, bi, vn);
        if (laws & kFriction) {
            const Vec2 t = perp(g.n);
            stiffness.add(k.ks, a.index, direction_row(t, point, a), bi,
                          b ? negated(direction_row(t, point, *b)) : Vec3{});
        }
        if (laws & kRolling)
            stiffness.add(k.kr, a.index, Vec3{0.0, 0.0, a.r}, bi, Vec3{0.0, 0.0, b ? -b->r : 0.0});
        stiffness.end_contact();
        if (laws & kViscous) {
            if (!damping) damping.emplace(bodies, disk_pairs.size());
            damping->add(k.dashpot, a.index, un, bi, vn);
            damping->end_contact();
        }
    };
    for (const DiskPair& p : disk_pairs.pairs) {
        const DiskKin& A = disks.kin[p.i];
        const DiskKin& B = disks.kin[p.j];
        const ContactGeometry g = geometry(A, B, probe(A, B));
        const Body a = body_of(disks, clumps, p.i), b = body_of(disks, clumps, p.j);
        add_contact(materials.pair(A.mat, B.mat), g, g.point, a, &b);
    }
    for (const WallPair& p : wall_pairs.pairs) {
        const DiskKin& D = disks.kin[p.disk];
        const Wall& w = walls[p.wall];
        const DiskWallProbe probed = probe(D, walls, p.wall);
        // At a joint of walls an end-point contact is the joined wall's alone,
        // as in the contact kernel: counting it twice doubled its stiffness.
        if (duplicate_at_joint(walls, p.wall, probed.q, probed.centre, D.r)) continue;
        const ContactGeometry g = geometry(D, w, probed);
        add_contact(materials.pair(D.mat, w.mat), g, g.point, body_of(disks, clumps, p.disk), nullptr);
    }
    StepBound out;
    const auto [omega2_network, where] = stiffness.bound();
    double omega2 = omega2_network;
    out.limiting_body = where < n ? disks.id[where] : (where < bodies ? clumps.id[where - n] : 0);
    // Floor: every body as if touching one twin, so an isolated body still
    // gets a step that will not carry it through the skin in one jump.
    auto floor = [&](double kn, double inv_mass, std::uint32_t id) {
        if (2.0 * kn * inv_mass > omega2) omega2 = 2.0 * kn * inv_mass, out.limiting_body = id;
    };
    for (std::size_t k = 0; k < n; ++k)
        if (disks.clump[k] == kNoClump)
            floor(twin_stiffness(materials, disks.kin[k], overlap_margin), disks.inv_mass[k], disks.id[k]);
    for (std::size_t c = 0; c < clumps.size(); ++c) {
        const DiskKin& member = disks.kin[clumps.member_row[clumps.first[c]]];
        floor(twin_stiffness(materials, member, overlap_margin), clumps.inv_mass[c], clumps.id[c]);
    }
    // Local damping's worst case (core/time_step.hpp): forces up to (1 + alpha) F.
    const double damping_scale = 1.0 + local_damping;
    omega2 *= damping_scale;
    out.omega_max = std::sqrt(omega2);
    // A dashpot shrinks the stable step of the central-difference scheme (dashpot
    // on the lagged half-step velocity) to (2/omega)(sqrt(1 + z^2) - z) for a mode
    // with damping ratio z, i.e. to 2 / (sqrt(omega^2 + c^2/4) + c/2) with
    // c = 2 z omega the mode's mass-normalised damping, decreasing in both omega
    // and c. The mode's z is not the contacts' z: a disk pressed between two
    // damped walls has z sqrt(2). So c is bounded like omega^2, by the same
    // bound on the dashpot matrix. (The contacts' largest z, used before, let
    // that disk diverge at dt_safety 0.95.)
    const double cmax = damping ? damping_scale * damping->bound().first : 0.0;
    out.critical_dt = omega2 > 0 ? 2.0 / (std::sqrt(omega2 + 0.25 * cmax * cmax) + 0.5 * cmax) : INFINITY;
    return out;
}

}  // namespace grainlab
