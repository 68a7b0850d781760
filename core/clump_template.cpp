#include "core/clump_template.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/rolling_equivalence.hpp"

namespace grainlab {

namespace {

struct Interval {
    double lo, hi;
};

// Angular intervals of circle `a` lying inside disk `b` (at most two after
// wrapping into [0, 2 pi)); `covered` is set when b contains a entirely.
void covered_by(const MemberDisk& a, const MemberDisk& b, std::vector<Interval>& out, bool& covered) {
    const Vec2 d = b.offset - a.offset;
    const double dist = norm(d);
    if (dist + a.radius <= b.radius) {
        covered = true;
        return;
    }
    if (dist >= a.radius + b.radius || dist + b.radius <= a.radius) return;   // apart, or b inside a
    const double phi = std::atan2(d.y, d.x);
    const double c = (dist * dist + a.radius * a.radius - b.radius * b.radius) / (2.0 * dist * a.radius);
    const double half = std::acos(std::clamp(c, -1.0, 1.0));
    double lo = std::fmod(phi - half + 4.0 * M_PI, 2.0 * M_PI);
    const double hi = lo + 2.0 * half;
    if (hi <= 2.0 * M_PI) {
        out.push_back({lo, hi});
    } else {
        out.push_back({lo, 2.0 * M_PI});
        out.push_back({0.0, hi - 2.0 * M_PI});
    }
}

// Contributions of the arc theta in [t0, t1] of circle (c, r), counter-
// clockwise, to the boundary integrals of Green's theorem:
//   area  = 1/2 loop (x dy - y dx)
//   Sx    = loop x^2/2 dy,  Sy = -loop y^2/2 dx     (first moments)
//   J0    = loop (x^3/3 dy - y^3/3 dx)              (polar moment about the origin)
// by 16-point Gauss-Legendre on pieces of at most pi/8, where the integrand (a
// trigonometric polynomial of degree 4) is resolved to round-off.
struct Moments {
    double area = 0, sx = 0, sy = 0, j0 = 0;
};

void add_arc(Vec2 c, double r, double t0, double t1, Moments& m) {
    static const double x[8] = {0.0950125098376374, 0.2816035507792589, 0.4580167776572274, 0.6178762444026438,
                                0.7554044083550030, 0.8656312023878318, 0.9445750230732326, 0.9894009349916499};
    static const double w[8] = {0.1894506104550685, 0.1826034150449236, 0.1691565193950025, 0.1495959888165767,
                                0.1246289712555339, 0.0951585116824928, 0.0622535239386479, 0.0271524594117541};
    const int pieces = std::max(1, int(std::ceil((t1 - t0) / (M_PI / 8.0))));
    const double h = (t1 - t0) / pieces;
    for (int p = 0; p < pieces; ++p) {
        const double mid = t0 + (p + 0.5) * h, half = 0.5 * h;
        for (int k = 0; k < 16; ++k) {
            const double t = mid + half * (k < 8 ? -x[k] : x[k - 8]);
            const double wt = half * w[k % 8];
            const double cs = std::cos(t), sn = std::sin(t);
            const double px = c.x + r * cs, py = c.y + r * sn;
            const double dx = -r * sn, dy = r * cs;   // d(x, y)/dtheta
            m.area += wt * 0.5 * (px * dy - py * dx);
            m.sx += wt * 0.5 * px * px * dy;
            m.sy -= wt * 0.5 * py * py * dx;
            m.j0 += wt * (px * px * px * dy - py * py * py * dx) / 3.0;
        }
    }
}

}  // namespace

UnionProperties union_properties(const std::vector<MemberDisk>& disks) {
    Moments m;
    for (std::size_t i = 0; i < disks.size(); ++i) {
        std::vector<Interval> cov;
        bool covered = false;
        for (std::size_t j = 0; j < disks.size() && !covered; ++j) {
            if (j == i) continue;
            // Two identical disks would cover each other: keep the first one's boundary.
            if (disks[j].offset.x == disks[i].offset.x && disks[j].offset.y == disks[i].offset.y &&
                disks[j].radius == disks[i].radius) {
                if (j < i) covered = true;
                continue;
            }
            covered_by(disks[i], disks[j], cov, covered);
        }
        if (covered) continue;
        std::sort(cov.begin(), cov.end(), [](const Interval& a, const Interval& b) { return a.lo < b.lo; });
        // The free arcs are the gaps between the merged covered intervals.
        double at = 0.0;
        for (const Interval& iv : cov) {
            if (iv.lo > at) add_arc(disks[i].offset, disks[i].radius, at, iv.lo, m);
            at = std::max(at, iv.hi);
        }
        if (at < 2.0 * M_PI) add_arc(disks[i].offset, disks[i].radius, at, 2.0 * M_PI, m);
    }
    UnionProperties u;
    u.area = m.area;
    u.centroid = {m.sx / m.area, m.sy / m.area};
    // Parallel axis: J about the centroid = J about the origin - A |c|^2.
    u.polar_moment = m.j0 - m.area * dot(u.centroid, u.centroid);
    return u;
}

ClumpTemplate make_clump_template(std::vector<MemberDisk> members, std::string name) {
    const char* where = "clump template";
    require(!members.empty(), where, "members", "at least one disk", 0);
    for (const MemberDisk& d : members) {
        require(std::isfinite(d.radius) && d.radius > 0, where, "member radius", "> 0", d.radius);
        require(std::isfinite(d.offset.x) && std::isfinite(d.offset.y), where, "member position", "finite",
                d.offset.x);
    }
    const UnionProperties u = union_properties(members);
    ClumpTemplate t;
    for (MemberDisk& d : members) d.offset = d.offset - u.centroid;
    t.members = std::move(members);
    t.area = u.area;
    t.polar_moment = u.polar_moment;
    t.equal_area_radius = std::sqrt(u.area / M_PI);
    t.name = std::move(name);
    return t;
}

ClumpTemplate binary_clump_template(double delta) {
    require(std::isfinite(delta) && delta > 0 && delta <= 2, "binary clump", "delta", "in (0, 2]", delta);
    const double r1 = equivalent_rolling_friction(delta).r1_over_r2;   // R2 = 1
    return make_clump_template({{{-0.5 * delta * r1, 0.0}, r1}, {{0.5 * delta * r1, 0.0}, r1}},
                               "binary delta=" + std::to_string(delta));
}

}  // namespace grainlab
