#include "runner/frames.hpp"

namespace grainlab::runner {

io::DiskFrame disk_frame(const Scene& scene) {
    const DiskStore& d = scene.disks();
    io::DiskFrame f;
    const std::size_t n = d.size();
    for (auto* v : {&f.x, &f.y, &f.radius, &f.vx, &f.vy, &f.omega, &f.angle, &f.ux, &f.uy}) v->reserve(n);
    for (std::size_t k = 0; k < n; ++k) {
        const DiskKin& q = d.kin[k];
        f.x.push_back(q.x);
        f.y.push_back(q.y);
        f.radius.push_back(q.r);
        f.vx.push_back(q.vx);
        f.vy.push_back(q.vy);
        f.omega.push_back(q.w);
        f.angle.push_back(d.angle[k]);
        f.ux.push_back(q.x - d.origin[k].x);
        f.uy.push_back(q.y - d.origin[k].y);
        f.id.push_back(d.id[k]);
        f.clump.push_back(d.clump[k] == kNoClump ? -1 : std::int64_t(d.id[k]));
    }
    return f;
}

io::WallFrame wall_frame(const Scene& scene) {
    io::WallFrame f;
    for (const Wall& w : scene.walls()) {
        f.x0.push_back(w.a.x);
        f.y0.push_back(w.a.y);
        f.x1.push_back(w.b.x);
        f.y1.push_back(w.b.y);
        f.fx.push_back(w.force.x);
        f.fy.push_back(w.force.y);
        f.moment.push_back(w.moment);
        f.id.push_back(w.id);
    }
    return f;
}

io::ClumpFrame clump_frame(const Scene& scene) {
    const ClumpStore& c = scene.clumps();
    io::ClumpFrame f;
    for (std::size_t k = 0; k < c.size(); ++k) {
        f.x.push_back(c.pos[k].x);
        f.y.push_back(c.pos[k].y);
        f.angle.push_back(c.angle[k]);
        f.radius.push_back(c.scale[k] * scene.clump_templates()[c.tmpl[k]].equal_area_radius);
        f.vx.push_back(c.vel[k].x);
        f.vy.push_back(c.vel[k].y);
        f.omega.push_back(c.w[k]);
        f.id.push_back(c.id[k]);
    }
    return f;
}

io::ContactFrame contact_frame(const Scene& scene) {
    io::ContactFrame f;
    for (const ContactInfo& c : scene.contacts()) {
        f.x0.push_back(c.from.x);
        f.y0.push_back(c.from.y);
        f.x1.push_back(c.to.x);
        f.y1.push_back(c.to.y);
        f.fn.push_back(c.fn);
        f.fs.push_back(c.fs);
        f.nx.push_back(c.normal.x);
        f.ny.push_back(c.normal.y);
        f.a.push_back(c.body_a);
        f.b.push_back(c.body_b);
    }
    return f;
}

}  // namespace grainlab::runner
