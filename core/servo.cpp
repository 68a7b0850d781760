#include "core/servo.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace grainlab {

void validate(const ServoDef& def, const char* where) {
    require(!def.walls.empty(), where, "walls", "at least one wall", 0);
    require(std::isfinite(def.target), where, "stress", "finite", def.target);
    require(def.alpha > 0 && def.alpha < 2, where, "alpha", "in (0, 2) (alpha >= 2 diverges)", def.alpha);
    require(def.max_speed > 0 && std::isfinite(def.max_speed), where, "max_speed", "> 0", def.max_speed);
    require(def.tolerance > 0 && std::isfinite(def.tolerance), where, "tolerance", "> 0", def.tolerance);
    require(def.hold > 0, where, "hold", "> 0", def.hold);
}

double Servo::max_wall_error() const {
    double e = 0.0;
    for (double s : wall_stress) e = std::max(e, std::fabs(relative(s)));
    return wall_stress.empty() ? std::fabs(error()) : e;
}

double loaded_length(const Servo& s, const std::vector<Wall>& walls, std::size_t w) {
    if (!s.span_index) return walls[w].length();
    // Distance between the two span walls along w's direction: project a point
    // of each on w's unit tangent.
    const Vec2 t = (1.0 / walls[w].length()) * (walls[w].b - walls[w].a);
    const Wall& p = walls[s.span_index->first];
    const Wall& q = walls[s.span_index->second];
    return std::fabs(dot(0.5 * (p.a + p.b) - 0.5 * (q.a + q.b), t));
}

namespace {

// Moves wall w along its inward normal at `speed` (capped), keeping its tangential velocity.
void set_normal_speed(const Servo& s, Wall& wall, double speed) {
    speed = std::clamp(speed, -s.def.max_speed, s.def.max_speed);
    const Vec2 n_in = wall.inward_normal();
    const Vec2 tangential = wall.velocity - dot(wall.velocity, n_in) * n_in;
    wall.velocity = tangential + speed * n_in;
}

// A wall (or, for the mean law, every wall) without contacts moves at the cap towards the target.
double speed_without_contacts(const Servo& s) { return s.def.target > 0 ? s.def.max_speed : -s.def.max_speed; }

}  // namespace

void apply_servos(std::vector<Servo>& servos, std::vector<Wall>& walls, double dt) {
    for (Servo& s : servos) {
        double sum = 0.0;
        double stiffness = 0.0;   // the mean law's sum of K_w / A_w
        bool within = true;
        s.wall_stress.resize(s.wall_index.size());
        for (std::size_t k = 0; k < s.wall_index.size(); ++k) {
            const std::size_t w = s.wall_index[k];
            Wall& wall = walls[w];
            const Vec2 n_in = wall.inward_normal();
            const double area = loaded_length(s, walls, w);
            // The bodies push the wall outwards: its load along -n_in is the compression.
            const double stress = -dot(wall.force, n_in) / area;
            sum += stress;
            s.wall_stress[k] = stress;
            within = within && std::fabs(s.relative(stress)) < s.def.tolerance;
            if (s.def.mean) {
                stiffness += wall.contact_stiffness / area;
                continue;
            }
            if (!s.enabled) continue;
            const double speed = wall.contact_stiffness > 0
                                     ? s.def.alpha * area / (wall.contact_stiffness * dt) * (s.def.target - stress)
                                     : speed_without_contacts(s);
            set_normal_speed(s, wall, speed);
        }
        const double n = double(s.wall_index.size());
        s.stress = sum / n;
        s.max_error = std::max(s.max_error, std::fabs(s.error()));
        if (s.def.mean) {
            // The mean law (servo.hpp): one speed for every wall, convergence on the mean.
            within = std::fabs(s.error()) < s.def.tolerance;
            if (s.enabled) {
                const double speed = stiffness > 0 ? s.def.alpha * n * (s.def.target - s.stress) / (stiffness * dt)
                                                   : speed_without_contacts(s);
                for (std::size_t w : s.wall_index) set_normal_speed(s, walls[w], speed);
            }
        }
        s.steps_within = within ? s.steps_within + 1 : 0;
    }
}

}  // namespace grainlab
