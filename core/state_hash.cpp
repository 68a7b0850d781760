#include "core/state_hash.hpp"

#include <cstring>

namespace grainlab {

namespace {

// FNV-1a over 64-bit words.
struct Hasher {
    std::uint64_t h = 1469598103934665603ull;
    void add(std::uint64_t v) {
        for (int b = 0; b < 8; ++b) {
            h ^= (v >> (8 * b)) & 0xff;
            h *= 1099511628211ull;
        }
    }
    void add(double d) {
        std::uint64_t v;
        std::memcpy(&v, &d, sizeof v);
        add(v);
    }
};

}  // namespace

std::uint64_t state_hash(const Scene& scene) {
    Hasher h;
    const DiskStore& d = scene.disks();
    h.add(std::uint64_t(d.size()));
    for (std::size_t k = 0; k < d.size(); ++k) {
        const DiskKin& q = d.kin[k];
        h.add(std::uint64_t(d.id[k]));
        for (double v : {q.x, q.y, q.vx, q.vy, q.w, q.r, d.angle[k]}) h.add(v);
    }
    const ClumpStore& c = scene.clumps();
    for (std::size_t k = 0; k < c.size(); ++k)
        for (double v : {c.pos[k].x, c.pos[k].y, c.vel[k].x, c.vel[k].y, c.angle[k], c.w[k]}) h.add(v);
    for (const Wall& w : scene.walls())
        for (double v : {w.a.x, w.a.y, w.b.x, w.b.y, w.force.x, w.force.y, w.moment}) h.add(v);
    // The contact history the model declares, per pair list. (The linear
    // model's, shear then rolling, is what was hashed before the models: the
    // reference hashes hold.)
    for (History slot : scene.materials().model().history) {
        for (double s : scene.disk_pairs().history(slot)) h.add(s);
        for (double s : scene.wall_pairs().history(slot)) h.add(s);
    }
    h.add(scene.time());
    h.add(std::uint64_t(scene.steps()));
    return h.h;
}

}  // namespace grainlab
