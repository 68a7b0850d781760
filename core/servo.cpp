#include "core/servo.hpp"

#include <algorithm>
#include <cmath>

namespace grainlab {

double loaded_length(const Servo& s, const std::vector<Wall>& walls, std::size_t w) {
    if (!s.span_index) return walls[w].length();
    // Distance between the two span walls along w's direction: project a point
    // of each on w's unit tangent.
    const Vec2 t = (1.0 / walls[w].length()) * (walls[w].b - walls[w].a);
    const Wall& p = walls[s.span_index->first];
    const Wall& q = walls[s.span_index->second];
    return std::fabs(dot(0.5 * (p.a + p.b) - 0.5 * (q.a + q.b), t));
}

void apply_servos(std::vector<Servo>& servos, std::vector<Wall>& walls, double dt) {
    for (Servo& s : servos) {
        double sum = 0.0;
        for (std::size_t w : s.wall_index) {
            Wall& wall = walls[w];
            const Vec2 n_in = wall.inward_normal();
            const double area = loaded_length(s, walls, w);
            // The bodies push the wall outwards: its load along -n_in is the compression.
            const double stress = -dot(wall.force, n_in) / area;
            sum += stress;
            if (!s.enabled) continue;
            double speed;
            if (wall.contact_stiffness > 0)
                speed = s.def.alpha * area / (wall.contact_stiffness * dt) * (s.def.target - stress);
            else
                speed = s.def.target > 0 ? s.def.max_speed : -s.def.max_speed;
            speed = std::clamp(speed, -s.def.max_speed, s.def.max_speed);
            const Vec2 tangential = wall.velocity - dot(wall.velocity, n_in) * n_in;
            wall.velocity = tangential + speed * n_in;
        }
        s.stress = sum / double(s.wall_index.size());
        const bool within = std::fabs(s.error()) < s.def.tolerance;
        s.steps_within = within ? s.steps_within + 1 : 0;
    }
}

}  // namespace grainlab
