#include "core/measure.hpp"

#include <algorithm>
#include <cmath>

namespace grainlab {

double kinetic_energy(const Scene& scene) {
    const DiskStore& d = scene.disks();
    double e = 0.0;
    for (std::size_t k = 0; k < d.size(); ++k) {
        if (d.clump[k] != kNoClump) continue;   // a member moves with its clump, counted below
        const DiskKin& q = d.kin[k];
        e += 0.5 * (q.m * (q.vx * q.vx + q.vy * q.vy) + q.w * q.w / d.inv_inertia[k]);
    }
    const ClumpStore& c = scene.clumps();
    for (std::size_t k = 0; k < c.size(); ++k)
        e += 0.5 * (c.mass[k] * dot(c.vel[k], c.vel[k]) + c.inertia[k] * c.w[k] * c.w[k]);
    return e;
}

double coordination_number(const Scene& scene) {
    const std::size_t n = scene.body_count();
    if (n == 0) return 0.0;
    const ContactCounts c = contact_counts(scene);
    return double(2 * c.disk_disk + c.disk_wall) / double(n);
}

namespace {

// The force a contact exerts on its first body: -fn n + fs t, t = perp(n).
Vec2 force_on_first(const ContactInfo& c) { return (-c.fn) * c.normal + c.fs * perp(c.normal); }

// Centroid of every body by id (a clump's for its id; removed ids unused):
// one pass, so that a per-contact lookup is an index (a history row measures
// the stress of ~13k contacts).
// One past the largest body id in use (member disks carry their clump's id).
std::size_t id_bound(const Scene& scene) {
    std::size_t max_id = 0;
    for (std::uint32_t id : scene.disks().id) max_id = std::max<std::size_t>(max_id, id);
    for (std::uint32_t id : scene.clumps().id) max_id = std::max<std::size_t>(max_id, id);
    return max_id + 1;
}

std::vector<Vec2> centroids_by_id(const Scene& scene) {
    const DiskStore& d = scene.disks();
    const ClumpStore& c = scene.clumps();
    std::vector<Vec2> out(id_bound(scene));
    for (std::size_t k = 0; k < d.size(); ++k)
        if (d.clump[k] == kNoClump) out[d.id[k]] = {d.kin[k].x, d.kin[k].y};
    for (std::size_t k = 0; k < c.size(); ++k) out[c.id[k]] = c.pos[k];
    return out;
}

// -(1/area) sum f (x) (x_c - x_body) over the bodies for which counts(id).
template <typename Counts>
StressTensor stress_of_bodies(const Scene& scene, double area, Counts counts) {
    StressTensor s;
    auto add = [&s](Vec2 f, Vec2 arm) {
        s.xx -= f.x * arm.x;
        s.xy -= f.x * arm.y;
        s.yx -= f.y * arm.x;
        s.yy -= f.y * arm.y;
    };
    const std::vector<Vec2> centroid = centroids_by_id(scene);
    scene.for_each_contact([&](const ContactInfo& c) {
        const Vec2 f = force_on_first(c);
        if (counts(c.body_a)) add(f, c.point - centroid[c.body_a]);
        if (c.body_b >= 0 && counts(std::size_t(c.body_b))) add(-1.0 * f, c.point - centroid[std::size_t(c.body_b)]);
    });
    const double inv = 1.0 / area;
    s.xx *= inv, s.xy *= inv, s.yx *= inv, s.yy *= inv;
    return s;
}

}  // namespace

StressTensor contact_stress(const Scene& scene, double area) {
    return stress_of_bodies(scene, area, [](std::size_t) { return true; });
}

StressTensor contact_stress(const Scene& scene, const ConvexRegion& region) {
    const std::vector<Vec2> centroid = centroids_by_id(scene);
    std::vector<char> inside(centroid.size(), 0);
    for (std::size_t id = 0; id < centroid.size(); ++id) inside[id] = region.contains(centroid[id]) ? 1 : 0;
    return stress_of_bodies(scene, region.area(), [&inside](std::size_t id) { return inside[id] != 0; });
}

double unbalanced_force_ratio(const Scene& scene) {
    // Net force per body id.
    std::vector<Vec2> net(id_bound(scene));
    std::vector<char> is_body(net.size(), 0);
    const Vec2 g = scene.settings().gravity;
    const DiskStore& d = scene.disks();
    for (std::size_t k = 0; k < d.size(); ++k) {
        if (d.clump[k] != kNoClump) continue;
        is_body[d.id[k]] = 1;
        net[d.id[k]] = d.kin[k].m * g;
        if (!d.applied.empty()) net[d.id[k]] = net[d.id[k]] + Vec2{d.applied[k].fx, d.applied[k].fy};
    }
    const ClumpStore& c = scene.clumps();
    for (std::size_t k = 0; k < c.size(); ++k) {
        is_body[c.id[k]] = 1;
        net[c.id[k]] = c.mass[k] * g;
        if (!c.applied.empty()) net[c.id[k]] = net[c.id[k]] + Vec2{c.applied[k].fx, c.applied[k].fy};
    }
    double contact_sum = 0.0;
    std::size_t contacts = 0;
    scene.for_each_contact([&](const ContactInfo& info) {
        const Vec2 f = force_on_first(info);
        contact_sum += norm(f);
        ++contacts;
        net[info.body_a] = net[info.body_a] + f;
        if (info.body_b >= 0) net[std::size_t(info.body_b)] = net[std::size_t(info.body_b)] - f;
    });
    if (contacts == 0) return 0.0;
    double net_sum = 0.0;
    std::size_t bodies = 0;
    for (std::size_t id = 0; id < net.size(); ++id)
        if (is_body[id]) net_sum += norm(net[id]), ++bodies;
    return (net_sum / double(bodies)) / (contact_sum / double(contacts));
}

double contact_elastic_energy(const Scene& scene) {
    double e = 0.0;
    scene.for_each_contact([&](const ContactInfo& c) { e += c.elastic_energy; });
    return e;
}

OverlapStats disk_overlaps(const Scene& scene) {
    OverlapStats o;
    const DiskPairs& pairs = scene.disk_pairs();
    const DiskStore& disks = scene.disks();
    double sum = 0.0;
    for (const DiskPair& p : pairs.pairs) {
        const DiskKin& a = disks.kin[p.i];
        const DiskKin& b = disks.kin[p.j];
        const DiskDiskProbe probed = probe(a, b);
        if (!probed.touching()) continue;
        const double relative = geometry(a, b, probed).overlap / std::min(a.r, b.r);
        o.max = std::max(o.max, relative);
        sum += relative;
        ++o.contacts;
    }
    o.mean = o.contacts > 0 ? sum / double(o.contacts) : 0.0;
    return o;
}

}  // namespace grainlab
