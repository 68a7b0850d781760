#include "core/time_step.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <memory>

#include "core/contact_geometry.hpp"
#include "core/contact_model.hpp"
#include "core/effects.hpp"
#include "core/memory.hpp"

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

// One direction of a contact (normal, shear or rolling): its stiffness (or
// dashpot) k and its mass-normalised rows, u on body a and v on body b.
struct Direction {
    double k;
    Vec3 u, v;
};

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
// (one to three directions: normal, shear, rolling), in two halves: the
// products, at the contact, and the square roots, later, in a loop of their
// own (`norm`), where one contact's chain of two roots overlaps the next's
// instead of stalling the assembly. One direction: |k| |u| |v|. Two: B = U K
// V^T, and the nonzero eigenvalues of B^T B are those of the 2x2 product (K
// U^T U K)(V^T V), from its trace and discriminant, with no cubic to solve.
// The discriminant is enlarged by 32 eps tr^2, more than its round-off, so
// the root stays an upper bound (looser by < 1e-7). Three: the block itself.
struct PendingNorms {
    enum Kind : std::uint8_t { kDone, kOne, kTwo };
    // kDone: x the norm; kOne: |k| and |u|^2 |v|^2; kTwo: the trace and the discriminant.
    std::vector<Kind> kind;
    std::vector<double> x, y;

    void resize(std::size_t n) { kind.resize(n), x.resize(n), y.resize(n); }
    double norm(std::size_t c) const {
        if (kind[c] == kOne) return x[c] * std::sqrt(y[c]);
        if (kind[c] == kTwo) {
            const double lambda = 0.5 * (x[c] + std::sqrt(std::max(y[c], 0.0) + 32.0 * 2.3e-16 * x[c] * x[c]));
            return std::sqrt(std::max(lambda, 0.0));
        }
        return x[c];
    }
    // Contact c's products, from its Terms directions.
    template <int Terms>
    void set(std::size_t c, const std::array<Direction, Terms>& d) {
        if constexpr (Terms == 1) {
            kind[c] = kOne, x[c] = std::fabs(d[0].k), y[c] = dot3(d[0].u, d[0].u) * dot3(d[0].v, d[0].v);
        } else if constexpr (Terms == 2) {
            const double a00 = d[0].k * d[0].k * dot3(d[0].u, d[0].u), a01 = d[0].k * d[1].k * dot3(d[0].u, d[1].u),
                         a11 = d[1].k * d[1].k * dot3(d[1].u, d[1].u);
            const double g00 = dot3(d[0].v, d[0].v), g01 = dot3(d[0].v, d[1].v), g11 = dot3(d[1].v, d[1].v);
            const double p00 = a00 * g00 + a01 * g01, p01 = a00 * g01 + a01 * g11;
            const double p10 = a01 * g00 + a11 * g01, p11 = a01 * g01 + a11 * g11;
            kind[c] = kTwo, x[c] = p00 + p11, y[c] = (p00 - p11) * (p00 - p11) + 4.0 * p01 * p10;
        } else {
            Block b{};
            for (const Direction& t : d) add_outer(b, t.k, t.u, t.v);
            kind[c] = kDone, x[c] = spectral_norm(b);
        }
    }
};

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
    // Empties the network for `bodies` bodies and up to `contacts` couplings,
    // keeping its arrays' memory (see StepBoundScratch).
    void reset(std::size_t bodies, std::size_t contacts) {
        diag_.assign(bodies, Block{});
        if (ends_.size() < contacts) ends_.resize(contacts), pending_.resize(contacts);
        contacts_ = 0;
    }

    // One contact of Terms directions between bodies a and b (b < 0: a wall,
    // which has no rows): their rows into the diagonal blocks, and the
    // coupling block by its norm alone (at most `contacts` of reset's, one
    // per pair). The directions come as one array of fixed size, whose
    // constant indices let the compiler keep them in registers: taken one by
    // one into arrays indexed at run time, they went through memory, and
    // their reloads, wider than the stores, stalled every pair.
    template <int Terms>
    void add(long a, long b, const std::array<Direction, Terms>& d) {
        for (const Direction& t : d) add_square(diag_[a], t.k, t.u);
        if (b < 0) return;
        for (const Direction& t : d) add_square(diag_[b], t.k, t.v);
        ends_[contacts_] = {std::uint32_t(a), std::uint32_t(b)};
        pending_.set<Terms>(contacts_, d);
        ++contacts_;
    }

    std::size_t bytes() const {
        return capacity_bytes(diag_) + capacity_bytes(ends_) + capacity_bytes(pending_.kind) +
               capacity_bytes(pending_.x) + capacity_bytes(pending_.y) + capacity_bytes(own_) + capacity_bytes(w_) +
               capacity_bytes(next_) + capacity_bytes(norms_);
    }

    // An upper bound on the largest eigenvalue, and the body where it is reached.
    std::pair<double, std::size_t> bound(int iterations = 8) {
        const std::size_t n = diag_.size();
        if (n == 0) return {0.0, 0};
        own_.resize(n), next_.resize(n), norms_.resize(contacts_);
        w_.assign(n, 1.0);
        for (std::size_t i = 0; i < n; ++i) own_[i] = std::max(largest_eigenvalue(diag_[i]), 0.0);
        for (std::size_t c = 0; c < contacts_; ++c) norms_[c] = pending_.norm(c);
        const std::vector<double>& own = own_;
        std::vector<double>& w = w_;
        std::vector<double>& next = next_;
        auto apply = [&](const std::vector<double>& x, std::vector<double>& y) {
            for (std::size_t i = 0; i < n; ++i) y[i] = own[i] * x[i];
            for (std::size_t c = 0; c < contacts_; ++c) {
                const Ends e = ends_[c];
                y[e.a] += norms_[c] * x[e.b];
                y[e.b] += norms_[c] * x[e.a];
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
    struct Ends {
        std::uint32_t a, b;   // the bodies a contact couples
    };
    std::vector<Block> diag_;   // upper triangles
    // The first contacts_ entries: each contact's bodies and its coupling
    // block's norm to finish; then the power iterations' vectors.
    std::vector<Ends> ends_;
    PendingNorms pending_;
    std::size_t contacts_ = 0;
    std::vector<double> own_, w_, next_, norms_;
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

struct StepBoundScratch::Impl {
    BlockNetwork stiffness, damping;
    std::vector<Body> bodies;   // by disk row
};

StepBoundScratch::StepBoundScratch() : impl_(std::make_unique<Impl>()) {}
StepBoundScratch::~StepBoundScratch() = default;
StepBoundScratch::StepBoundScratch(const StepBoundScratch&) : StepBoundScratch() {}
std::size_t StepBoundScratch::bytes() const {
    return impl_->stiffness.bytes() + impl_->damping.bytes() + capacity_bytes(impl_->bodies);
}
void StepBoundScratch::release() { impl_ = std::make_unique<Impl>(); }

StepBound critical_step(const DiskStore& disks, const ClumpStore& clumps, const std::vector<Wall>& walls,
                        const MaterialTable& materials, const DiskPairs& disk_pairs, const WallPairs& wall_pairs,
                        StepBoundScratch& scratch, double local_damping, double overlap_margin) {
    const std::size_t n = disks.size(), bodies = n + clumps.size();
    BlockNetwork& stiffness = scratch.impl_->stiffness;
    stiffness.reset(bodies, disk_pairs.size());
    // The dashpot matrix, built like the normal stiffness with c = 2 z
    // sqrt(m_eff kn) (see below); only when some pair has dashpots.
    BlockNetwork* damping = nullptr;
    // Each row's body once (two square roots), not at each of its pairs.
    std::vector<Body>& body = scratch.impl_->bodies;
    body.resize(n);
    for (std::size_t k = 0; k < n; ++k) body[k] = body_of(disks, clumps, k);
    // A pair's stiffnesses come from its contact model (pair_stiffness).
    const ContactModel& model = materials.model();
    // Adds one contact; `b` is null for a wall contact. `g` (passed by
    // reference: copying its 136 bytes cost more than the rest) takes the
    // largest overlap until the next rebuild.
    auto add_contact = [&](const PairCoefficients& c, ContactGeometry& g, const Body& a, const Body* b) {
        const Vec2 point = g.point;
        const long bi = b ? b->index : -1;
        g.overlap = std::max(g.overlap, 0.0) + overlap_margin;
        const PairStiffness k = pair_stiffness(model, c, g);
        const unsigned laws = model.effects(c);
        const Direction normal{k.kn, direction_row(g.n, point, a),
                               b ? negated(direction_row(g.n, point, *b)) : Vec3{}};
        // The shear and rolling rows only for the laws that have them.
        auto shear = [&] {
            const Vec2 t = perp(g.n);
            return Direction{k.ks, direction_row(t, point, a), b ? negated(direction_row(t, point, *b)) : Vec3{}};
        };
        auto rolling = [&] { return Direction{k.kr, Vec3{0.0, 0.0, a.r}, Vec3{0.0, 0.0, b ? -b->r : 0.0}}; };
        switch (laws & (kFriction | kRolling)) {
        case 0: stiffness.add<1>(a.index, bi, {normal}); break;
        case kFriction: stiffness.add<2>(a.index, bi, {normal, shear()}); break;
        case kRolling: stiffness.add<2>(a.index, bi, {normal, rolling()}); break;
        default: stiffness.add<3>(a.index, bi, {normal, shear(), rolling()}); break;
        }
        if (laws & kViscous) {
            if (!damping) damping = &scratch.impl_->damping, damping->reset(bodies, disk_pairs.size());
            damping->add<1>(a.index, bi, {Direction{k.dashpot, normal.u, normal.v}});
        }
    };
    for (const DiskPair& p : disk_pairs.pairs) {
        const DiskKin& A = disks.kin[p.i];
        const DiskKin& B = disks.kin[p.j];
        ContactGeometry g = geometry(A, B, probe(A, B));
        add_contact(materials.pair(A.mat, B.mat), g, body[p.i], &body[p.j]);
    }
    for (const WallPair& p : wall_pairs.pairs) {
        const DiskKin& D = disks.kin[p.disk];
        const Wall& w = walls[p.wall];
        const DiskWallProbe probed = probe(D, walls, p.wall);
        // At a joint of walls an end-point contact is the joined wall's alone,
        // as in the contact kernel: counting it twice doubled its stiffness.
        if (duplicate_at_joint(walls, p.wall, probed.q, probed.centre, D.r)) continue;
        ContactGeometry g = geometry(D, w, probed);
        add_contact(materials.pair(D.mat, w.mat), g, body[p.disk], nullptr);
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
    if (bodies > kKeepBoundScratchBodies) scratch.release();
    return out;
}

}  // namespace grainlab
