#include "core/measure.hpp"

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

ContactCounts contact_counts(const Scene& scene) {
    ContactCounts c;
    for (const ContactInfo& info : scene.contacts()) (info.body_b < 0 ? c.disk_wall : c.disk_disk) += 1;
    return c;
}

double coordination_number(const Scene& scene) {
    const std::size_t n = scene.body_count();
    if (n == 0) return 0.0;
    const ContactCounts c = contact_counts(scene);
    return double(2 * c.disk_disk + c.disk_wall) / double(n);
}

}  // namespace grainlab
