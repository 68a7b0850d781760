#include "core/shear_cell.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace grainlab {

namespace {

bool horizontal(const Wall& w) { return std::fabs(w.b.y - w.a.y) <= 1e-12 * w.length(); }

// Point of a side wall's line at height y.
Vec2 at_height(const Wall& w, double y) {
    const Vec2 d = w.b - w.a;
    return w.a + ((y - w.a.y) / d.y) * d;
}

// -dx/dy of a side wall's line: tan(phi), phi its counter-clockwise tilt from the vertical.
double lean(const Wall& w) { return -(w.b.x - w.a.x) / (w.b.y - w.a.y); }

double mid_x(const Wall& w) { return 0.5 * (w.a.x + w.b.x); }

// Angular velocity that turns side wall w to lean gamma (tan of its tilt) in dt.
double turn_rate(const Wall& w, double gamma, double dt) {
    const Vec2 d = (1.0 / w.length()) * (w.b - w.a);
    Vec2 up = (1.0 / std::sqrt(1.0 + gamma * gamma)) * Vec2{-gamma, 1.0};
    if (d.y < 0) up = -1.0 * up;
    return std::atan2(cross(d, up), dot(d, up)) / dt;
}

}  // namespace

double ShearCell::rate_factor(double t) const {
    return def.ramp_time > 0 ? std::min(1.0, t / def.ramp_time) : 1.0;
}

double ShearCell::gamma() const { return std::sin(phase); }

namespace {
void check_rates(const char* where, double omega, double ramp_time) {
    require(std::isfinite(omega), where, "omega", "finite", omega);
    require(ramp_time >= 0 && std::isfinite(ramp_time), where, "ramp_time", ">= 0", ramp_time);
}
}  // namespace

void restart_shear_cell(ShearCell& c, double omega, double ramp_time) {
    check_rates("shear cell restart", omega, ramp_time);
    c.def.omega = omega;
    c.def.ramp_time = ramp_time;
    c.elapsed = 0.0;
    c.running = true;
}

ShearCell make_shear_cell(const ShearCellDef& def, std::vector<Wall>& walls, std::uint64_t bottom,
                          std::uint64_t right, std::uint64_t top, std::uint64_t left) {
    const char* where = "shear cell";
    check_rates(where, def.omega, def.ramp_time);
    require(horizontal(walls[bottom]), where, "bottom", "a horizontal wall, tilted by",
            walls[bottom].b.y - walls[bottom].a.y);
    require(horizontal(walls[top]), where, "top", "a horizontal wall, tilted by", walls[top].b.y - walls[top].a.y);
    const double yb = walls[bottom].a.y, yt = walls[top].a.y;
    require(yt > yb, where, "top", "above the bottom wall, at y", yt);
    for (std::uint64_t s : {left, right})
        require(std::fabs(walls[s].b.y - walls[s].a.y) > 0, where, s == left ? "left" : "right",
                "a wall that crosses the top and bottom (not horizontal), wall index", s);
    ShearCell c;
    c.def = def;
    c.bottom = bottom, c.right = right, c.top = top, c.left = left;
    const double ym = 0.5 * (yb + yt);
    walls[left].pivot = at_height(walls[left], ym);
    walls[right].pivot = at_height(walls[right], ym);
    c.x_left = walls[left].pivot.x;
    c.x_right = walls[right].pivot.x;
    require(c.x_right > c.x_left, where, "right", "to the right of the left wall at mid-height, x", c.x_right);
    // Starts from the walls' present lean (0 for a box).
    const double g = 0.5 * (lean(walls[left]) + lean(walls[right]));
    require(std::fabs(g) < 1.0, where, "side walls' lean", "below 45 degrees (|gamma| < 1)", g);
    c.phase = std::asin(g);
    c.x_top = mid_x(walls[top]) + g * (yt - ym);
    c.x_bottom = mid_x(walls[bottom]) + g * (yb - ym);
    c.height0 = yt - yb;
    return c;
}

void apply_shear_cell(ShearCell& c, std::vector<Wall>& walls, double dt) {
    if (c.running) {
        c.phase += c.def.omega * c.rate_factor(c.elapsed + 0.5 * dt) * dt;   // midpoint: exact through the ramp
        c.elapsed += dt;
    }
    const double g = std::sin(c.phase);
    Wall &top = walls[c.top], &bottom = walls[c.bottom];
    if (c.def.hold_mid_height) {
        const double closing = top.velocity.y - bottom.velocity.y;
        top.velocity.y = 0.5 * closing;
        bottom.velocity.y = -0.5 * closing;
    }
    // Heights at the end of the step, with the servo's vertical velocities.
    const double yt = top.a.y + dt * top.velocity.y, yb = bottom.a.y + dt * bottom.velocity.y;
    const double ym = 0.5 * (yt + yb);
    top.omega = bottom.omega = 0.0;
    top.velocity.x = (c.x_top - g * (yt - ym) - mid_x(top)) / dt;
    bottom.velocity.x = (c.x_bottom - g * (yb - ym) - mid_x(bottom)) / dt;
    for (auto [index, x] : {std::pair{c.left, c.x_left}, std::pair{c.right, c.x_right}}) {
        Wall& w = walls[index];
        w.velocity = (1.0 / dt) * (Vec2{x, ym} - w.pivot);
        w.omega = turn_rate(w, g, dt);
    }
}

ShearCellGeometry shear_cell_geometry(const ShearCell& c, const std::vector<Wall>& walls) {
    ShearCellGeometry g;
    const Wall &l = walls[c.left], &r = walls[c.right];
    const double yb = walls[c.bottom].a.y, yt = walls[c.top].a.y;
    g.height = yt - yb;
    g.width = r.pivot.x - l.pivot.x;
    g.gamma = 0.5 * (lean(l) + lean(r));
    g.corners[0] = at_height(l, yb);
    g.corners[1] = at_height(r, yb);
    g.corners[2] = at_height(r, yt);
    g.corners[3] = at_height(l, yt);
    return g;
}

Tensor2 boundary_velocity_gradient(const ShearCell& c, const std::vector<Wall>& walls) {
    const Wall &top = walls[c.top], &bottom = walls[c.bottom];
    const double h = top.a.y - bottom.a.y;
    Tensor2 L;
    L.xy = (top.velocity.x - bottom.velocity.x) / h;
    L.yy = (top.velocity.y - bottom.velocity.y) / h;
    return L;
}

}  // namespace grainlab
